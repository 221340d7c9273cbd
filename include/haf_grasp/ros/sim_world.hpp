// The sim_world node: a simulated world (sim::World) for the ROS pipeline. It builds or loads a
// scene, publishes its depth cameras as organised sensor_msgs/PointCloud2 (optical frames) on
// latched topics ~camera<i>/points and on request (service ~capture), tf table_frame -> each
// camera, the true objects as rviz markers (~objects), and executes grasps with the physics
// judge (service ~execute_grasp: the world backend of robot_driver calls it). Services
// ~object_cloud (ground-truth object surfaces, section 8.7) and ~reset (a new scene).
#pragma once

#include "haf_grasp/ros/parameters.hpp"
#include "haf_grasp/sim/world.hpp"

#include <haf_grasp/CaptureClouds.h>
#include <haf_grasp/ExecuteGrasp.h>
#include <haf_grasp/GetObjectCloud.h>
#include <haf_grasp/ResetWorld.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace haf_grasp {

/// Private parameters, each with a default (logged when used): ~scene ("pile": single, pile,
/// packed, basket, stacked), ~objects ("procedural": "procedural[:kinds]" or an object folder),
/// ~count (3; 0 = an empty table), ~seed (0), ~scene_file ("" = generate; else a scene JSON of
/// haf_sim, which replaces scene/objects/count/seed), ~cameras (1 or 2), ~camera_setup ("head":
/// the robot's head, or "side": the clutter benchmark's view), ~gripper ("generic_8cm": a name in
/// config/grippers or a .yaml path; the judge's hand), ~table_frame ("table"), ~camera_frame
/// ("sim_camera": frames <camera_frame><i>_optical_frame), ~noise (true: Kinect noise model),
/// ~approach_margin [m] (0.01: the judge's grasp centre lies this far before the arm's
/// fingertips; over the last part of its approach the hand stops at the first contact instead of
/// colliding, as an arm with contact sensing would: the planner placed it from a noisy cloud),
/// ~robot ("" = none; else the static tf table_frame -> that robot's base link from its YAML, for a
/// world without robot_driver, which publishes it too), ~robots_dir ("" = config/robots).
struct SimWorldParameters {
  std::string scene = "pile", objects = "procedural", scene_file;
  int count = 3, seed = 0, cameras = 1;
  std::string camera_setup = "head", gripper = "generic_8cm", table_frame = "table",
              camera_frame = "sim_camera";
  bool noise = true;
  double approach_margin = 0.01;
  std::string robot, robots_dir;

  /// @throw std::runtime_error naming the parameter if it has the wrong type or is invalid.
  static SimWorldParameters read(const ros::NodeHandle& pnh, ParamReader* reader = nullptr);
};

class SimWorld {
 public:
  /// @throw std::runtime_error (bad parameter) or sim::SimError (scene, objects, gripper).
  SimWorld(ros::NodeHandle nh, ros::NodeHandle pnh);

  /// The optical frame of camera @p view.
  std::string cameraFrame(int view) const;

 private:
  bool capture(CaptureClouds::Request& req, CaptureClouds::Response& res);
  bool executeGrasp(ExecuteGrasp::Request& req, ExecuteGrasp::Response& res);
  bool objectCloud(GetObjectCloud::Request& req, GetObjectCloud::Response& res);
  bool reset(ResetWorld::Request& req, ResetWorld::Response& res);

  /// A new world: the scene file, or a generated scene (count 0: an empty table).
  std::unique_ptr<sim::World> build(int count, std::uint64_t seed,
                                    const std::string& scene_file) const;
  std::vector<sensor_msgs::PointCloud2> clouds() const;  // every camera, now
  void publishWorld();  // camera topics and markers (caller holds mutex_)
  void publishCameraTf();

  ros::NodeHandle nh_, pnh_;
  SimWorldParameters params_;
  sim::ObjectSet object_set_;
  std::unique_ptr<sim::GraspJudge> judge_;
  std::mutex mutex_;
  std::unique_ptr<sim::World> world_;
  std::vector<ros::Publisher> camera_pubs_;
  ros::Publisher marker_pub_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::ServiceServer capture_srv_, execute_srv_, object_srv_, reset_srv_;
};

}  // namespace haf_grasp
