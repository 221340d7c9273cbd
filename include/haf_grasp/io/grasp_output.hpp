// What the command-line tools write: the JSON result and the explanatory picture.
#pragma once

#include "haf_grasp/core/grasp_detector.hpp"

#include "haf_grasp/io/rgb_image.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace haf_grasp {

/// {"grasps":[{score, center, finger_points, approach, closing, roll, tilt, width_fraction,
///  opening_width}], "status", "timing_ms":{...}, ...}; vectors as [x, y, z] in the input frame.
nlohmann::json toJson(const DetectionResult& result);
nlohmann::json toJson(const Grasp& grasp);
/// Inverse of toJson(Grasp). @throw nlohmann::json::exception on a malformed object.
Grasp graspFromJson(const nlohmann::json& j);

/// Geometry of the grasp picture (pixels), computed before anything is drawn. Every panel is a
/// column: its title, its grid, a colour bar with its value labels and unit, a 10 cm scale bar.
/// The grids of all panels are drawn at one height (each at its own scale), so the panels end
/// on one line and nothing but the fixed borders and gaps stays white.
namespace picture {
constexpr int kBorder = 8;                ///< [px] white frame around the picture
constexpr int kPanelGap = 24;             ///< [px] between two panels
constexpr int kGap = 6;                   ///< [px] between the rows of one panel
constexpr int kTextScale = 2;             ///< font pixel size of titles and labels
constexpr int kMinGridHeight = 360;       ///< [px] small grids are enlarged to this
constexpr int kCellPx = 6;                ///< [px] per cell of the tallest grid, unless enlarged
constexpr int kMinPanelWidth = 260;       ///< [px] narrow grids are centred in this
constexpr int kColourBarHeight = 12;      ///< [px]
constexpr int kScaleBarHeight = 6;        ///< [px] thickness of the 10 cm bar
constexpr double kScaleBarLength = 0.10;  ///< [m]
}  // namespace picture

/// One panel to lay out: its grid size in cells and its title.
struct PanelSpec {
  int rows = 0, cols = 0;
  std::string title;
  /// WindowGrid::scale_x: grid x is stretched by it (1 / opening fraction); the panel draws the
  /// cells 1 / x_scale as wide as tall, so that the picture keeps the scene's proportions.
  double x_scale = 1.0;
};

struct PanelLayout {
  int x = 0, width = 0;                  ///< the panel's column
  int grid_x = 0, grid_width = 0;        ///< the grid raster (grid_y and grid_height are shared)
  double cell_px = 0.0;                  ///< pixels per grid cell, vertically
  double cell_px_x = 0.0;                ///< pixels per grid cell, horizontally (cell_px / x_scale)
  std::vector<std::string> title_lines;  ///< the title wrapped to the panel width
};

struct PictureLayout {
  int width = 0, height = 0;
  int title_y = 0, title_height = 0;  ///< the title block (as tall as the longest title)
  int grid_y = 0, grid_height = 0;
  int colour_bar_y = 0, label_y = 0, scale_bar_y = 0;
  std::vector<PanelLayout> panels;
  /// The grasp colours' legend sits right of the first panel's scale bar (else, when that is
  /// too narrow, its title ends with "(red = best)").
  bool legend_in_footer = false;
};

/// Lays out @p panels side by side (constants in haf_grasp::picture).
PictureLayout layoutPanels(const std::vector<PanelSpec>& panels);

/// The three titles: "height grid with top-K grasps", "classifier indicator at roll X°"
/// and "weighted evaluation at roll X°" (plus tilt and opening when they are not 0 and 1).
std::array<std::string, 3> pictureTitles(const DetectionResult& result);

/// The layout renderGraspPicture() uses for these grids: layoutPanels() of the three panels
/// with pictureTitles(), the legend beside the first scale bar or in the first title.
PictureLayout graspPictureLayout(const WindowGrid& top, const WindowGrid& best,
                                 const DetectionResult& result);

/// Draws the picture: (1) the height grid seen from above (table frame) with the top grasps
/// (closing line between the fingers, centre dot; best in red); (2) the classifier indicator
/// (decision values > 0) and (3) the weighted evaluation (eq. 5) of the best hypothesis, in its own
/// rotated grid, with the best grasp; each with a colour bar and a 10 cm scale bar.
RgbImage renderGraspPicture(const GraspDetector& detector,
                            const pcl::PointCloud<pcl::PointXYZ>& cloud,
                            const DetectionResult& result);

/// renderGraspPicture() written as a PNG. @throw std::runtime_error on I/O failure.
void writeGraspPicture(const std::string& path, const GraspDetector& detector,
                       const pcl::PointCloud<pcl::PointXYZ>& cloud, const DetectionResult& result);

}  // namespace haf_grasp
