#include "haf_grasp/io/grasp_output.hpp"
#include "haf_grasp/core/types.hpp"

#include "haf_grasp/io/rgb_image.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace haf_grasp {
namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vecFrom(const nlohmann::json& j) {
  return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

using namespace picture;

const Rgb kInk{30, 30, 30};
const Rgb kBest{230, 30, 30};
const Rgb kOther{255, 150, 0};

int lineHeight() { return textHeight(kTextScale) + 4; }

// Greedy word wrap to @p width pixels (a single word wider than that gets its own line).
std::vector<std::string> wrapText(const std::string& text, int width, int scale) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string word, line;
  while (in >> word) {
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && textWidth(longer, scale) > width) {
      lines.push_back(line);
      line = word;
    } else {
      line = longer;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

std::string degrees(double rad) {
  const double d = std::round(rad * 180.0 / kPi * 10.0) / 10.0;
  return fixed(d, d == std::floor(d) ? 0 : 1) + "\u00B0";
}

Rgb heightGrey(double t, double dim) {
  const auto v = static_cast<std::uint8_t>(std::lround(dim * (40 + 215 * std::clamp(t, 0.0, 1.0))));
  return {v, v, v};
}

struct Panel {
  const WindowGrid& grid;
  const PanelLayout& box;
  int grid_y;
  // Pixel of a grasp-frame (scaled) point: columns along +x, rows flipped so +y is up.
  void pixel(double gx, double gy, double& px, double& py) const {
    px = box.grid_x + (gx - grid.origin_x) / grid.cell_size * box.cell_px_x;
    py = grid_y + (grid.rows() - (gy - grid.origin_y) / grid.cell_size) * box.cell_px;
  }
  void pixelOfTable(const Vec3& p, double& px, double& py) const {
    const Vec3 g = grid.table_from_grasp.inverse() * p;
    pixel(g.x() * grid.scale_x, g.y(), px, py);
  }
  int cellX(int c) const { return box.grid_x + static_cast<int>(std::floor(c * box.cell_px_x)); }
  int cellY(int row_from_top) const {
    return grid_y + static_cast<int>(std::floor(row_from_top * box.cell_px));
  }
  void drawHeights(RgbImage& img, double zmax, double dim) const {
    for (int r = 0; r < grid.rows(); ++r)
      for (int c = 0; c < grid.cols(); ++c) {
        const int top = grid.rows() - 1 - r;
        img.fillRect(cellX(c), cellY(top), cellX(c + 1) - 1, cellY(top + 1) - 1,
                     heightGrey(grid.heights(r, c) / zmax, dim));
      }
  }
  // Values > 0 at the grid corners (window centres) as cell-sized squares on the ramp.
  void drawCorners(RgbImage& img, const IndicatorGrid& values, double vmax) const {
    const double hx = 0.5 * box.cell_px_x, hy = 0.5 * box.cell_px;
    for (int r = 0; r < values.rows(); ++r)
      for (int c = 0; c < values.cols(); ++c) {
        const float v = values(r, c);
        if (!std::isfinite(v) || v <= 0.0f) continue;
        double px, py;
        pixel(grid.origin_x + c * grid.cell_size, grid.origin_y + r * grid.cell_size, px, py);
        img.fillRect(static_cast<int>(std::lround(px - hx)), static_cast<int>(std::lround(py - hy)),
                     std::max(static_cast<int>(std::lround(px - hx)),
                              static_cast<int>(std::lround(px + hx)) - 1),
                     static_cast<int>(std::lround(py + hy)) - 1, colourRamp(v / vmax));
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

// What a panel's colour bar shows: the colour of t in [0, 1], the value at t = 1 and the unit.
struct ColourScale {
  Rgb (*colour)(double t);
  double vmax;
  int decimals;
  std::string unit;
};

Rgb greyOfT(double t) { return heightGrey(t, 1.0); }

void drawTitle(RgbImage& img, const PictureLayout& layout, const PanelLayout& box) {
  int y = layout.title_y;
  for (const std::string& line : box.title_lines) {
    img.text(box.x + (box.width - textWidth(line, kTextScale)) / 2, y, line, kInk, kTextScale);
    y += lineHeight();
  }
}

// The bar spans the panel; below it "0" on the left, the maximum on the right and the unit in
// the middle (at half size when it does not fit between them).
void drawColourBar(RgbImage& img, const PictureLayout& layout, const PanelLayout& box,
                   const ColourScale& scale) {
  const int x0 = box.x, x1 = box.x + box.width - 1, y0 = layout.colour_bar_y;
  for (int x = x0; x <= x1; ++x)
    img.fillRect(x, y0, x, y0 + kColourBarHeight - 1,
                 scale.colour(double(x - x0) / std::max(1, x1 - x0)));
  const Rgb frame{90, 90, 90};
  img.fillRect(x0, y0, x1, y0, frame);
  img.fillRect(x0, y0 + kColourBarHeight - 1, x1, y0 + kColourBarHeight - 1, frame);
  img.fillRect(x0, y0, x0, y0 + kColourBarHeight - 1, frame);
  img.fillRect(x1, y0, x1, y0 + kColourBarHeight - 1, frame);
  const std::string lo = "0", hi = fixed(scale.vmax, scale.decimals);
  const int y = layout.label_y;
  img.text(x0, y, lo, kInk, kTextScale);
  const int hi_x = x1 + 1 - textWidth(hi, kTextScale);
  img.text(hi_x, y, hi, kInk, kTextScale);
  const int lo_end = x0 + textWidth(lo, kTextScale);
  const int room = hi_x - lo_end - 2 * kGap;
  const int unit_scale = textWidth(scale.unit, kTextScale) <= room ? kTextScale : 1;
  img.text(lo_end + (hi_x - lo_end - textWidth(scale.unit, unit_scale)) / 2,
           y + (textHeight(kTextScale) - textHeight(unit_scale)) / 2, scale.unit, kInk, unit_scale);
}

const char* const kScaleLabel = "10 cm";

int scaleBarLength(const PanelLayout& box, double cell_size) {
  const int max_len = box.width - textWidth(kScaleLabel, kTextScale) - 2 * kGap;
  return std::min(max_len,
                  static_cast<int>(std::lround(kScaleBarLength / cell_size * box.cell_px)));
}

// A black bar 10 cm long at the panel's scale, with its label to the right.
void drawScaleBar(RgbImage& img, const PictureLayout& layout, const PanelLayout& box,
                  const WindowGrid& grid) {
  const std::string label = kScaleLabel;
  const int len = scaleBarLength(box, grid.cell_size);
  const int y = layout.scale_bar_y + (textHeight(kTextScale) - kScaleBarHeight) / 2 - kTextScale;
  img.fillRect(box.x, y, box.x + len - 1, y + kScaleBarHeight - 1, kInk);
  img.fillRect(box.x, y - 3, box.x + 1, y + kScaleBarHeight + 2, kInk);  // end ticks
  img.fillRect(box.x + len - 2, y - 3, box.x + len - 1, y + kScaleBarHeight + 2, kInk);
  img.text(box.x + len + 2 * kGap, layout.scale_bar_y, label, kInk, kTextScale);
}

std::vector<std::pair<std::string, Rgb>> legendItems(bool others) {
  std::vector<std::pair<std::string, Rgb>> items{{"best", kBest}};
  if (others) items.emplace_back("others", kOther);
  return items;
}

constexpr int kLegendDot = 5;  // [px] radius

int legendWidth(bool others) {
  int width = 0;
  for (const auto& item : legendItems(others))
    width += 2 * kLegendDot + kGap / 2 + textWidth(item.first, kTextScale) + 2 * kGap;
  return width - 2 * kGap;
}

// Whether the legend fits right of the scale bar in the first panel.
bool legendFits(const PanelLayout& box, double cell_size, bool others) {
  const int used = scaleBarLength(box, cell_size) + 2 * kGap + textWidth(kScaleLabel, kTextScale);
  return used + 2 * kGap + legendWidth(others) <= box.width;
}

// "(red dot) best  (orange dot) others" at the right end of the scale bar row.
void drawGraspLegend(RgbImage& img, const PictureLayout& layout, const PanelLayout& box,
                     bool others) {
  const int y = layout.scale_bar_y;
  int x = box.x + box.width - legendWidth(others);
  for (const auto& [label, colour] : legendItems(others)) {
    img.disc(x + kLegendDot, y + textHeight(kTextScale) / 2 - kTextScale, kLegendDot, colour);
    x += 2 * kLegendDot + kGap / 2;
    img.text(x, y, label, kInk, kTextScale);
    x += textWidth(label, kTextScale) + 2 * kGap;
  }
}

double maxPositive(const IndicatorGrid& g) {
  double m = 0.0;
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c)
      if (std::isfinite(g(r, c))) m = std::max(m, static_cast<double>(g(r, c)));
  return m;
}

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
  out["grasps_unreachable"] = r.grasps_unreachable;
  out["grasps_unbalanced"] = r.grasps_unbalanced;
  out["search_area"] = {{"center", {r.search_center.x(), r.search_center.y()}},
                        {"size", {r.search_size.x(), r.search_size.y()}},
                        {"frame", "table"}};
  out["timing_ms"] = r.timing_ms;
  return out;
}

PictureLayout layoutPanels(const std::vector<PanelSpec>& specs) {
  PictureLayout layout;
  int max_rows = 1;
  for (const PanelSpec& s : specs) max_rows = std::max(max_rows, s.rows);
  layout.grid_height = std::max(kMinGridHeight, max_rows * kCellPx);
  int x = kBorder;
  std::size_t lines = 1;
  for (const PanelSpec& s : specs) {
    PanelLayout p;
    p.cell_px = static_cast<double>(layout.grid_height) / std::max(1, s.rows);
    p.cell_px_x = p.cell_px / (s.x_scale > 0 ? s.x_scale : 1.0);
    p.grid_width = std::max(1, static_cast<int>(std::lround(s.cols * p.cell_px_x)));
    p.width = std::max(p.grid_width, kMinPanelWidth);
    p.x = x;
    p.grid_x = x + (p.width - p.grid_width) / 2;
    p.title_lines = wrapText(s.title, p.width, kTextScale);
    lines = std::max(lines, p.title_lines.size());
    x += p.width + kPanelGap;
    layout.panels.push_back(std::move(p));
  }
  layout.width = specs.empty() ? 2 * kBorder : x - kPanelGap + kBorder;
  layout.title_y = kBorder;
  layout.title_height =
      static_cast<int>(lines) * lineHeight() - (lineHeight() - textHeight(kTextScale));
  layout.grid_y = layout.title_y + layout.title_height + kGap;
  layout.colour_bar_y = layout.grid_y + layout.grid_height + kGap;
  layout.label_y = layout.colour_bar_y + kColourBarHeight + kGap / 2;
  layout.scale_bar_y = layout.label_y + textHeight(kTextScale) + kGap;
  layout.height = layout.scale_bar_y + textHeight(kTextScale) + kBorder;
  return layout;
}

std::array<std::string, 3> pictureTitles(const DetectionResult& result) {
  const Hypothesis& h = result.best_hypothesis;
  std::string where = "at roll " + degrees(h.roll);
  if (h.tilt != 0.0) where += ", tilt " + degrees(h.tilt);
  if (h.width_fraction != 1.0) where += ", opening " + fixed(100.0 * h.width_fraction, 0) + "%";
  const std::size_t k = result.grasps.size();
  const std::string first = k == 0   ? "height grid (no grasp found)"
                            : k == 1 ? "height grid with the top grasp"
                                     : "height grid with top-" + std::to_string(k) + " grasps";
  return {first, "classifier indicator " + where, "weighted evaluation " + where};
}

PictureLayout graspPictureLayout(const WindowGrid& top, const WindowGrid& best,
                                 const DetectionResult& result) {
  auto titles = pictureTitles(result);
  auto lay = [&] {
    return layoutPanels({{top.rows(), top.cols(), titles[0], top.scale_x},
                         {best.rows(), best.cols(), titles[1], best.scale_x},
                         {best.rows(), best.cols(), titles[2], best.scale_x}});
  };
  PictureLayout layout = lay();
  if (result.grasps.empty()) return layout;
  const bool others = result.grasps.size() > 1;
  layout.legend_in_footer = legendFits(layout.panels[0], top.cell_size, others);
  if (!layout.legend_in_footer) {  // narrow first panel: the legend goes into its title
    titles[0] += others ? " (red = best)" : " (red)";
    layout = lay();
  }
  return layout;
}

RgbImage renderGraspPicture(const GraspDetector& detector,
                            const pcl::PointCloud<pcl::PointXYZ>& cloud,
                            const DetectionResult& result) {
  const HypothesisGrids top = detector.evaluate(cloud, Hypothesis{0.0, 0.0, 1.0});
  const HypothesisGrids best = detector.evaluate(cloud, result.best_hypothesis);
  const PictureLayout layout = graspPictureLayout(top.grid, best.grid, result);
  const bool others = result.grasps.size() > 1;
  RgbImage img(layout.width, layout.height, {255, 255, 255});
  const Panel p1{top.grid, layout.panels[0], layout.grid_y},
      p2{best.grid, layout.panels[1], layout.grid_y},
      p3{best.grid, layout.panels[2], layout.grid_y};

  const double zmax = std::max(0.02, static_cast<double>(top.grid.heights.maxCoeff()));
  p1.drawHeights(img, zmax, 1.0);
  for (std::size_t k = result.grasps.size(); k-- > 0;)
    p1.drawGrasp(img, transformed(result.grasps[k], result.table_from_input),
                 k == 0 ? kBest : kOther);
  const double dmax = std::max(1e-3, maxPositive(best.decision));
  p2.drawHeights(img, zmax, 0.5);
  p2.drawCorners(img, best.decision, dmax);
  const double vmax = std::max(1.0, maxPositive(best.evaluation));
  p3.drawHeights(img, zmax, 0.35);
  p3.drawCorners(img, best.evaluation, vmax);
  if (!result.grasps.empty()) {
    const Grasp g = transformed(result.grasps[0], result.table_from_input);
    p2.drawGrasp(img, g, kBest);
    p3.drawGrasp(img, g, kBest);
  }
  const ColourScale scales[3] = {{&greyOfT, 100.0 * zmax, 1, "cm above table"},
                                 {&colourRamp, dmax, 2, "graspable: classifier score"},
                                 {&colourRamp, vmax, 0, "eq. 5 score"}};
  const Panel* panels[3] = {&p1, &p2, &p3};
  for (int i = 0; i < 3; ++i) {
    drawTitle(img, layout, layout.panels[i]);
    drawColourBar(img, layout, layout.panels[i], scales[i]);
    drawScaleBar(img, layout, layout.panels[i], panels[i]->grid);
  }
  if (layout.legend_in_footer) drawGraspLegend(img, layout, layout.panels[0], others);
  return img;
}

void writeGraspPicture(const std::string& path, const GraspDetector& detector,
                       const pcl::PointCloud<pcl::PointXYZ>& cloud, const DetectionResult& result) {
  renderGraspPicture(detector, cloud, result).writePng(path);
}

}  // namespace haf_grasp
