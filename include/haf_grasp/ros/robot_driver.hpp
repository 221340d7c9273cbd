// The robot_driver node: action "execute_trajectory" (haf_grasp/ExecuteTrajectory), service
// "gripper_command" (haf_grasp/GripperCommand) and sensor_msgs/JointState on "joint_states" at
// ~rate, around the ROS-free driver::Driver with a DriverBackend (~backend: "sim" =
// driver::SimBackend; a real arm's SDK is another DriverBackend, see doc/pipeline.md).
#pragma once

#include "haf_grasp/driver/driver.hpp"
#include "haf_grasp/ros/parameters.hpp"

#include <actionlib/server/simple_action_server.h>
#include <haf_grasp/ExecuteTrajectoryAction.h>
#include <haf_grasp/GripperCommand.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace haf_grasp {

/// Private parameters (doc/pipeline.md), each with a default (the node logs the ones it took by
/// default): ~robot ("schunk_lwa"), ~robots_dir ("" = the package's
/// config/robots), ~backend ("sim"), ~rate [Hz] (100), ~table_frame ("table"),
/// ~publish_base_tf (true: static tf table_frame -> the robot's base link from its YAML),
/// ~start_tolerance [rad] (0.01), ~gripper_speed [m/s] (0.05, sim), ~gripper_timeout [s] (10),
/// ~initial_joints (arm joints, [] = home), ~initial_gripper_width [m] (< 0 = open),
/// ~interpolation ("linear": the planner's joint-space segments; "cubic": Hermite, sim).
/// Backend "world" (driver::WorldBackend: the sim arm whose gripper acts in the sim_world node):
/// ~world_service ("sim_world/execute_grasp"), ~time_scale (1: trajectories and gripper run this
/// many times faster than real time), ~tip_offset [m] (< 0: from the URDF's finger links).
struct RobotDriverParameters {
  std::string robot = "schunk_lwa", robots_dir, backend = "sim", table_frame = "table";
  double rate = 100.0;
  bool publish_base_tf = true;
  double start_tolerance = 0.01, gripper_speed = 0.05, gripper_timeout = 10.0;
  std::vector<double> initial_joints;
  double initial_gripper_width = -1.0;
  std::string interpolation = "linear";
  std::string world_service = "sim_world/execute_grasp";
  double time_scale = 1.0, tip_offset = -1.0;

  /// Parameters not set keep the defaults above and are listed in `reader->defaulted()`.
  /// @throw std::runtime_error naming the parameter if it has the wrong type or is invalid.
  static RobotDriverParameters read(const ros::NodeHandle& pnh, ParamReader* reader = nullptr);
};

/// Goal policy: one trajectory at a time (actionlib::SimpleActionServer). A cancel or a new goal
/// preempts the running one: the arm stops where it is (result PREEMPTED with that state), then
/// the new goal is checked against that state. A refused trajectory (names, limits, velocities,
/// timing, start) is ABORTED at once with the named status and the reason; the arm does not move.
class RobotDriver {
 public:
  /// @throw std::runtime_error (bad parameter, unknown backend) or planning::RobotModelError.
  RobotDriver(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~RobotDriver();
  RobotDriver(const RobotDriver&) = delete;
  RobotDriver& operator=(const RobotDriver&) = delete;

 private:
  using ActionServer = actionlib::SimpleActionServer<ExecuteTrajectoryAction>;
  double now() const;  // [s] monotonic, since construction
  void execute(const ExecuteTrajectoryGoalConstPtr& goal);
  bool gripperCommand(GripperCommand::Request& req, GripperCommand::Response& res);
  void publishState();
  sensor_msgs::JointState armState(const driver::DriverState& s) const;

  ros::NodeHandle nh_, pnh_;
  RobotDriverParameters params_;
  std::chrono::steady_clock::time_point t0_;
  std::mutex driver_mutex_;
  std::unique_ptr<driver::Driver> driver_;
  std::vector<std::string>
      extra_joints_;  // other movable URDF joints, published at extra_positions_
  std::vector<double> extra_positions_;
  ros::Publisher joint_state_pub_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  // The state timer and the gripper service run on their own queues and threads, so a blocking
  // gripper command or a busy action thread never delays /joint_states.
  ros::CallbackQueue state_queue_, service_queue_;
  ros::NodeHandle state_nh_, service_nh_;
  ros::SteadyTimer state_timer_;
  ros::ServiceServer gripper_srv_;
  std::unique_ptr<ros::AsyncSpinner> state_spinner_, service_spinner_;
  std::unique_ptr<ActionServer> server_;
};

}  // namespace haf_grasp
