#include "haf_grasp/core/window_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace haf_grasp {

bool WindowGrid::cornerCenter(int r, int c, Eigen::Vector3d& center) const {
  float top = -std::numeric_limits<float>::infinity();
  const int nc = cols();
  for (int rr = r - 1; rr <= r; ++rr)
    for (int cc = c - 1; cc <= c; ++cc) {
      if (rr < 0 || cc < 0 || rr >= rows() || cc >= nc) continue;
      if (occupied[static_cast<std::size_t>(rr) * nc + cc]) top = std::max(top, heights(rr, cc));
    }
  if (!std::isfinite(top)) return false;
  const Eigen::Vector3d g((origin_x + c * cell_size) / scale_x, origin_y + r * cell_size,
                          top + z_shift);
  center = table_from_grasp * g;
  return true;
}

WindowGrid buildWindowGrid(const std::vector<Eigen::Vector3f>& table_points,
                           const SearchArea& area, const Hypothesis& h,
                           const WindowGridParameters& params) {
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
  const Eigen::Matrix3f rt = rot.transpose().cast<float>();
  const Eigen::Vector3f of = origin.cast<float>();
  const float sxf = static_cast<float>(sx);
  for (const auto& p : table_points) {
    const Eigen::Vector3f g = rt * (p - of);
    grid.addPoint(g.x() * sxf, g.y(), g.z());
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

  for (int r = half; r <= rows - half; ++r) {
    for (int c = half; c <= cols - half; ++c) {
      Window w;
      if (!out.cornerCenter(r, c, w.center)) continue;
      if (w.center.z() < params.min_center_height || !area.contains(w.center)) continue;
      w.row0 = r - half;
      w.col0 = c - half;
      out.windows.push_back(w);
    }
  }
  return out;
}

}  // namespace haf_grasp
