// The height grid of one (roll, tilt, width) hypothesis and its candidate windows. Shared by
// the detector and the training pipeline, so that training sees exactly the detector's grids.
#pragma once

#include "haf_grasp/core/height_grid.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace haf_grasp {

/// One (roll, tilt, width) hypothesis of the search.
struct Hypothesis {
  double roll = 0.0;            ///< [rad] closing axis = Rz(roll) * x
  double tilt = 0.0;            ///< [rad] approach tilted about the closing axis
  double width_fraction = 1.0;  ///< (0, 1]; grid x is grasp-frame x / width_fraction (eq. 7)
};

/// Axis-aligned search rectangle on the table (table frame).
struct SearchArea {
  Eigen::Vector2d center{0.0, 0.0};  ///< [m]
  Eigen::Vector2d size{0.0, 0.0};    ///< [m]
  double zmax = 0.0;                 ///< [m] highest point (bounds the tilted footprint)
  bool contains(const Eigen::Vector3d& p) const {
    return std::abs(p.x() - center.x()) <= 0.5 * size.x() &&
           std::abs(p.y() - center.y()) <= 0.5 * size.y();
  }
};

struct WindowGridParameters {
  double cell_size = 0.01;          ///< [m]
  int window = 14;                  ///< [cells] feature window edge
  double min_center_height = 0.02;  ///< [m] windows whose centre (table frame) is lower are skipped
  /// [m] ... except flat objects lying on the table (a knife, a marker, a pad): a window whose
  /// centre is at least this high (and below min_center_height) is kept when its centre stands
  /// flat_object_prominence above the lowest observed cell of its window. A table seen 1-2 cm
  /// too high (a fit error, a cloth) has no such step. >= min_center_height: no flat objects.
  /// Vertical hypotheses only (a tilted grid sees the table rise across the window).
  double flat_object_height = 0.01;
  double flat_object_prominence = 0.01;  ///< [m]
};

/// A candidate window: its top-left cell and its centre (the grid corner in the middle of
/// the window) on the top surface, in the table frame.
struct Window {
  int row0 = 0, col0 = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
};

struct WindowGrid {
  Hypothesis hypothesis;
  Eigen::Isometry3d table_from_grasp = Eigen::Isometry3d::Identity();  ///< unscaled grasp frame
  double scale_x = 1.0;  ///< grid x = grasp-frame x * scale_x
  double origin_x = 0.0, origin_y = 0.0, cell_size = 0.01;
  double z_shift = 0.0;                 ///< subtracted from grasp-frame z (0 when tilt = 0)
  GridMatrix heights;                   ///< rows x cols, empty cells = 0 after the shift
  std::vector<unsigned char> occupied;  ///< per cell: received a point
  AccumulatedGrid accumulated;
  std::vector<Window> windows;  ///< centres inside the area and above min height

  int rows() const { return static_cast<int>(heights.rows()); }
  int cols() const { return static_cast<int>(heights.cols()); }
  /// Centre of the window whose middle is grid corner (r, c), table frame; false if none of
  /// the four cells around the corner received a point.
  bool cornerCenter(int r, int c, Eigen::Vector3d& center) const;
  /// Highest observed height (grid frame) of the four cells around corner (r, c); -inf if none.
  float cornerTop(int r, int c) const;
};

/// Builds the grid for `h` from table-frame points. Window rows/cols of a window centred on
/// corner (r, c) are r - window/2 .. r + window/2 - 1 (likewise for c).
WindowGrid buildWindowGrid(const std::vector<Eigen::Vector3f>& table_points, const SearchArea& area,
                           const Hypothesis& h, const WindowGridParameters& params);

}  // namespace haf_grasp
