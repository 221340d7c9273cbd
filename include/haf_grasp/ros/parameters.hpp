// Parameters of the grasp_server node, read from the private namespace (config/haf_grasp.yaml
// documents each one). Goal fields that are zero/empty fall back to these.
#pragma once

#include "haf_grasp/ros/markers.hpp"

#include <ros/node_handle.h>

#include <string>

namespace haf_grasp {

struct ServerParameters {
  std::string model_dir;          ///< folder with features.txt, range.txt, model.svm ("" = bundled)
  std::string base_frame;         ///< REQUIRED: default grasp frame (z = table normal, table at z = 0)
  double tf_timeout = 0.5;        ///< [s] longest wait for the cloud -> grasp frame transform
  std::string profile = "top";    ///< "top" or "full"
  int max_grasps = 10;            ///< grasps returned when the goal says 0
  double max_time = 10.0;         ///< [s] budget of topic / PCD requests (goals give their own)
  double quality_threshold = 0.0; ///< stop at this score for topic / PCD requests (<= 0: off)
  double search_size_x = 0.0;     ///< [m] default search area; 0 = automatic
  double search_size_y = 0.0;     ///< [m]
  double max_auto_search_size = 0.60;  ///< [m] cap of each side of the automatic area
  double min_center_height = 0.02;     ///< [m] lower window centres are not classified
  double max_opening_width = 0.10;     ///< [m] fully open gripper (the model's)
  int threads = 0;                ///< detector threads; 0 = all cores
  bool use_prefilter = true;      ///< classify through the model's prefilter.svm first (if it has one)
  std::string cloud_topic;        ///< "" = off; else clouds on it are processed (best grasp published)
  bool cloud_fit_table = false;   ///< topic / PCD input: estimate the table instead of using tf
  std::string pcd_frame;          ///< frame of clouds read from ~pcd_path ("" = base_frame)
  bool publish_markers = true;
  ros_markers::MarkerParameters markers;

  /// Reads every parameter from `pnh`; missing optional ones keep the defaults above.
  /// @throw std::runtime_error naming the parameter if a required one is missing or a value is
  ///        out of range.
  static ServerParameters read(const ros::NodeHandle& pnh);
};

}  // namespace haf_grasp
