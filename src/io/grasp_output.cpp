#include "haf_grasp/io/grasp_output.hpp"

#include "haf_grasp/io/rgb_image.hpp"

#include <algorithm>
#include <cmath>

namespace haf_grasp {
namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vecFrom(const nlohmann::json& j) {
  return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

constexpr int kPx = 6;  // pixels per cell

struct Panel {
  const WindowGrid& grid;
  int x_offset;
  // Pixel of a grasp-frame (scaled) point: columns along +x, rows flipped so +y is up.
  void pixel(double gx, double gy, double& px, double& py) const {
    px = x_offset + (gx - grid.origin_x) / grid.cell_size * kPx;
    py = (grid.rows() - (gy - grid.origin_y) / grid.cell_size) * kPx;
  }
  void pixelOfTable(const Vec3& p, double& px, double& py) const {
    const Vec3 g = grid.table_from_grasp.inverse() * p;
    pixel(g.x() * grid.scale_x, g.y(), px, py);
  }
  void drawHeights(RgbImage& img, double zmax, double dim) const {
    for (int r = 0; r < grid.rows(); ++r)
      for (int c = 0; c < grid.cols(); ++c) {
        const double t = std::clamp(grid.heights(r, c) / zmax, 0.0, 1.0);
        const auto v = static_cast<std::uint8_t>(std::lround(dim * (40 + 215 * t)));
        const int y0 = (grid.rows() - 1 - r) * kPx;
        img.fillRect(x_offset + c * kPx, y0, x_offset + (c + 1) * kPx - 1, y0 + kPx - 1, {v, v, v});
      }
  }
  void drawCorners(RgbImage& img, const IndicatorGrid& values, double vmax, bool binary) const {
    for (int r = 0; r < values.rows(); ++r)
      for (int c = 0; c < values.cols(); ++c) {
        const float v = values(r, c);
        if (!std::isfinite(v) || (binary ? v <= 0.0f : v <= 0.0f)) continue;
        double px, py;
        pixel(grid.origin_x + c * grid.cell_size, grid.origin_y + r * grid.cell_size, px, py);
        const Rgb col = binary ? Rgb{60, 200, 60} : colourRamp(v / vmax);
        img.fillRect(static_cast<int>(px) - kPx / 2, static_cast<int>(py) - kPx / 2,
                     static_cast<int>(px) + kPx / 2 - 1, static_cast<int>(py) + kPx / 2 - 1, col);
      }
  }
  void drawGrasp(RgbImage& img, const Grasp& g_table, Rgb col) const {
    double ax, ay, bx, by, cx, cy;
    pixelOfTable(g_table.finger_points[0], ax, ay);
    pixelOfTable(g_table.finger_points[1], bx, by);
    pixelOfTable(g_table.center, cx, cy);
    img.line(ax, ay, bx, by, col, 2);
    img.disc(ax, ay, 3, col);
    img.disc(bx, by, 3, col);
    img.disc(cx, cy, 4, {255, 255, 255});
    img.disc(cx, cy, 2.5, col);
  }
};

}  // namespace

nlohmann::json toJson(const Grasp& g) {
  return {{"score", g.score},
          {"center", vec(g.center)},
          {"finger_points", {vec(g.finger_points[0]), vec(g.finger_points[1])}},
          {"approach", vec(g.approach)},
          {"closing", vec(g.closing)},
          {"roll", g.roll},
          {"tilt", g.tilt},
          {"width_fraction", g.width_fraction},
          {"opening_width", g.opening_width}};
}

Grasp graspFromJson(const nlohmann::json& j) {
  Grasp g;
  g.score = j.at("score").get<double>();
  g.center = vecFrom(j.at("center"));
  g.finger_points = {vecFrom(j.at("finger_points").at(0)), vecFrom(j.at("finger_points").at(1))};
  g.approach = vecFrom(j.at("approach"));
  g.closing = vecFrom(j.at("closing"));
  g.roll = j.value("roll", 0.0);
  g.tilt = j.value("tilt", 0.0);
  g.width_fraction = j.value("width_fraction", 1.0);
  g.opening_width = j.value("opening_width", 0.0);
  return g;
}

nlohmann::json toJson(const DetectionResult& r) {
  nlohmann::json out;
  out["grasps"] = nlohmann::json::array();
  for (const auto& g : r.grasps) out["grasps"].push_back(toJson(g));
  out["status"] = toString(r.status);
  out["hypotheses"] = {{"total", r.hypotheses_total}, {"done", r.hypotheses_done}};
  out["windows_classified"] = r.windows_classified;
  out["search_area"] = {{"center", {r.search_center.x(), r.search_center.y()}},
                        {"size", {r.search_size.x(), r.search_size.y()}},
                        {"frame", "table"}};
  out["timing_ms"] = r.timing_ms;
  return out;
}

void writeGraspPicture(const std::string& path, const GraspDetector& detector,
                       const pcl::PointCloud<pcl::PointXYZ>& cloud, const DetectionResult& result) {
  const HypothesisGrids top = detector.evaluate(cloud, Hypothesis{0.0, 0.0, 1.0});
  const HypothesisGrids best = detector.evaluate(cloud, result.best_hypothesis);
  const double zmax = std::max(0.02, static_cast<double>(top.grid.heights.maxCoeff()));
  const int gap = 12;
  const int w1 = top.grid.cols() * kPx, w2 = best.grid.cols() * kPx;
  const int h = std::max(top.grid.rows(), best.grid.rows()) * kPx;
  RgbImage img(w1 + 2 * w2 + 2 * gap, h, {255, 255, 255});

  const Panel p1{top.grid, 0}, p2{best.grid, w1 + gap}, p3{best.grid, w1 + 2 * gap + w2};
  p1.drawHeights(img, zmax, 1.0);
  for (std::size_t k = result.grasps.size(); k-- > 0;)
    p1.drawGrasp(img, transformed(result.grasps[k], result.table_from_input),
                 k == 0 ? Rgb{230, 30, 30} : Rgb{255, 150, 0});

  p2.drawHeights(img, zmax, 0.5);
  p2.drawCorners(img, best.decision, 1.0, true);
  p3.drawHeights(img, zmax, 0.35);
  const double vmax = std::max(1.0f, best.evaluation.maxCoeff());
  p3.drawCorners(img, best.evaluation, vmax, false);
  if (!result.grasps.empty()) {
    const Grasp g = transformed(result.grasps[0], result.table_from_input);
    p2.drawGrasp(img, g, {230, 30, 30});
    p3.drawGrasp(img, g, {230, 30, 30});
  }
  img.writePng(path);
}

}  // namespace haf_grasp
