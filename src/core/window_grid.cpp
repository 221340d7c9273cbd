#include "haf_grasp/core/window_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace haf_grasp {

float WindowGrid::cornerTop(int r, int c) const {
  float top = -std::numeric_limits<float>::infinity();
  const int nc = cols();
  for (int rr = r - 1; rr <= r; ++rr)
    for (int cc = c - 1; cc <= c; ++cc) {
      if (rr < 0 || cc < 0 || rr >= rows() || cc >= nc) continue;
      if (occupied[static_cast<std::size_t>(rr) * nc + cc]) top = std::max(top, heights(rr, cc));
    }
  return top;
}

bool WindowGrid::cornerCenter(int r, int c, Eigen::Vector3d& center) const {
  const float top = cornerTop(r, c);
  if (!std::isfinite(top)) return false;
  const Eigen::Vector3d g((origin_x + c * cell_size) / scale_x, origin_y + r * cell_size,
                          top + z_shift);
  center = table_from_grasp * g;
  return true;
}

namespace {

// Lowest observed cell of every window (top-left cell (r0, c0), row-major over the
// (rows - window + 1) x (cols - window + 1) positions; +inf where the window saw nothing):
// a separable minimum filter, rows first.
std::vector<float> windowFloors(const WindowGrid& g, int window) {
  const int rows = g.rows(), cols = g.cols();
  const int pr = rows - window + 1, pc = cols - window + 1;
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> along_row(static_cast<std::size_t>(rows) * pc, inf);
  for (int r = 0; r < rows; ++r)
    for (int c0 = 0; c0 < pc; ++c0) {
      float m = inf;
      for (int k = 0; k < window; ++k) {
        const std::size_t i = static_cast<std::size_t>(r) * cols + c0 + k;
        if (g.occupied[i]) m = std::min(m, g.heights(r, c0 + k));
      }
      along_row[static_cast<std::size_t>(r) * pc + c0] = m;
    }
  std::vector<float> floors(static_cast<std::size_t>(pr) * pc, inf);
  for (int r0 = 0; r0 < pr; ++r0)
    for (int c0 = 0; c0 < pc; ++c0) {
      float m = inf;
      for (int k = 0; k < window; ++k)
        m = std::min(m, along_row[static_cast<std::size_t>(r0 + k) * pc + c0]);
      floors[static_cast<std::size_t>(r0) * pc + c0] = m;
    }
  return floors;
}

}  // namespace

WindowGrid buildWindowGrid(const std::vector<Eigen::Vector3f>& table_points, const SearchArea& area,
                           const Hypothesis& h, const WindowGridParameters& params) {
  WindowGrid out;
  out.hypothesis = h;
  const double cell = params.cell_size;
  const int half = params.window / 2;
  const double sx = 1.0 / h.width_fraction;
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(h.roll, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(h.tilt, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  const Eigen::Vector3d origin(area.center.x(), area.center.y(), 0.0);
  out.table_from_grasp.linear() = rot;
  out.table_from_grasp.translation() = origin;
  out.scale_x = sx;
  out.cell_size = cell;

  // Grid bounds: the search box (z in [0, zmax]) seen in the scaled grasp frame + half a window.
  Eigen::Vector2d glo(1e30, 1e30), ghi(-1e30, -1e30);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(area.center.x() + ((k & 1) ? 0.5 : -0.5) * area.size.x(),
                                 area.center.y() + ((k & 2) ? 0.5 : -0.5) * area.size.y(),
                                 (k & 4) ? area.zmax : 0.0);
    Eigen::Vector3d g = rot.transpose() * (corner - origin);
    g.x() *= sx;
    glo = glo.cwiseMin(g.head<2>());
    ghi = ghi.cwiseMax(g.head<2>());
  }
  const int c_lo = static_cast<int>(std::floor(glo.x() / cell)) - half - 1;
  const int c_hi = static_cast<int>(std::ceil(ghi.x() / cell)) + half + 1;
  const int r_lo = static_cast<int>(std::floor(glo.y() / cell)) - half - 1;
  const int r_hi = static_cast<int>(std::ceil(ghi.y() / cell)) + half + 1;
  const int cols = c_hi - c_lo, rows = r_hi - r_lo;
  out.origin_x = c_lo * cell;
  out.origin_y = r_lo * cell;

  HeightGrid::Parameters gp;
  gp.cell_size = cell;
  HeightGrid grid(rows, cols, out.origin_x, out.origin_y, gp);
  // Hot loop (every point, every hypothesis): fold rotation, origin, x scale and the cell
  // size into one affine map to fractional cell coordinates. Points are finite (prepare()).
  const Eigen::Matrix3d rt = rot.transpose();
  const double inv = 1.0 / cell;
  const Eigen::Vector3f cx = (rt.row(0).transpose() * sx * inv).cast<float>();
  const Eigen::Vector3f cy = (rt.row(1).transpose() * inv).cast<float>();
  const Eigen::Vector3f cz = rt.row(2).transpose().cast<float>();
  const float ox = static_cast<float>((rt.row(0).dot(origin) * sx + out.origin_x) * inv);
  const float oy = static_cast<float>((rt.row(1).dot(origin) + out.origin_y) * inv);
  const float oz = static_cast<float>(rt.row(2).dot(origin));
  GridMatrix& cells = grid.heights();
  const float fcols = static_cast<float>(cols), frows = static_cast<float>(rows);
  for (const auto& p : table_points) {
    const float fc = cx.dot(p) - ox;
    const float fr = cy.dot(p) - oy;
    if (!(fc >= 0.0f && fr >= 0.0f && fc < fcols && fr < frows)) continue;
    float& v = cells(static_cast<int>(fr), static_cast<int>(fc));
    v = std::max(v, cz.dot(p) - oz);
  }
  out.occupied.assign(static_cast<std::size_t>(rows) * cols, 0);
  float zmin = std::numeric_limits<float>::infinity();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (grid.occupied(r, c)) {
        out.occupied[static_cast<std::size_t>(r) * cols + c] = 1;
        zmin = std::min(zmin, grid.at(r, c));
      }
  // A tilted grid has no table at z = 0: heights are taken relative to its lowest cell.
  out.z_shift = (h.tilt == 0.0 || !std::isfinite(zmin)) ? 0.0 : zmin;
  grid.finalize(static_cast<float>(out.z_shift));
  out.heights = grid.heights().array() - static_cast<float>(out.z_shift);
  out.accumulated.compute(out.heights);

  // Vertical hypotheses only: in a tilted grid the table itself rises across every window
  // (14 cm x tan 20 deg = 5 cm), so any low window would stand "above" its lowest cell.
  const bool flat_objects = params.flat_object_height < params.min_center_height && h.tilt == 0.0;
  std::vector<float> floors;  // computed when the first low window needs them
  const int positions = cols - params.window + 1;
  for (int r = half; r <= rows - half; ++r) {
    for (int c = half; c <= cols - half; ++c) {
      Window w;
      if (!out.cornerCenter(r, c, w.center) || !area.contains(w.center)) continue;
      w.row0 = r - half;
      w.col0 = c - half;
      if (w.center.z() < params.min_center_height) {
        if (!flat_objects || w.center.z() < params.flat_object_height) continue;
        if (floors.empty()) floors = windowFloors(out, params.window);
        const float floor = floors[static_cast<std::size_t>(w.row0) * positions + w.col0];
        if (!(out.cornerTop(r, c) - floor >= params.flat_object_prominence)) continue;
      }
      out.windows.push_back(w);
    }
  }
  return out;
}

}  // namespace haf_grasp
