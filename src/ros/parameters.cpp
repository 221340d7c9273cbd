#include "haf_grasp/ros/parameters.hpp"

#include <haf_grasp/GraspServerConfig.h>

#include <cmath>

namespace haf_grasp {

namespace {

/// `value` must lie in the range cfg/GraspServer.cfg gives `name`.
template <class T>
void inRange(const std::string& name, T value, T lo, T hi, const std::string& unit = "") {
  if (value >= lo && value <= hi) return;
  std::ostringstream s;
  s << "parameter " << name << " must be in [" << lo << ", " << hi << "]" << unit << " (got "
    << value << ")";
  throw std::runtime_error(s.str());
}

}  // namespace

std::string ParamReader::summary() const {
  if (defaulted_.empty()) return "no defaults used";
  std::string s = "defaults used: ";
  for (std::size_t i = 0; i < defaulted_.size(); ++i) s += (i ? ", " : "") + defaulted_[i];
  return s;
}

void ServerParameters::validate() const {
  using Config = haf_grasp::GraspServerConfig;
  const Config& lo = Config::__getMin__();
  const Config& hi = Config::__getMax__();
  if (base_frame.empty()) throw std::runtime_error("parameter base_frame must not be empty");
  if (profile != "top" && profile != "full")
    throw std::runtime_error("parameter profile must be 'top' or 'full' (got '" + profile + "')");
  inRange("tf_timeout", tf_timeout, lo.tf_timeout, hi.tf_timeout, " s");
  inRange("max_grasps", max_grasps, lo.max_grasps, hi.max_grasps);
  inRange("max_time", max_time, lo.max_time, hi.max_time, " s");
  inRange("quality_threshold", quality_threshold, lo.quality_threshold, hi.quality_threshold);
  inRange("search_size_x", search_size_x, lo.search_size_x, hi.search_size_x, " m");
  inRange("search_size_y", search_size_y, lo.search_size_y, hi.search_size_y, " m");
  inRange("max_auto_search_size", max_auto_search_size, lo.max_auto_search_size,
          hi.max_auto_search_size, " m");
  inRange("min_center_height", min_center_height, lo.min_center_height, hi.min_center_height, " m");
  inRange("flat_object_height", flat_object_height, lo.flat_object_height, hi.flat_object_height,
          " m");
  inRange("center_max_shift", center_max_shift, lo.center_max_shift, hi.center_max_shift, " m");
  inRange("center_drop", center_drop, lo.center_drop, hi.center_drop, " m");
  inRange("min_finger_reach", min_finger_reach, lo.min_finger_reach, hi.min_finger_reach, " m");
  inRange("max_moment", max_moment, lo.max_moment, hi.max_moment, " m^4");
  inRange("max_tilt_fraction", max_tilt_fraction, lo.max_tilt_fraction, hi.max_tilt_fraction);
  inRange("search_score_offset", search_score_offset, lo.search_score_offset,
          hi.search_score_offset);
  inRange("max_opening_width", max_opening_width, lo.max_opening_width, hi.max_opening_width, " m");
  inRange("threads", threads, lo.threads, hi.threads);
  inRange("marker_grippers", markers.grippers, lo.marker_grippers, hi.marker_grippers);
  inRange("marker_bar_height_per_unit", markers.bar_height_per_unit, lo.marker_bar_height_per_unit,
          hi.marker_bar_height_per_unit, " m");
}

ServerParameters ServerParameters::read(const ros::NodeHandle& pnh, ParamReader* reader) {
  ServerParameters p;
  ParamReader local(pnh);
  ParamReader& r = reader ? *reader : local;
  r.get("base_frame", p.base_frame);
  r.get("model_dir", p.model_dir);
  r.get("tf_timeout", p.tf_timeout);
  r.get("profile", p.profile);
  r.get("max_grasps", p.max_grasps);
  r.get("max_time", p.max_time);
  r.get("quality_threshold", p.quality_threshold);
  r.get("search_size_x", p.search_size_x);
  r.get("search_size_y", p.search_size_y);
  r.get("max_auto_search_size", p.max_auto_search_size);
  r.get("min_center_height", p.min_center_height);
  r.get("flat_object_height", p.flat_object_height);
  r.get("center_max_shift", p.center_max_shift);
  r.get("center_drop", p.center_drop);
  r.get("min_finger_reach", p.min_finger_reach);
  r.get("max_moment", p.max_moment);
  r.get("max_tilt_fraction", p.max_tilt_fraction);
  r.get("search_score_offset", p.search_score_offset);
  r.get("sensor_at_cloud_origin", p.sensor_at_cloud_origin);
  r.get("max_opening_width", p.max_opening_width);
  r.get("threads", p.threads);
  r.get("use_prefilter", p.use_prefilter);
  r.get("cloud_topic", p.cloud_topic);
  r.get("cloud_fit_table", p.cloud_fit_table);
  r.get("pcd_frame", p.pcd_frame);
  r.get("publish_markers", p.publish_markers);
  r.get("marker_grippers", p.markers.grippers);
  r.get("marker_bar_height_per_unit", p.markers.bar_height_per_unit);
  try {
    p.validate();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (in " + pnh.getNamespace() + ")");
  }
  return p;
}

}  // namespace haf_grasp
