// What the command-line tools write: the JSON result and the explanatory picture.
#pragma once

#include "haf_grasp/core/grasp_detector.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace haf_grasp {

/// {"grasps":[{score, center, finger_points, approach, closing, roll, tilt, width_fraction,
///  opening_width}], "status", "timing_ms":{...}, ...}; vectors as [x, y, z] in the input frame.
nlohmann::json toJson(const DetectionResult& result);
nlohmann::json toJson(const Grasp& grasp);
/// Inverse of toJson(Grasp). @throw nlohmann::json::exception on a malformed object.
Grasp graspFromJson(const nlohmann::json& j);

/// Writes a PNG with three panels: (1) the height grid seen from above (table frame) with the
/// top grasps (closing line between the fingers, centre dot; best in red); (2) the SVM
/// indicator and (3) the weighted evaluation (eq. 5) of the best hypothesis, in its own
/// rotated grid, with the best grasp. @throw std::runtime_error on I/O failure.
void writeGraspPicture(const std::string& path, const GraspDetector& detector,
                       const pcl::PointCloud<pcl::PointXYZ>& cloud, const DetectionResult& result);

}  // namespace haf_grasp
