#include "haf_grasp/ros/pick_client.hpp"

#include "haf_grasp/core/table_frame.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/pick_steps.hpp"

#include <actionlib/client/simple_action_client.h>
#include <haf_grasp/ExecuteTrajectoryAction.h>
#include <haf_grasp/GripperCommand.h>
#include <haf_grasp/PlanGraspAction.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>

namespace haf_grasp {

namespace {

using Clock = std::chrono::steady_clock;
using State = actionlib::SimpleClientGoalState;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

PickClient::PickClient(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), cloud_(HAF_GRASP_DEMO_CLOUD) {
  ParamReader r(pnh_);
  r.get("cloud", cloud_);
  r.get("cloud_frame", cloud_frame_);
  r.get("fit_table", fit_table_);
  r.get("table_frame", table_frame_);
  r.get("robot", robot_);
  r.get("profile", profile_);
  r.get("max_grasps", max_grasps_);
  r.get("detect_time", detect_time_);
  r.get("plan_time", plan_time_);
  r.get("server_wait", server_wait_);
  r.get("wait", wait_);
  r.get("keep_alive", keep_alive_);
  ROS_INFO_STREAM("pick_client: " << r.summary());
  if (cloud_.empty())
    throw std::runtime_error(
        "parameter ~cloud must not be empty (a .pcd path or a PointCloud2 topic)");
  if (cloud_ == HAF_GRASP_DEMO_CLOUD)
    ROS_WARN_STREAM("pick_client: no ~cloud given: picking in the bundled demo scene "
                    << cloud_ << " (points in " << table_frame_ << ")");
  if (table_frame_.empty()) throw std::runtime_error("parameter ~table_frame must not be empty");
  if (max_grasps_ < 0)
    throw std::runtime_error("parameter ~max_grasps must be >= 0 (0 = grasp_server's ~max_grasps)");
  if (!(detect_time_ >= 0.0))
    throw std::runtime_error(
        "parameter ~detect_time must be >= 0 s (0 = grasp_server's ~max_time)");
  if (!(plan_time_ >= 0.0)) throw std::runtime_error("parameter ~plan_time must be >= 0 s");
  cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("cloud", 1, true);
}

Eigen::Isometry3d PickClient::fitTableFrame(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  const TableFit fit = fitTable(cloud, TableFitParameters{});
  if (!fit.found) throw std::runtime_error("no table plane found in the cloud");
  return fit.table_from_input;
}

namespace {

/// A stage that failed: the exit code, the stage's name and why.
struct StageFailed {
  int code;
  std::string stage, message;
};

}  // namespace

sensor_msgs::PointCloud2 PickClient::acquireCloud() {
  sensor_msgs::PointCloud2 cloud;
  pcl::PointCloud<pcl::PointXYZ> pcl_cloud;
  try {
    if (endsWith(cloud_, ".pcd")) {
      pcl_cloud = loadCloud(cloud_);
      std_msgs::Header h;
      h.frame_id = cloud_frame_.empty() ? table_frame_ : cloud_frame_;
      h.stamp = ros::Time(0);
      cloud = ros_conversions::cloudToMessage(pcl_cloud, h);
    } else {
      const auto msg =
          ros::topic::waitForMessage<sensor_msgs::PointCloud2>(cloud_, nh_, ros::Duration(wait_));
      if (!msg)
        throw StageFailed{kUnavailable, "cloud",
                          "no cloud on " + cloud_ + " within " + std::to_string(wait_) + " s"};
      cloud = *msg;
      if (fit_table_) pcl_cloud = ros_conversions::cloudFromMessage(cloud);
    }
  } catch (const std::exception& e) {
    throw StageFailed{kUnavailable, "cloud", e.what()};
  }
  if (fit_table_) {
    if (cloud.header.frame_id == table_frame_)
      throw StageFailed{
          kBadParameters, "cloud",
          "fit_table needs a cloud frame other than the table frame '" + table_frame_ + "'"};
    try {
      geometry_msgs::TransformStamped tf = tf2::eigenToTransform(fitTableFrame(pcl_cloud));
      tf.header.frame_id = table_frame_;
      tf.header.stamp = ros::Time::now();
      tf.child_frame_id = cloud.header.frame_id;
      static_tf_.sendTransform(tf);
      ROS_INFO_STREAM("pick_client: table frame fitted: " << table_frame_ << " -> "
                                                          << cloud.header.frame_id);
    } catch (const std::exception& e) {
      throw StageFailed{kDetectFailed, "table", e.what()};
    }
  }
  cloud_pub_.publish(cloud);
  ROS_INFO_STREAM("pick_client: cloud " << cloud_ << ": " << cloud.width * cloud.height
                                        << " points in " << cloud.header.frame_id);
  return cloud;
}

CalcGraspsResultConstPtr PickClient::detectGrasps(
    actionlib::SimpleActionClient<CalcGraspsAction>& detect, const sensor_msgs::PointCloud2& cloud,
    nlohmann::json* stages) {
  const auto t = Clock::now();
  CalcGraspsGoal dg;
  dg.cloud = cloud;
  dg.grasp_frame = table_frame_;
  dg.profile = profile_;
  dg.max_grasps = static_cast<uint32_t>(max_grasps_);
  dg.max_time = ros::Duration(detect_time_);
  detect.sendGoal(dg);
  if (!detect.waitForResult(ros::Duration(detect_time_ > 0.0 ? detect_time_ + 30.0 : 300.0))) {
    detect.cancelGoal();
    throw StageFailed{kDetectFailed, "detect", "calc_grasps did not finish"};
  }
  const auto dr = detect.getResult();
  (*stages)["detect"] = since(t);
  if (detect.getState() != State::SUCCEEDED || !dr || dr->grasps.empty())
    throw StageFailed{kDetectFailed, "detect",
                      dr ? (dr->message.empty() ? "no grasp" : dr->message) : "no result"};
  ROS_INFO_STREAM("pick_client: detect: " << dr->message);
  return dr;
}

PlanGraspResultConstPtr PickClient::planApproach(
    actionlib::SimpleActionClient<PlanGraspAction>& plan, const sensor_msgs::PointCloud2& cloud,
    const CalcGraspsResult& dr, nlohmann::json* stages) {
  const auto t = Clock::now();
  PlanGraspGoal pg;
  pg.grasps = dr.grasps;
  pg.cloud = cloud;
  pg.robot = robot_;
  pg.table_frame = table_frame_;
  pg.max_time = ros::Duration(plan_time_);
  // Plan from where the arm is (robot_driver's joint_states); without one, from home.
  if (const auto js = ros::topic::waitForMessage<sensor_msgs::JointState>("joint_states", nh_,
                                                                          ros::Duration(2.0)))
    pg.start_state = *js;
  else
    ROS_WARN("pick_client: no joint_states within 2 s: planning from the home pose");
  plan.sendGoal(pg);
  if (!plan.waitForResult(ros::Duration(plan_time_ > 0.0 ? plan_time_ + 30.0 : 300.0))) {
    plan.cancelGoal();
    throw StageFailed{kPlanFailed, "plan", "plan_grasp did not finish"};
  }
  const auto pr = plan.getResult();
  (*stages)["plan"] = since(t);
  if (plan.getState() != State::SUCCEEDED || !pr || pr->status != PlanGraspResult::OK)
    throw StageFailed{kPlanFailed, "plan", pr ? pr->message : "no result"};
  ROS_INFO_STREAM("pick_client: plan: " << pr->message);
  return pr;
}

void PickClient::executePlan(actionlib::SimpleActionClient<ExecuteTrajectoryAction>& exec,
                             ros::ServiceClient& gripper, const PlanGraspResult& pr,
                             nlohmann::json* stages) {
  const StepOutcome open = commandGripper(gripper, pr.open_width);
  if (!open.ok) throw StageFailed{kExecuteFailed, "open_gripper", open.message};
  (*stages)["open_gripper"] = open.seconds;
  ROS_INFO_STREAM("pick_client: open gripper: " << open.message);
  const std::pair<const char*, const trajectory_msgs::JointTrajectory*> steps[] = {
      {"approach", &pr.approach},
      {"final_approach_and_close", &pr.final_approach},
      {"lift", &pr.lift}};
  for (const auto& [name, traj] : steps) {
    const StepOutcome step = executeTrajectory(exec, *traj);
    (*stages)[name] = step.seconds;
    if (!step.ok) throw StageFailed{kExecuteFailed, name, step.message};
    ROS_INFO_STREAM("pick_client: " << name << ": " << step.message);
  }
}

int PickClient::run() {
  nlohmann::json out;
  out["robot"] = robot_;
  out["cloud"] = cloud_;
  nlohmann::json& stages = out["stages"];
  const auto t_all = Clock::now();
  int code = kOk;
  std::string failed_stage, message = "picked";
  try {
    const auto t = Clock::now();
    const sensor_msgs::PointCloud2 cloud = acquireCloud();
    stages["cloud"] = since(t);
    actionlib::SimpleActionClient<CalcGraspsAction> detect("calc_grasps", true);
    actionlib::SimpleActionClient<PlanGraspAction> plan("plan_grasp", true);
    actionlib::SimpleActionClient<ExecuteTrajectoryAction> exec("execute_trajectory", true);
    ros::ServiceClient gripper = nh_.serviceClient<GripperCommand>("gripper_command");
    if (!detect.waitForServer(ros::Duration(server_wait_)) ||
        !plan.waitForServer(ros::Duration(server_wait_)) ||
        !exec.waitForServer(ros::Duration(server_wait_)) ||
        !gripper.waitForExistence(ros::Duration(server_wait_)))
      throw StageFailed{
          kUnavailable, "servers",
          "calc_grasps, plan_grasp, execute_trajectory or gripper_command not available"};
    const auto dr = detectGrasps(detect, cloud, &stages);
    out["grasps"] = dr->grasps.size();
    out["best_score"] = dr->grasps.front().score;
    const auto pr = planApproach(plan, cloud, *dr, &stages);
    out["grasp_index"] = pr->grasp_index;
    out["planning_time"] = pr->planning_time;
    executePlan(exec, gripper, *pr, &stages);
  } catch (const StageFailed& f) {
    code = f.code;
    failed_stage = f.stage;
    message = f.message;
  }
  out["exit_code"] = code;
  out["failed_stage"] = failed_stage;
  out["message"] = message;
  out["total_time"] = since(t_all);
  std::cout << out.dump() << std::endl;
  if (code == kOk)
    ROS_INFO_STREAM("pick_client: done in " << since(t_all) << " s");
  else
    ROS_ERROR_STREAM("pick_client: " << failed_stage << " failed: " << message);
  if (keep_alive_) ros::waitForShutdown();
  return code;
}

}  // namespace haf_grasp
