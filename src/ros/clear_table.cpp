#include "haf_grasp/ros/clear_table.hpp"

#include "haf_grasp/driver/sim_backend.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/pick_steps.hpp"
#include "haf_grasp/sim/world.hpp"

#include <haf_grasp/CaptureClouds.h>
#include <haf_grasp/GetObjectCloud.h>
#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace haf_grasp {

namespace {

using Clock = std::chrono::steady_clock;
using State = actionlib::SimpleClientGoalState;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The action's numbers are the ROS-free enums'.
static_assert(static_cast<int>(sim::StopReason::kEmpty) == ClearTableResult::STOP_EMPTY);
static_assert(static_cast<int>(sim::StopReason::kNoGrasp) == ClearTableResult::STOP_NO_GRASP);
static_assert(static_cast<int>(sim::StopReason::kFailureLimit) ==
              ClearTableResult::STOP_FAILURE_LIMIT);
static_assert(static_cast<int>(sim::StopReason::kAttemptLimit) ==
              ClearTableResult::STOP_ATTEMPT_LIMIT);
static_assert(static_cast<int>(sim::StopReason::kPreempted) == ClearTableResult::STOP_PREEMPTED);
static_assert(static_cast<int>(sim::StopReason::kError) == ClearTableResult::STOP_ERROR);
static_assert(static_cast<int>(sim::AttemptOutcome::kSuccess) ==
              ClearTableAttempt::OUTCOME_SUCCESS);
static_assert(static_cast<int>(sim::AttemptOutcome::kNoGrasp) ==
              ClearTableAttempt::OUTCOME_NO_GRASP);
static_assert(static_cast<int>(sim::AttemptOutcome::kNoPlan) == ClearTableAttempt::OUTCOME_NO_PLAN);
static_assert(static_cast<int>(sim::AttemptOutcome::kApproachCollision) ==
              ClearTableAttempt::OUTCOME_APPROACH_COLLISION);
static_assert(static_cast<int>(sim::AttemptOutcome::kEmpty) == ClearTableAttempt::OUTCOME_EMPTY);
static_assert(static_cast<int>(sim::AttemptOutcome::kSlipped) ==
              ClearTableAttempt::OUTCOME_SLIPPED);
static_assert(static_cast<int>(sim::AttemptOutcome::kExecutionError) ==
              ClearTableAttempt::OUTCOME_EXECUTION_ERROR);

constexpr uint8_t kNotPlanned = 255;

void setOutcome(ClearTableAttempt* a, sim::AttemptOutcome o, const std::string& message) {
  a->outcome = static_cast<uint8_t>(o);
  a->outcome_name = sim::toString(o);
  a->message = message;
}

/// The trajectory without the gripper joints: they hold whatever the fingers closed on.
trajectory_msgs::JointTrajectory armOnly(const trajectory_msgs::JointTrajectory& t,
                                         const planning::RobotModel& robot) {
  trajectory_msgs::JointTrajectory out;
  out.header = t.header;
  std::vector<std::size_t> keep;
  for (std::size_t j = 0; j < t.joint_names.size(); ++j)
    if (std::find(robot.arm_joint_names.begin(), robot.arm_joint_names.end(), t.joint_names[j]) !=
        robot.arm_joint_names.end()) {
      keep.push_back(j);
      out.joint_names.push_back(t.joint_names[j]);
    }
  for (const auto& p : t.points) {
    trajectory_msgs::JointTrajectoryPoint q;
    q.time_from_start = p.time_from_start;
    for (std::size_t j : keep) {
      q.positions.push_back(p.positions[j]);
      if (p.velocities.size() == t.joint_names.size()) q.velocities.push_back(p.velocities[j]);
    }
    out.points.push_back(q);
  }
  return out;
}

/// Points filling the basket's walls, @p step apart (table frame).
void appendWalls(pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<sim::Obstacle>& walls,
                 double step) {
  for (const auto& w : walls) {
    const Eigen::Vector3i n = (2 * w.half_extents / step).array().ceil().cast<int>().max(1);
    for (int i = 0; i <= n.x(); ++i)
      for (int j = 0; j <= n.y(); ++j)
        for (int k = 0; k <= n.z(); ++k) {
          const Eigen::Vector3d local(-w.half_extents.x() + 2 * w.half_extents.x() * i / n.x(),
                                      -w.half_extents.y() + 2 * w.half_extents.y() * j / n.y(),
                                      -w.half_extents.z() + 2 * w.half_extents.z() * k / n.z());
          const Eigen::Vector3d p = w.pose * local;
          cloud.points.emplace_back(p.x(), p.y(), p.z());
        }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
}

// The detected grasps (table frame) with those near an earlier failure moved to the end.
std::vector<GraspMsg> demoteFailed(const std::vector<GraspMsg>& grasps,
                                   const sim::FailedGrasps& failed) {
  std::vector<Eigen::Vector3d> centers, closings;
  for (const auto& g : grasps) {
    centers.emplace_back(g.center.x, g.center.y, g.center.z);
    closings.emplace_back(g.closing.x, g.closing.y, g.closing.z);
  }
  std::vector<GraspMsg> out;
  for (const std::size_t i : failed.order(centers, closings)) out.push_back(grasps[i]);
  return out;
}

// A grasp that was executed and failed is remembered; a removed object clears the memory.
void rememberOutcome(const ClearTableAttempt& a, int removed, sim::FailedGrasps* failed) {
  if (removed > 0) return failed->clear();
  const auto outcome = static_cast<sim::AttemptOutcome>(a.outcome);
  if (sim::isFailure(outcome) && outcome != sim::AttemptOutcome::kNoPlan)  // an executed grasp
    failed->remember(Eigen::Vector3d(a.grasp.center.x, a.grasp.center.y, a.grasp.center.z),
                     Eigen::Vector3d(a.grasp.closing.x, a.grasp.closing.y, a.grasp.closing.z));
}

}  // namespace

ClearTableParameters ClearTableParameters::read(const ros::NodeHandle& pnh, ParamReader* reader) {
  ClearTableParameters p;
  ParamReader local(pnh);
  ParamReader& r = reader ? *reader : local;
  r.get("robot", p.robot);
  r.get("robots_dir", p.robots_dir);
  r.get("table_frame", p.table_frame);
  r.get("world", p.world);
  r.get("max_attempts", p.max_attempts);
  r.get("max_consecutive_failures", p.max_consecutive_failures);
  r.get("max_grasps", p.max_grasps);
  r.get("basket_x", p.basket_x);
  r.get("basket_y", p.basket_y);
  r.get("basket_yaw", p.basket_yaw);
  r.get("basket_size", p.basket_size);
  r.get("basket_wall", p.basket_wall);
  r.get("basket_margin", p.basket_margin);
  r.get("detect_time", p.detect_time);
  r.get("plan_time", p.plan_time);
  r.get("held_width", p.held_width);
  r.get("server_wait", p.server_wait);
  r.get("failed_grasp_radius", p.failed_grasp_radius);
  r.get("failed_grasp_angle", p.failed_grasp_angle);
  if (p.robots_dir.empty()) p.robots_dir = HAF_GRASP_DEFAULT_ROBOTS_DIR;
  const std::string limits = sim::TaskLimits{p.max_attempts, p.max_consecutive_failures}.check();
  if (!limits.empty()) throw std::runtime_error("parameter ~" + limits);
  if (p.basket_size.size() != 3 ||
      !(p.basket_size[0] > 0 && p.basket_size[1] > 0 && p.basket_size[2] > 0))
    throw std::runtime_error("parameter ~basket_size must be 3 positive lengths [m]");
  if (!(p.basket_wall > 0.0)) throw std::runtime_error("parameter ~basket_wall must be > 0 m");
  if (!(p.basket_margin >= 0.0)) throw std::runtime_error("parameter ~basket_margin must be >= 0");
  if (p.max_grasps < 0) throw std::runtime_error("parameter ~max_grasps must be >= 0");
  if (!(p.detect_time >= 0.0 && p.plan_time >= 0.0))
    throw std::runtime_error("parameters ~detect_time and ~plan_time must be >= 0 s");
  if (!(p.held_width >= 0.0)) throw std::runtime_error("parameter ~held_width must be >= 0 m");
  if (!(p.failed_grasp_radius >= 0.0 && p.failed_grasp_angle >= 0.0 &&
        p.failed_grasp_angle <= kPi / 2))
    throw std::runtime_error(
        "parameters ~failed_grasp_radius must be >= 0 m and ~failed_grasp_angle in [0, pi/2] rad");
  if (p.table_frame.empty()) throw std::runtime_error("parameter ~table_frame must not be empty");
  return p;
}

ClearTable::ClearTable(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  ParamReader reader(pnh_);
  params_ = ClearTableParameters::read(pnh_, &reader);
  ROS_INFO_STREAM("clear_table: " << reader.summary());
  joint_state_sub_ = nh_.subscribe("joint_states", 1, &ClearTable::jointStateCallback, this);
  capture_client_ = nh_.serviceClient<CaptureClouds>(params_.world + "/capture");
  object_client_ = nh_.serviceClient<GetObjectCloud>(params_.world + "/object_cloud");
  gripper_client_ = nh_.serviceClient<GripperCommand>("gripper_command");
  detect_client_ =
      std::make_unique<actionlib::SimpleActionClient<CalcGraspsAction>>(nh_, "calc_grasps", true);
  plan_client_ =
      std::make_unique<actionlib::SimpleActionClient<PlanGraspAction>>(nh_, "plan_grasp", true);
  exec_client_ = std::make_unique<actionlib::SimpleActionClient<ExecuteTrajectoryAction>>(
      nh_, "execute_trajectory", true);
  server_ = std::make_unique<actionlib::SimpleActionServer<ClearTableAction>>(
      nh_, "clear_table", [this](const ClearTableGoalConstPtr& g) { execute(g); }, false);
  server_->start();
  ROS_INFO_STREAM("clear_table: serving " << nh_.resolveName("clear_table") << " (world "
                                          << nh_.resolveName(params_.world) << ")");
}

void ClearTable::jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  joint_state_ = *msg;
}

