// The execution steps of a pick, shared by pick_client (one pick) and clear_table (many):
// one trajectory through robot_driver's execute_trajectory action, one gripper command.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <haf_grasp/ExecuteTrajectoryAction.h>
#include <haf_grasp/GripperCommand.h>
#include <ros/ros.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <string>

namespace haf_grasp {

struct StepOutcome {
  bool ok = false;
  std::string message;   ///< the driver's summary, or why not
  double seconds = 0.0;  ///< wall time of the step
};

/// Executes @p traj and waits for it (guard: its duration + @p guard_margin [s], then cancelled).
/// @param result receives the driver's result (final joint state, status), if any.
StepOutcome executeTrajectory(actionlib::SimpleActionClient<ExecuteTrajectoryAction>& exec,
                              const trajectory_msgs::JointTrajectory& traj,
                              ExecuteTrajectoryResultConstPtr* result = nullptr,
                              double guard_margin = 30.0);

/// Moves the gripper to @p width [m] and waits. @param reached receives the width reached [m].
StepOutcome commandGripper(ros::ServiceClient& gripper, double width, double* reached = nullptr);

}  // namespace haf_grasp
