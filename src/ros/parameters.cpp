#include "haf_grasp/ros/parameters.hpp"

#include <stdexcept>

namespace haf_grasp {

namespace {

template <class T>
void optional(const ros::NodeHandle& pnh, const std::string& name, T& value) {
  if (pnh.hasParam(name) && !pnh.getParam(name, value))
    throw std::runtime_error("parameter " + pnh.resolveName(name) + " has the wrong type");
}

void check(bool ok, const ros::NodeHandle& pnh, const std::string& name, const std::string& rule) {
  if (!ok) throw std::runtime_error("parameter " + pnh.resolveName(name) + " " + rule);
}

}  // namespace

ServerParameters ServerParameters::read(const ros::NodeHandle& pnh) {
  ServerParameters p;
  if (!pnh.getParam("base_frame", p.base_frame) || p.base_frame.empty())
    throw std::runtime_error("required parameter " + pnh.resolveName("base_frame") +
                             " is missing (load config/haf_grasp.yaml, see launch/grasp_server.launch)");
  optional(pnh, "model_dir", p.model_dir);
  optional(pnh, "tf_timeout", p.tf_timeout);
  optional(pnh, "profile", p.profile);
  optional(pnh, "max_grasps", p.max_grasps);
  optional(pnh, "max_time", p.max_time);
  optional(pnh, "quality_threshold", p.quality_threshold);
  optional(pnh, "search_size_x", p.search_size_x);
  optional(pnh, "search_size_y", p.search_size_y);
  optional(pnh, "max_auto_search_size", p.max_auto_search_size);
  optional(pnh, "min_center_height", p.min_center_height);
  optional(pnh, "max_opening_width", p.max_opening_width);
  optional(pnh, "threads", p.threads);
  optional(pnh, "use_prefilter", p.use_prefilter);
  optional(pnh, "cloud_topic", p.cloud_topic);
  optional(pnh, "cloud_fit_table", p.cloud_fit_table);
  optional(pnh, "pcd_frame", p.pcd_frame);
  optional(pnh, "publish_markers", p.publish_markers);
  optional(pnh, "marker_grippers", p.markers.grippers);
  optional(pnh, "marker_bar_height_per_unit", p.markers.bar_height_per_unit);
  check(p.tf_timeout >= 0.0, pnh, "tf_timeout", "must be >= 0 s");
  check(p.profile == "top" || p.profile == "full", pnh, "profile", "must be 'top' or 'full'");
  check(p.max_grasps >= 1, pnh, "max_grasps", "must be >= 1");
  check(p.max_time > 0.0, pnh, "max_time", "must be > 0 s");
  check(p.search_size_x >= 0.0 && p.search_size_y >= 0.0, pnh, "search_size_x/y", "must be >= 0 m");
  check(p.max_auto_search_size > 0.0, pnh, "max_auto_search_size", "must be > 0 m");
  check(p.max_opening_width > 0.0, pnh, "max_opening_width", "must be > 0 m");
  check(p.threads >= 0, pnh, "threads", "must be >= 0");
  check(p.markers.grippers >= 0, pnh, "marker_grippers", "must be >= 0");
  if (p.pcd_frame.empty()) p.pcd_frame = p.base_frame;
  return p;
}

}  // namespace haf_grasp