std::string ClearTable::taskFromGoal(const ClearTableGoal& goal, Task* task) const {
  const std::string mode = goal.mode.empty() ? "table" : goal.mode;
  if (mode != "table" && mode != "basket")
    return "unknown mode '" + goal.mode + "' (table or basket)";
  task->basket = mode == "basket";
  task->limits.max_attempts = goal.max_attempts == 0 ? params_.max_attempts : goal.max_attempts;
  task->limits.max_consecutive_failures = goal.max_consecutive_failures == 0
                                              ? params_.max_consecutive_failures
                                              : goal.max_consecutive_failures;
  const std::string limits = task->limits.check();
  if (!limits.empty()) return limits;
  const std::string robot = goal.robot.empty() ? params_.robot : goal.robot;
  const auto known = planning::listRobots(params_.robots_dir);
  if (std::find(known.begin(), known.end(), robot) == known.end()) {
    std::string list;
    for (const auto& r : known) list += (list.empty() ? "" : ", ") + r;
    return "unknown robot '" + robot + "' (available: " + list + ")";
  }
  try {
    task->robot = planning::loadRobotModel(params_.robots_dir, robot);
  } catch (const std::exception& e) {
    return std::string("robot model: ") + e.what();
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& j : task->robot.arm_joint_names)
      if (!joint_state_.name.empty() &&
          std::find(joint_state_.name.begin(), joint_state_.name.end(), j) ==
              joint_state_.name.end())
        return "robot_driver does not drive robot '" + robot + "' (joint_states has no " + j + ")";
  }
  const auto& bp = goal.basket_pose;
  const bool pose_zero = bp.position.x == 0 && bp.position.y == 0 && bp.position.z == 0 &&
                         bp.orientation.x == 0 && bp.orientation.y == 0 && bp.orientation.z == 0 &&
                         bp.orientation.w == 0;
  if (pose_zero) {
    task->basket_pose = Eigen::Translation3d(params_.basket_x, params_.basket_y, 0.0) *
                        Eigen::AngleAxisd(params_.basket_yaw, Eigen::Vector3d::UnitZ());
  } else {
    tf2::fromMsg(bp, task->basket_pose);
  }
  Eigen::Vector3d size;
  tf2::fromMsg(goal.basket_size, size);
  if (size.isZero())
    size = Eigen::Vector3d(params_.basket_size[0], params_.basket_size[1], params_.basket_size[2]);
  if (task->basket && !(size.minCoeff() > 0.0))
    return "basket_size must be three positive lengths (inner x, y, wall height) or all zero";
  if (task->basket &&
      !(size.x() > 2 * params_.basket_margin && size.y() > 2 * params_.basket_margin))
    return "the basket is narrower than twice ~basket_margin";
  task->basket_size = size;
  task->known_objects = goal.known_objects;
  return "";
}

