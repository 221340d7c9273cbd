// Parameters of the grasp_server node, read from the private namespace (config/haf_grasp.yaml
// and doc/ros.md document each one), and a reader that remembers which ones kept their
// defaults so that every node can say what it runs on. Goal fields that are zero/empty fall
// back to these. The run-time ones are also served by dynamic_reconfigure (cfg/GraspServer.cfg).
#pragma once

#include <ros/node_handle.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "haf_grasp/ros/markers.hpp"

namespace haf_grasp {

/// Reads optional private parameters: a parameter that is not set keeps the value it had
/// (the default) and is recorded, as "name=value", in defaulted().
class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  /// @throw std::runtime_error naming the parameter if it is set with the wrong type.
  template <class T>
  void get(const std::string& name, T& value) {
    if (!pnh_.hasParam(name)) {
      defaulted_.push_back(name + "=" + show(value));
      return;
    }
    if (!pnh_.getParam(name, value))
      throw std::runtime_error("parameter " + pnh_.resolveName(name) + " has the wrong type");
  }
  /// The parameters not set, "name=value", in reading order.
  const std::vector<std::string>& defaulted() const { return defaulted_; }
  /// "defaults used: a=1, b=x" or "no defaults used".
  std::string summary() const;

 private:
  static std::string show(const std::string& v) { return "'" + v + "'"; }
  static std::string show(bool v) { return v ? "true" : "false"; }
  template <class T>
  static std::string show(const std::vector<T>& v) {
    std::ostringstream s;
    s << "[";
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    s << "]";
    return s.str();
  }
  template <class T>
  static std::string show(const T& v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  ros::NodeHandle pnh_;
  std::vector<std::string> defaulted_;
};

struct ServerParameters {
  std::string model_dir;  ///< folder with features.txt, range.txt, model.svm ("" = the package's
                          ///< data/model)
  std::string base_frame = "base_link";  ///< default grasp frame (z = table normal, table at z = 0)
  double tf_timeout = 0.5;      ///< [s] longest wait for the cloud -> grasp frame transform
  std::string profile = "top";  ///< "top" or "full"
  int max_grasps = 10;          ///< grasps returned when the goal says 0
  double max_time =
      10.0;  ///< [s] budget of a goal whose max_time is 0, and of topic / PCD requests
  double quality_threshold =
      0.0;  ///< stop at this score when the goal says 0, and for topic / PCD requests (<= 0: off)
  double search_size_x = 0.0;          ///< [m] default search area; 0 = automatic
  double search_size_y = 0.0;          ///< [m]
  double max_auto_search_size = 0.60;  ///< [m] cap of each side of the automatic area
  double min_center_height = 0.02;     ///< [m] lower window centres are not classified, except
  double flat_object_height = 0.01;    ///< [m] flat objects: centres this high, 1 cm above their
                                       ///< window's lowest cell (>= min_center_height: off)
  double center_max_shift = 0.02;      ///< [m] grasp centring along the closing axis (0 = off)
  double center_drop = 0.005;          ///< [m] centring: points this far below are not the object
  double min_finger_reach = 0.03;      ///< [m] the open fingers must get this far down (0 = off)
  double max_moment = 2.5e-5;      ///< [m^4] balance: largest volume moment about the closing line
  double max_tilt_fraction = 0.5;  ///< balance: farthest centroid along the closing axis / opening
  double search_score_offset = -20.0;  ///< full search: added to tilted/narrowed grasps' rank
  /// the origin of a goal's or topic's cloud frame is the sensor (a depth camera's frame):
  /// finger zones it does not see into are left out (DetectorParameters::use_sensor_origin);
  /// never for fused views or PCD files. Off by default: a cloud published in another frame
  /// (a table or base frame) would have every free zone unseen
  bool sensor_at_cloud_origin = false;
  double max_opening_width = 0.10;  ///< [m] fully open gripper (the model's)
  int threads = 0;                  ///< detector threads; 0 = all cores
  bool use_prefilter = true;  ///< classify through the model's prefilter.svm first (if it has one)
  std::string cloud_topic;    ///< "" = off; else clouds on it are processed (best grasp published)
  bool cloud_fit_table = false;  ///< topic / PCD input: estimate the table instead of using tf
  std::string pcd_frame;         ///< frame of clouds read from ~pcd_path ("" = base_frame)
  bool publish_markers = true;
  ros_markers::MarkerParameters markers;

  /// Reads every parameter from `pnh`; parameters not set keep the defaults above (those of
  /// config/haf_grasp.yaml) and are listed in `reader.defaulted()`.
  /// @throw std::runtime_error naming the parameter if a value has the wrong type or is out of
  ///        range (validate()).
  static ServerParameters read(const ros::NodeHandle& pnh, ParamReader* reader = nullptr);

  /// @throw std::runtime_error naming the first parameter out of its range (the ranges of
  ///        cfg/GraspServer.cfg).
  void validate() const;

  /// pcd_frame, or base_frame when it is empty.
  const std::string& pcdFrame() const { return pcd_frame.empty() ? base_frame : pcd_frame; }
};

}  // namespace haf_grasp
