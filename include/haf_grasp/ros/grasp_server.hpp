// The grasp_server node: action "calc_grasps" (haf_grasp/CalcGrasps), plus the convenience
// inputs of the original package (a cloud topic and a PCD path topic), rviz markers and a
// parameter-reload service. All detection work is done by haf_grasp_core.
#pragma once

#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/core/features.hpp"
#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/ros/grasp_msg.hpp"
#include "haf_grasp/ros/parameters.hpp"

#include <actionlib/server/simple_action_server.h>
#include <dynamic_reconfigure/server.h>
#include <haf_grasp/GraspServerConfig.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <Eigen/Geometry>

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>

namespace haf_grasp {

/// Serves haf_grasp/CalcGrasps on `calc_grasps` (in the node's namespace).
///
/// Goal policy: one goal runs at a time (actionlib::SimpleActionServer). A new goal preempts the
/// running one: the running goal ends PREEMPTED (status PREEMPTED, best grasps so far) within one
/// hypothesis (a few ms), then the new goal starts. A cancel does the same.
/// Several views: goal.additional_clouds (e.g. a second camera) and goal.object_model are each
/// transformed by tf into the grasp frame and fused with goal.cloud before the height grid; a
/// goal without them is served exactly as before they existed.
/// Every goal ends: SUCCEEDED (OK, NO_GRASP, TIMEOUT, THRESHOLD_REACHED), PREEMPTED, or ABORTED
/// with a status and a message saying why (bad cloud, tf timeout, bad field, no table...).
///
/// Topics: publishes ~markers (visualization_msgs/MarkerArray), ~best_grasp (haf_grasp/Grasp)
/// and ~result (haf_grasp/CalcGraspsResult) for every detection; subscribes to ~pcd_path
/// (std_msgs/String: detect on a PCD file) and, if ~cloud_topic is set, to that cloud topic.
/// Parameters: every one has a default (ServerParameters, = config/haf_grasp.yaml); the node logs
/// the ones it took by default. The run-time ones are served by dynamic_reconfigure
/// (cfg/GraspServer.cfg: `rosrun dynamic_reconfigure dynparam set /grasp_server max_grasps 3`);
/// each goal copies them when it starts, so a change during a goal applies to the next one.
/// Invalid values are refused and the old ones kept. Service ~reload_parameters
/// (std_srvs/Trigger) is a thin alias: it re-reads the private parameters from the parameter
/// server and applies them like a reconfigure (reloading the model if model_dir changed).
class GraspServer {
 public:
  /// @throw std::runtime_error if a parameter is invalid or the model cannot be loaded.
  GraspServer(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~GraspServer();

  GraspServer(const GraspServer&) = delete;
  GraspServer& operator=(const GraspServer&) = delete;

 private:
  using ActionServer = actionlib::SimpleActionServer<CalcGraspsAction>;
  struct Model {
    std::string dir;
    bool use_prefilter = true;
    DetectorModels models;  ///< the folder's model and, if it has search/, the search model
  };
  struct Outcome;

  static std::shared_ptr<const Model> loadModel(const std::string& dir, bool use_prefilter);
  /// @p sensor_frame: the cloud's frame may be the sensor's (sensor_at_cloud_origin); false
  /// for clouds read from PCD files, whose frame is pcd_frame.
  Outcome calculate(const CalcGraspsGoal& goal, const std::atomic<bool>* cancel,
                    const ProgressCallback& progress = {}, bool sensor_frame = true);
  /// Transforms `cloud` from `header`'s frame into `frame` by tf (`what` names the cloud in the
  /// abort message). @return frame_T_header. @throw Abort (BAD_INPUT: no frame_id; TF_ERROR).
  Eigen::Isometry3d toFrame(pcl::PointCloud<pcl::PointXYZ>& cloud, const std_msgs::Header& header,
                            const std::string& frame, double tf_timeout, const std::string& what);
  /// The detector's input in `frame`: goal.cloud alone (untouched, as before additional_clouds
  /// existed) or, with additional_clouds / object_model, every input read, transformed and
  /// fused (fuseClouds: at most kMaxCloudPoints points together). Sets frame_T_cloud and the
  /// number of clouds fused. @throw Abort naming the input ("additional_clouds[1]").
  pcl::PointCloud<pcl::PointXYZ> sceneCloud(const CalcGraspsGoal& goal, const std::string& frame,
                                            double tf_timeout, Eigen::Isometry3d* frame_from_cloud,
                                            std::size_t* views);
  CalcGraspsGoal defaultGoal(const ServerParameters& p) const;
  void execute(const CalcGraspsGoalConstPtr& goal);
  void preemptRequested();
  bool reloadParameters(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  /// Validates `p`, loads the model if its folder / prefilter changed, then makes `p` current.
  /// @throw std::runtime_error (nothing changed).
  void apply(ServerParameters p);
  void reconfigure(GraspServerConfig& config, uint32_t level);
  void cloudCallback(const sensor_msgs::PointCloud2ConstPtr& msg);
  void pcdCallback(const std_msgs::StringConstPtr& msg);
  void publish(const Outcome& outcome);

  ros::NodeHandle nh_, pnh_;
  mutable std::mutex config_mutex_;  // guards params_ and model_
  ServerParameters params_;
  std::shared_ptr<const Model> model_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::atomic<bool> cancel_{false};
  ros::Publisher markers_pub_, best_pub_, result_pub_;
  ros::ServiceServer reload_srv_;
  // Topic / PCD requests run on their own queue and thread so that a long detection there does
  // not delay preemption of an action goal.
  ros::CallbackQueue topic_queue_;
  ros::NodeHandle topic_nh_, topic_pnh_;
  ros::Subscriber cloud_sub_, pcd_sub_;
  std::unique_ptr<ros::AsyncSpinner> topic_spinner_;
  std::unique_ptr<ActionServer> server_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<GraspServerConfig>> reconfigure_server_;
  bool reconfigured_once_ = false;  // guarded by reconfigure_mutex_
};

}  // namespace haf_grasp
