#include "haf_grasp/ros/pick_steps.hpp"

#include <chrono>

namespace haf_grasp {

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

StepOutcome executeTrajectory(actionlib::SimpleActionClient<ExecuteTrajectoryAction>& exec,
                              const trajectory_msgs::JointTrajectory& traj,
                              ExecuteTrajectoryResultConstPtr* result, double guard_margin) {
  const auto t = std::chrono::steady_clock::now();
  StepOutcome out;
  ExecuteTrajectoryGoal eg;
  eg.trajectory = traj;
  exec.sendGoal(eg);
  const double guard =
      (traj.points.empty() ? 0.0 : traj.points.back().time_from_start.toSec()) + guard_margin;
  if (!exec.waitForResult(ros::Duration(guard))) {
    exec.cancelGoal();
    out.message = "execute_trajectory did not finish";
    out.seconds = since(t);
    return out;
  }
  const auto er = exec.getResult();
  if (result) *result = er;
  out.seconds = since(t);
  out.ok = exec.getState() == actionlib::SimpleClientGoalState::SUCCEEDED && er &&
           er->status == ExecuteTrajectoryResult::OK;
  out.message = er ? er->message : "no result";
  return out;
}

StepOutcome commandGripper(ros::ServiceClient& gripper, double width, double* reached) {
  const auto t = std::chrono::steady_clock::now();
  StepOutcome out;
  GripperCommand cmd;
  cmd.request.width = width;
  const bool called = gripper.call(cmd);
  out.ok = called && cmd.response.success;
  out.message =
      !called || cmd.response.message.empty() ? "service call failed" : cmd.response.message;
  if (reached) *reached = cmd.response.width;
  out.seconds = since(t);
  return out;
}

}  // namespace haf_grasp