ClearTable::View ClearTable::capture() {
  const auto t = Clock::now();
  CaptureClouds srv;
  if (!capture_client_.call(srv) || srv.response.clouds.empty())
    throw std::runtime_error("no cloud from " + capture_client_.getService());
  View v;
  v.cloud = srv.response.clouds.front();
  v.more.assign(srv.response.clouds.begin() + 1, srv.response.clouds.end());
  v.objects_left = srv.response.objects_left;
  v.seconds = since(t);
  return v;
}

bool ClearTable::detect(const Task& task, const View& view, std::vector<GraspMsg>* grasps,
                        std::string* why) {
  CalcGraspsGoal g;
  g.cloud = view.cloud;
  g.additional_clouds = view.more;  // a second camera (the paper's two Kinects), fused by tf
  g.grasp_frame = params_.table_frame;
  g.max_grasps = static_cast<uint32_t>(params_.max_grasps);
  g.max_time = ros::Duration(params_.detect_time);
  if (task.basket) {  // search the inside only: its axis-aligned bounding box, then filter
    const Eigen::Vector2d half =
        task.basket_size.head<2>() / 2 - Eigen::Vector2d::Constant(params_.basket_margin);
    const Eigen::Matrix2d rot = task.basket_pose.linear().topLeftCorner<2, 2>().cwiseAbs();
    const Eigen::Vector2d extent = rot * half;
    g.use_search_center = true;
    g.search_center.x = task.basket_pose.translation().x();
    g.search_center.y = task.basket_pose.translation().y();
    g.search_size_x = static_cast<float>(2 * extent.x());
    g.search_size_y = static_cast<float>(2 * extent.y());
  }
  if (task.known_objects) {
    GetObjectCloud srv;
    srv.request.id = -1;
    if (object_client_.call(srv) && srv.response.success && srv.response.cloud.width > 0)
      g.object_model = srv.response.cloud;
  }
  detect_client_->sendGoal(g);
  const double guard = params_.detect_time > 0.0 ? params_.detect_time + 30.0 : 300.0;
  if (!detect_client_->waitForResult(ros::Duration(guard))) {
    detect_client_->cancelGoal();
    *why = "calc_grasps did not finish";
    return false;
  }
  const auto r = detect_client_->getResult();
  if (detect_client_->getState() != State::SUCCEEDED || !r || r->grasps.empty()) {
    *why = r ? (r->message.empty() ? "no grasp" : r->message) : "calc_grasps: no result";
    return false;
  }
  for (const auto& gm : r->grasps) {
    Eigen::Vector3d c;
    tf2::fromMsg(gm.center, c);
    if (!task.basket ||
        sim::insideBasket(c, task.basket_pose, task.basket_size.head<2>(), params_.basket_margin))
      grasps->push_back(gm);
  }
  if (grasps->empty()) *why = "no grasp inside the basket";
  return !grasps->empty();
}

