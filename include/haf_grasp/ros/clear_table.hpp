// The clear_table node: action "clear_table" (haf_grasp/ClearTable), the paper's experiments as
// a ROS task (IJRR 2015 sections 8.2, 8.3). Per attempt: capture (sim_world's ~capture) ->
// calc_grasps (grasp_server) -> plan_grasp (approach_planner; it tries the ranked grasps in
// order, so an unreachable one gives way to the next) -> open, approach, final approach + close,
// lift (execute_trajectory / gripper_command of robot_driver) -> the gripper's width reading
// tells whether it holds something -> open (drop into the bin). The stop rules are
// sim::TaskLoop's, shared with the benchmark.
#pragma once

#include "haf_grasp/planning/robot_model.hpp"
#include "haf_grasp/ros/grasp_msg.hpp"
#include "haf_grasp/ros/parameters.hpp"
#include "haf_grasp/sim/world_task.hpp"

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <haf_grasp/ClearTableAction.h>
#include <haf_grasp/ExecuteTrajectoryAction.h>
#include <haf_grasp/PlanGraspAction.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <Eigen/Geometry>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace haf_grasp {

/// Private parameters, each with a default (logged when used): ~robot ("schunk_lwa"),
/// ~robots_dir ("" = the package's config/robots), ~table_frame ("table"), ~world ("sim_world":
/// namespace of the world's capture and object_cloud services), ~max_attempts (10),
/// ~max_consecutive_failures (2), ~basket_x, ~basket_y [m], ~basket_yaw [rad] (0, 0, 0),
/// ~basket_size [m] ([0.34, 0.34, 0.12]: inner x, y, wall height: sim_world's basket scene),
/// ~basket_wall [m] (0.02: wall thickness, for the planner's obstacle points), ~basket_margin [m]
/// (0.02: grasp centres at least this far inside the walls), ~max_grasps (0 = grasp_server's),
/// ~detect_time, ~plan_time [s] (0 = the servers'), ~held_width [m] (0.005: a larger width
/// reading after the lift = holding), ~server_wait [s] (30).
struct ClearTableParameters {
  std::string robot = "schunk_lwa", robots_dir, table_frame = "table", world = "sim_world";
  int max_attempts = 10, max_consecutive_failures = 2, max_grasps = 0;
  double basket_x = 0.0, basket_y = 0.0, basket_yaw = 0.0;
  std::vector<double> basket_size = {0.34, 0.34, 0.12};
  double basket_wall = 0.02, basket_margin = 0.02;
  double detect_time = 0.0, plan_time = 0.0, held_width = 0.005, server_wait = 30.0;
  /// Grasps near one that failed since the last removed object are tried last
  /// (sim::FailedGrasps): [m] centre distance (0 = off) and [rad] closing-axis angle.
  double failed_grasp_radius = 0.02, failed_grasp_angle = 20.0 * kPi / 180.0;

  /// @throw std::runtime_error naming the parameter if it has the wrong type or is invalid.
  static ClearTableParameters read(const ros::NodeHandle& pnh, ParamReader* reader = nullptr);
};

/// Goal policy: one task at a time (SimpleActionServer). A bad goal (unknown mode or robot, a
/// robot other than robot_driver's, negative limits or basket size) is ABORTED at once with the
/// reason; the node keeps serving. A cancel stops the task between attempts (PREEMPTED with the
/// counts so far). A stage that fails for another reason than the grasp (no capture, a server
/// gone) ends the task with STOP_ERROR (ABORTED).
class ClearTable {
 public:
  /// @throw std::runtime_error (bad parameter).
  ClearTable(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  /// A goal with the parameters' defaults filled in.
  struct Task {
    sim::TaskLimits limits;
    bool basket = false;
    Eigen::Isometry3d basket_pose = Eigen::Isometry3d::Identity();  ///< table_T_basket
    Eigen::Vector3d basket_size = Eigen::Vector3d::Zero();          ///< inner x, y, height
    bool known_objects = false;
    planning::RobotModel robot;
  };
  /// A captured view: the camera cloud and the objects left (ground truth, -1 unknown).
  struct View {
    sensor_msgs::PointCloud2 cloud;
    std::vector<sensor_msgs::PointCloud2>
        more;  ///< the world's further cameras, fused by calc_grasps
    int objects_left = -1;
    double seconds = 0.0;
  };

  void execute(const ClearTableGoalConstPtr& goal);
  /// "" and @p task filled, or why the goal is refused.
  std::string taskFromGoal(const ClearTableGoal& goal, Task* task) const;
  /// @throw std::runtime_error if the world cannot be captured.
  View capture();
  ClearTableAttempt runAttempt(const Task& task, const View& view, int index,
                               const sim::FailedGrasps& failed);
  bool detect(const Task& task, const View& view, std::vector<GraspMsg>* grasps, std::string* why);
  PlanGraspResultConstPtr plan(const Task& task, const View& view,
                               const std::vector<GraspMsg>& grasps, std::string* why);
  void executePick(const Task& task, const PlanGraspResult& plan, ClearTableAttempt* a);
  /// The camera cloud in the table frame, plus the basket walls as points (basket mode).
  sensor_msgs::PointCloud2 planningCloud(const Task& task, const sensor_msgs::PointCloud2& cloud);
  double gripperWidth(const Task& task, const sensor_msgs::JointState& state) const;
  void jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg);

  ros::NodeHandle nh_, pnh_;
  ClearTableParameters params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  mutable std::mutex state_mutex_;
  sensor_msgs::JointState joint_state_;  // latest robot_driver state
  ros::Subscriber joint_state_sub_;
  ros::ServiceClient capture_client_, object_client_, gripper_client_;
  std::unique_ptr<actionlib::SimpleActionClient<CalcGraspsAction>> detect_client_;
  std::unique_ptr<actionlib::SimpleActionClient<PlanGraspAction>> plan_client_;
  std::unique_ptr<actionlib::SimpleActionClient<ExecuteTrajectoryAction>> exec_client_;
  std::unique_ptr<actionlib::SimpleActionServer<ClearTableAction>> server_;
};

}  // namespace haf_grasp