sensor_msgs::PointCloud2 ClearTable::planningCloud(const Task& task,
                                                   const sensor_msgs::PointCloud2& cloud) {
  pcl::PointCloud<pcl::PointXYZ> pts = ros_conversions::cloudFromMessage(cloud);
  const geometry_msgs::TransformStamped tf = tf_buffer_.lookupTransform(
      params_.table_frame, cloud.header.frame_id, ros::Time(0), ros::Duration(2.0));
  ros_conversions::transformCloud(pts, tf2::transformToEigen(tf));
  if (task.basket) {
    pcl::PointCloud<pcl::PointXYZ> finite;
    for (const auto& p : pts.points)
      if (std::isfinite(p.x)) finite.points.push_back(p);
    appendWalls(finite,
                sim::basketWalls(task.basket_pose, task.basket_size.head<2>(), task.basket_size.z(),
                                 params_.basket_wall),
                0.005);
    pts = finite;
  }
  std_msgs::Header h = cloud.header;
  h.frame_id = params_.table_frame;
  return ros_conversions::cloudToMessage(pts, h);
}

PlanGraspResultConstPtr ClearTable::plan(const Task& task, const View& view,
                                         const std::vector<GraspMsg>& grasps, std::string* why) {
  PlanGraspGoal g;
  g.grasps = grasps;
  try {
    g.cloud = planningCloud(task, view.cloud);
  } catch (const std::exception& e) {
    *why = std::string("planning cloud: ") + e.what();
    return nullptr;
  }
  g.robot = task.robot.name;
  g.table_frame = params_.table_frame;
  g.max_time = ros::Duration(params_.plan_time);
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    g.start_state = joint_state_;
  }
  plan_client_->sendGoal(g);
  const double guard = params_.plan_time > 0.0 ? params_.plan_time + 30.0 : 300.0;
  if (!plan_client_->waitForResult(ros::Duration(guard))) {
    plan_client_->cancelGoal();
    *why = "plan_grasp did not finish";
    return nullptr;
  }
  const auto r = plan_client_->getResult();
  if (!r)
    *why = "plan_grasp: no result";
  else if (r->status != PlanGraspResult::OK)
    *why = r->message;
  return r;
}

double ClearTable::gripperWidth(const Task& task, const sensor_msgs::JointState& state) const {
  std::vector<double> g;
  for (const auto& name : task.robot.gripper_joint_names) {
    const auto it = std::find(state.name.begin(), state.name.end(), name);
    if (it == state.name.end() || state.position.size() != state.name.size()) return 0.0;
    g.push_back(state.position[static_cast<std::size_t>(it - state.name.begin())]);
  }
  return driver::gripperWidth(task.robot, g, 0.0);
}

void ClearTable::executePick(const Task& task, const PlanGraspResult& plan, ClearTableAttempt* a) {
  const auto t = Clock::now();
  auto fail = [&](const std::string& step, const std::string& why) {
    setOutcome(a, sim::AttemptOutcome::kExecutionError, step + ": " + why);
    a->execution_time = static_cast<float>(since(t));
  };
  const StepOutcome open = commandGripper(gripper_client_, plan.open_width);
  if (!open.ok) return fail("open gripper", open.message);
  const StepOutcome approach = executeTrajectory(*exec_client_, plan.approach);
  if (!approach.ok) return fail("approach", approach.message);
  ExecuteTrajectoryResultConstPtr closed, lifted;
  const StepOutcome close = executeTrajectory(*exec_client_, plan.final_approach, &closed);
  const bool collision = !close.ok && closed &&
                         closed->status == ExecuteTrajectoryResult::BACKEND_ERROR &&
                         close.message.find("approach collision") != std::string::npos;
  if (!close.ok && !collision) return fail("final approach", close.message);
  a->width_closed = closed ? static_cast<float>(gripperWidth(task, closed->final_state)) : 0.0f;
  // Lift (a retreat after a collision); the gripper joints hold what the fingers closed on.
  const StepOutcome lift =
      executeTrajectory(*exec_client_, armOnly(plan.lift, task.robot), &lifted);
  if (!lift.ok) return fail("lift", lift.message);
  a->width_lifted = lifted ? static_cast<float>(gripperWidth(task, lifted->final_state)) : 0.0f;
  const StepOutcome drop = commandGripper(gripper_client_, task.robot.max_opening_width);
  a->execution_time = static_cast<float>(since(t));
  if (!drop.ok) return fail("drop", drop.message);
  if (collision) return setOutcome(a, sim::AttemptOutcome::kApproachCollision, close.message);
  const sim::GripperReading reading{plan.open_width, a->width_closed, a->width_lifted};
  const sim::AttemptOutcome outcome = sim::pickOutcome(reading, params_.held_width);
  setOutcome(a, outcome, sim::describePick(outcome, reading));
}

ClearTableAttempt ClearTable::runAttempt(const Task& task, const View& view, int index,
                                         const sim::FailedGrasps& failed) {
  ClearTableAttempt a;
  a.index = index;
  a.plan_status = kNotPlanned;
  a.objects_left = -1;
  auto t = Clock::now();
  std::vector<GraspMsg> grasps;
  std::string why;
  const bool found = detect(task, view, &grasps, &why);
  a.detection_time = static_cast<float>(view.seconds + since(t));
  a.grasps_detected = static_cast<uint32_t>(grasps.size());
  if (!found) {
    setOutcome(&a, sim::AttemptOutcome::kNoGrasp, why);
    return a;
  }
  grasps = demoteFailed(grasps, failed);
  t = Clock::now();
  const auto pr = plan(task, view, grasps, &why);
  a.planning_time = static_cast<float>(since(t));
  if (pr) a.plan_status = pr->status;
  if (!pr || pr->status != PlanGraspResult::OK) {
    setOutcome(&a, sim::AttemptOutcome::kNoPlan, why);
    return a;
  }
  a.grasp = pr->grasp;
  executePick(task, *pr, &a);
  return a;
}

void ClearTable::execute(const ClearTableGoalConstPtr& goal) {
  ClearTableResult result;
  result.objects_left = -1;
  auto finish = [&](sim::StopReason reason, const std::string& message) {
    result.stop_reason = static_cast<uint8_t>(reason);
    result.stop_name = sim::toString(reason);
    result.message = message;
    ROS_INFO_STREAM("clear_table: " << result.stop_name << ": " << message << " ("
                                    << result.successes << " of " << result.attempts
                                    << " attempts succeeded, " << result.objects_removed
                                    << " objects removed)");
    if (reason == sim::StopReason::kPreempted)
      server_->setPreempted(result, message);
    else if (reason == sim::StopReason::kError)
      server_->setAborted(result, message);
    else
      server_->setSucceeded(result, message);
  };
  Task task;
  const std::string refused = taskFromGoal(*goal, &task);
  if (!refused.empty()) {
    result.message = refused;
    result.stop_reason = static_cast<uint8_t>(sim::StopReason::kError);
    result.stop_name = "refused";
    ROS_WARN_STREAM("clear_table: goal refused: " << refused);
    server_->setAborted(result, refused);
    return;
  }
  sim::TaskLoop loop(task.limits);
  sim::FailedGrasps failed({params_.failed_grasp_radius, params_.failed_grasp_angle});
  try {
    View view = capture();
    while (true) {
      result.objects_left = view.objects_left;
      if (const auto stop = loop.beforeAttempt(view.objects_left, server_->isPreemptRequested()))
        return finish(*stop, "stopped before attempt " + std::to_string(loop.attempts()));
      ClearTableAttempt a = runAttempt(task, view, loop.attempts(), failed);
      const int before = view.objects_left;
      view = capture();  // the world after the attempt; the next attempt detects on it
      a.objects_left = view.objects_left;
      const bool ok = a.outcome == ClearTableAttempt::OUTCOME_SUCCESS;
      const int removed = before >= 0 && view.objects_left >= 0
                              ? std::max(0, before - view.objects_left)
                              : (ok ? 1 : 0);
      const auto stop = loop.afterAttempt(static_cast<sim::AttemptOutcome>(a.outcome), removed);
      rememberOutcome(a, removed, &failed);
      result.records.push_back(a);
      result.attempts = loop.attempts();
      result.successes = loop.successes();
      result.objects_removed = loop.removed();
      result.objects_left = view.objects_left;
      ClearTableFeedback fb;
      fb.last = a;
      fb.attempts = result.attempts;
      fb.successes = result.successes;
      fb.objects_left = result.objects_left;
      server_->publishFeedback(fb);
      ROS_INFO_STREAM("clear_table: attempt " << a.index << ": " << a.outcome_name << " ("
                                              << a.message << "), " << view.objects_left
                                              << " left");
      if (stop) return finish(*stop, "after attempt " + std::to_string(a.index) + ": " + a.message);
    }
  } catch (const std::exception& e) {
    finish(sim::StopReason::kError, e.what());
  }
}

}  // namespace haf_grasp
