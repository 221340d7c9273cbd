#include "haf_grasp/ros/approach_planner.hpp"

#include "haf_grasp/driver/sim_backend.hpp"
#include "haf_grasp/planning/kinematics.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/planning_markers.hpp"
#include "haf_grasp/ros/trajectory_conversions.hpp"

#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <sstream>
#include <thread>

namespace haf_grasp {

namespace {

/// Status + message of an aborted goal.
struct Abort : std::runtime_error {
  Abort(uint8_t s, const std::string& m) : std::runtime_error(m), status(s) {}
  uint8_t status;
};

std::string robotsDirOrDefault(const std::string& dir) {
  return dir.empty() ? std::string(HAF_GRASP_DEFAULT_ROBOTS_DIR) : dir;
}

template <class T>
void inRange(const std::string& name, T value, T lo, T hi) {
  if (value >= lo && value <= hi) return;
  std::ostringstream s;
  s << "parameter " << name << " must be in [" << lo << ", " << hi << "] (got " << value << ")";
  throw std::runtime_error(s.str());
}

ApproachPlannerConfig toConfig(const ApproachPlannerParameters& p) {
  ApproachPlannerConfig c = ApproachPlannerConfig::__getDefault__();
  c.robot = p.robot;
  c.table_frame = p.table_frame;
  c.tf_timeout = p.tf_timeout;
  c.max_time = p.max_time;
  c.max_grasps = p.max_grasps;
  c.publish_markers = p.publish_markers;
  c.robots_dir = p.robots_dir;
  c.ompl_planner = p.planner.ompl_planner;
  c.planning_time = p.planner.planning_time;
  c.max_path_failures_per_grasp = p.planner.max_path_failures_per_grasp;
  c.pre_grasp_distance = p.planner.pre_grasp_distance;
  c.lift_height = p.planner.lift_height;
  c.velocity_scale = p.planner.velocity_scale;
  c.cartesian_speed = p.planner.cartesian_speed;
  c.random_seed = static_cast<int>(p.planner.random_seed);
  return c;
}

ApproachPlannerParameters fromConfig(const ApproachPlannerConfig& c, ApproachPlannerParameters p) {
  p.robot = c.robot;
  p.table_frame = c.table_frame;
  p.tf_timeout = c.tf_timeout;
  p.max_time = c.max_time;
  p.max_grasps = c.max_grasps;
  p.publish_markers = c.publish_markers;
  p.robots_dir = c.robots_dir;
  p.planner.ompl_planner = c.ompl_planner;
  p.planner.planning_time = c.planning_time;
  p.planner.max_path_failures_per_grasp = c.max_path_failures_per_grasp;
  p.planner.pre_grasp_distance = c.pre_grasp_distance;
  p.planner.lift_height = c.lift_height;
  p.planner.velocity_scale = c.velocity_scale;
  p.planner.cartesian_speed = c.cartesian_speed;
  p.planner.random_seed = static_cast<unsigned int>(std::max(0, c.random_seed));
  return p;
}

/// The parameters whose change makes the cached planners stale.
bool samePlanners(const ApproachPlannerParameters& a, const ApproachPlannerParameters& b) {
  const ApproachPlannerConfig x = toConfig(a), y = toConfig(b);
  return x.robots_dir == y.robots_dir && x.ompl_planner == y.ompl_planner &&
         x.planning_time == y.planning_time &&
         x.max_path_failures_per_grasp == y.max_path_failures_per_grasp &&
         x.pre_grasp_distance == y.pre_grasp_distance && x.lift_height == y.lift_height &&
         x.velocity_scale == y.velocity_scale && x.cartesian_speed == y.cartesian_speed &&
         x.random_seed == y.random_seed;
}

uint8_t toStatus(planning::PlanStatus s) {
  switch (s) {
    case planning::PlanStatus::kOk:
      return PlanGraspResult::OK;
    case planning::PlanStatus::kNoIk:
      return PlanGraspResult::NO_IK;
    case planning::PlanStatus::kNoPath:
      return PlanGraspResult::NO_PATH;
    case planning::PlanStatus::kApproachCollision:
      return PlanGraspResult::APPROACH_COLLISION;
    case planning::PlanStatus::kTimeout:
      return PlanGraspResult::TIMEOUT;
    case planning::PlanStatus::kCancelled:
      return PlanGraspResult::PREEMPTED;
    case planning::PlanStatus::kEmptyCloud:
      return PlanGraspResult::EMPTY_CLOUD;
    case planning::PlanStatus::kInvalidInput:
      return PlanGraspResult::INVALID_INPUT;
    case planning::PlanStatus::kInternalError:
      return PlanGraspResult::INTERNAL_ERROR;
  }
  return PlanGraspResult::INTERNAL_ERROR;
}

/// TCP positions along the three trajectories (50 samples each, linear in joint space as the
/// planner checked them and the sim driver executes them).
std::vector<std::vector<Eigen::Vector3d>> tcpPaths(const planning::Planner& planner,
                                                   const PlanGraspResult& r) {
  const planning::RobotModel& model = planner.robot();
  const planning::Kinematics kin(model);
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const auto* msg : {&r.approach, &r.final_approach, &r.lift}) {
    const planning::JointTrajectory t = ros_conversions::trajectoryFromMessage(*msg);
    std::vector<Eigen::Vector3d> path;
    if (t.points.empty() || t.joint_names.size() < model.arm_joint_names.size()) {
      out.push_back(path);
      continue;
    }
    std::vector<std::size_t> arm;  // trajectory column of each arm joint
    for (const auto& j : model.arm_joint_names)
      arm.push_back(static_cast<std::size_t>(
          std::find(t.joint_names.begin(), t.joint_names.end(), j) - t.joint_names.begin()));
    constexpr int kSamples = 50;
    for (int i = 0; i <= kSamples; ++i) {
      const driver::TrajectorySample s = driver::sampleTrajectory(t, t.duration() * i / kSamples);
      std::vector<double> q;
      for (std::size_t c : arm) q.push_back(c < s.positions.size() ? s.positions[c] : 0.0);
      path.push_back(kin.tcpPose(q).translation());
    }
    out.push_back(path);
  }
  return out;
}

}  // namespace

planning::PlannerParameters ApproachPlannerParameters::nodePlannerDefaults() {
  planning::PlannerParameters p;
  p.total_time = 3600.0;  // each request carries the goal's budget (goal max_time, else ~max_time)
  p.max_grasps = 0;       // the node cuts the goal's list (goal max_grasps, else ~max_grasps)
  return p;
}

void ApproachPlannerParameters::validate() const {
  using Config = ApproachPlannerConfig;
  const Config& lo = Config::__getMin__();
  const Config& hi = Config::__getMax__();
  if (table_frame.empty()) throw std::runtime_error("parameter table_frame must not be empty");
  inRange("tf_timeout", tf_timeout, lo.tf_timeout, hi.tf_timeout);
  inRange("max_time", max_time, lo.max_time, hi.max_time);
  inRange("max_grasps", max_grasps, lo.max_grasps, hi.max_grasps);
  inRange("planning_time", planner.planning_time, lo.planning_time, hi.planning_time);
  inRange("max_path_failures_per_grasp", planner.max_path_failures_per_grasp,
          lo.max_path_failures_per_grasp, hi.max_path_failures_per_grasp);
  inRange("pre_grasp_distance", planner.pre_grasp_distance, lo.pre_grasp_distance,
          hi.pre_grasp_distance);
  inRange("lift_height", planner.lift_height, lo.lift_height, hi.lift_height);
  inRange("velocity_scale", planner.velocity_scale, lo.velocity_scale, hi.velocity_scale);
  inRange("cartesian_speed", planner.cartesian_speed, lo.cartesian_speed, hi.cartesian_speed);
  try {
    planner.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("planner parameter: ") + e.what());
  }
}

ApproachPlannerParameters ApproachPlannerParameters::read(const ros::NodeHandle& pnh,
                                                          ParamReader* reader) {
  ApproachPlannerParameters p;
  ParamReader local(pnh);
  ParamReader& r = reader ? *reader : local;
  r.get("robot", p.robot);
  r.get("robots_dir", p.robots_dir);
  r.get("table_frame", p.table_frame);
  r.get("tf_timeout", p.tf_timeout);
  r.get("max_time", p.max_time);
  r.get("max_grasps", p.max_grasps);
  r.get("publish_markers", p.publish_markers);
  r.get("ompl_planner", p.planner.ompl_planner);
  r.get("planning_time", p.planner.planning_time);
  r.get("max_path_failures_per_grasp", p.planner.max_path_failures_per_grasp);
  r.get("pre_grasp_distance", p.planner.pre_grasp_distance);
  r.get("lift_height", p.planner.lift_height);
  r.get("velocity_scale", p.planner.velocity_scale);
  r.get("cartesian_speed", p.planner.cartesian_speed);
  int seed = static_cast<int>(p.planner.random_seed);
  r.get("random_seed", seed);
  if (seed < 0)
    throw std::runtime_error("parameter random_seed must be >= 0 (got " + std::to_string(seed) +
                             ")");
  p.planner.random_seed = static_cast<unsigned int>(seed);
  p.validate();
  return p;
}

ApproachPlanner::ApproachPlanner(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  ParamReader reader(pnh_);
  params_ = ApproachPlannerParameters::read(pnh_, &reader);
  ROS_INFO_STREAM("approach_planner: " << reader.summary());
  const std::string dir = robotsDirOrDefault(params_.robots_dir);
  std::string known;
  for (const auto& r : planning::listRobots(dir)) known += (known.empty() ? "" : ", ") + r;
  ROS_INFO_STREAM("approach_planner: robots in "
                  << dir << ": " << (known.empty() ? "none" : known) << "; default robot '"
                  << params_.robot << "', table frame " << params_.table_frame << ", max_time "
                  << params_.max_time << " s");
  if (!params_.robot.empty()) {
    try {
      planner(params_.robot, snapshot());  // load early: a broken default robot shows up at start
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("approach_planner: default robot: " << e.what());
    }
  }
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  server_ = std::make_unique<ActionServer>(
      nh_, "plan_grasp", [this](const PlanGraspGoalConstPtr& g) { execute(g); }, false);
  server_->registerPreemptCallback([this] { cancel_ = true; });
  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<ApproachPlannerConfig>>(
      reconfigure_mutex_, pnh_);
  reconfigure_server_->updateConfig(toConfig(params_));
  reconfigure_server_->setCallback(
      [this](ApproachPlannerConfig& c, uint32_t level) { reconfigure(c, level); });
  server_->start();
  ROS_INFO_STREAM("approach_planner: serving " << nh_.resolveName("plan_grasp")
                                               << "; parameters: dynamic_reconfigure on "
                                               << pnh_.getNamespace());
}

ApproachPlanner::Snapshot ApproachPlanner::snapshot() {
  std::lock_guard<std::mutex> lock(params_mutex_);
  return Snapshot{params_, generation_};
}

void ApproachPlanner::reconfigure(ApproachPlannerConfig& config, uint32_t) {
  std::lock_guard<std::mutex> lock(params_mutex_);
  try {
    const ApproachPlannerParameters p = fromConfig(config, params_);
    p.validate();
    if (!samePlanners(p, params_)) {
      planners_.clear();
      ++generation_;
    }
    params_ = p;
    if (reconfigured_once_)  // the initial call from setCallback only repeats the start-up values
      ROS_INFO_STREAM("approach_planner: reconfigured (robot '"
                      << p.robot << "', max_time " << p.max_time << " s, ompl_planner "
                      << p.planner.ompl_planner << "); applies from the next goal");
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("approach_planner: reconfigure refused, parameters not changed: " << e.what());
    config = toConfig(params_);
  }
  reconfigured_once_ = true;
}

ApproachPlanner::~ApproachPlanner() {
  cancel_ = true;
  if (server_) server_->shutdown();
}

std::shared_ptr<const planning::Planner> ApproachPlanner::planner(const std::string& robot,
                                                                  const Snapshot& snap) {
  const ApproachPlannerParameters& params = snap.params;
  const bool is_path = robot.find('/') != std::string::npos;
  if (!is_path) {
    std::lock_guard<std::mutex> lock(params_mutex_);
    const auto it = planners_.find(robot);
    if (it != planners_.end() && snap.generation == generation_) return it->second;
  }
  planning::RobotModel model;
  if (is_path) {
    std::string dir = robot;
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    const std::string name = dir.substr(dir.find_last_of('/') + 1);
    model = planning::loadRobotModelFiles(name, dir + "/robot.urdf", dir + "/robot.yaml");
  } else {
    model = planning::loadRobotModel(robotsDirOrDefault(params.robots_dir), robot);
  }
  auto p = std::make_shared<const planning::Planner>(std::move(model), params.planner);
  if (!is_path) {
    std::lock_guard<std::mutex> lock(params_mutex_);
    if (snap.generation == generation_)
      planners_[robot] = p;  // not if the parameters changed meanwhile
  }
  return p;
}

std::shared_ptr<const planning::Planner> ApproachPlanner::plannerFor(const PlanGraspGoal& goal,
                                                                     const Snapshot& snap) {
  const std::string robot = goal.robot.empty() ? snap.params.robot : goal.robot;
  if (robot.empty())
    throw Abort(PlanGraspResult::INVALID_INPUT, "no robot: set the goal's robot or ~robot");
  try {
    return planner(robot, snap);
  } catch (const planning::RobotModelError& e) {
    if (e.code() == planning::RobotModelError::Code::kUnknownRobot)
      throw Abort(PlanGraspResult::UNKNOWN_ROBOT, e.what());  // names the known robots
    throw Abort(PlanGraspResult::ROBOT_MODEL_ERROR, e.what());
  } catch (const std::invalid_argument& e) {
    throw Abort(PlanGraspResult::ROBOT_MODEL_ERROR,
                std::string("robot '") + robot + "': " + e.what());
  }
}

Eigen::Isometry3d ApproachPlanner::tableFrom(const std_msgs::Header& h, const std::string& table,
                                             double tf_timeout, const std::string& what) {
  if (h.frame_id.empty())
    throw Abort(PlanGraspResult::INVALID_INPUT, what + " has no header.frame_id");
  if (h.frame_id == table) return Eigen::Isometry3d::Identity();
  try {
    return tf2::transformToEigen(
        tf_buffer_.lookupTransform(table, h.frame_id, h.stamp, ros::Duration(tf_timeout)));
  } catch (const tf2::TransformException& e) {
    std::ostringstream s;
    s << "no transform from " << what << " frame '" << h.frame_id << "' to table frame '" << table
      << "' within " << tf_timeout << " s: " << e.what();
    throw Abort(PlanGraspResult::TF_ERROR, s.str());
  }
}

planning::PlanRequest ApproachPlanner::request(const PlanGraspGoal& goal,
                                               const planning::RobotModel& model,
                                               const std::string& table,
                                               const ApproachPlannerParameters& params) {
  planning::PlanRequest req;
  req.robot = model.name;
  const double goal_time = goal.max_time.toSec();
  req.max_time =
      goal_time != 0.0 ? goal_time : params.max_time;  // a negative one is refused by the planner

  // The cloud, as it is: the planner checks it (empty, no finite point).
  pcl::PointCloud<pcl::PointXYZ> cloud;
  try {
    cloud = ros_conversions::cloudFromMessage(goal.cloud);
  } catch (const ros_conversions::CloudMessageError& e) {
    throw Abort(PlanGraspResult::INVALID_INPUT, std::string("cloud: ") + e.what());
  }
  if (!cloud.empty())
    ros_conversions::transformCloud(
        cloud, tableFrom(goal.cloud.header, table, params.tf_timeout, "cloud"));
  req.cloud.reserve(cloud.size());
  for (const auto& p : cloud.points) req.cloud.emplace_back(p.x, p.y, p.z);

  // The grasps to try, in the table frame: the planner checks them.
  const std::size_t limit =
      goal.max_grasps > 0 ? goal.max_grasps : static_cast<std::size_t>(params.max_grasps);
  const std::size_t n = limit > 0 ? std::min(limit, goal.grasps.size()) : goal.grasps.size();
  for (std::size_t i = 0; i < n; ++i) {
    const GraspMsg& m = goal.grasps[i];
    const std::string name = "grasp " + std::to_string(i);
    Grasp g;
    try {
      g = ros_conversions::graspFromMessage(m);
    } catch (const std::invalid_argument& e) {
      throw Abort(PlanGraspResult::INVALID_INPUT, name + ": " + e.what());
    }
    req.grasps.push_back(
        haf_grasp::transformed(g, tableFrom(m.pose.header, table, params.tf_timeout, name)));
  }

  // The start state: the arm joints by name.
  if (!goal.start_state.name.empty()) {
    if (goal.start_state.position.size() != goal.start_state.name.size())
      throw Abort(PlanGraspResult::INVALID_INPUT,
                  "start_state has " + std::to_string(goal.start_state.name.size()) +
                      " names but " + std::to_string(goal.start_state.position.size()) +
                      " positions");
    for (const std::string& j : model.arm_joint_names) {
      const auto it = std::find(goal.start_state.name.begin(), goal.start_state.name.end(), j);
      if (it == goal.start_state.name.end())
        throw Abort(PlanGraspResult::INVALID_INPUT,
                    "start_state lacks arm joint '" + j + "' of robot '" + model.name + "'");
      req.joint_state.push_back(
          goal.start_state.position[static_cast<std::size_t>(it - goal.start_state.name.begin())]);
    }
  }
  return req;
}

namespace {

// The planned trajectories, poses and widths of `pr` (status kOk) into `r`.
void fillPlanned(const planning::PlanResult& pr, const planning::RobotModel& model,
                 const std_msgs::Header& th, PlanGraspResult* r) {
  r->approach = ros_conversions::trajectoryToMessage(pr.approach, th);
  r->final_approach = ros_conversions::trajectoryToMessage(pr.grasp, th);
  r->lift = ros_conversions::trajectoryToMessage(pr.lift, th);
  r->grasp = ros_conversions::graspToMessage(pr.adjusted_grasp, th);
  r->grasp_index = static_cast<uint32_t>(std::max(0, pr.grasp_index));
  r->pre_grasp_pose.header = th;
  r->pre_grasp_pose.pose = ros_conversions::poseToMessage(pr.pre_grasp_pose);
  r->grasp_pose.header = th;
  r->grasp_pose.pose = ros_conversions::poseToMessage(pr.grasp_pose);
  for (int k = 0; k < 2; ++k) {
    geometry_msgs::Point c;
    c.x = pr.finger_contacts[k].x();
    c.y = pr.finger_contacts[k].y();
    c.z = pr.finger_contacts[k].z();
    r->contacts.push_back(c);
  }
  // Opening before the approach: the gripper positions at the start of the final approach.
  double open = pr.adjusted_grasp.opening_width;
  if (!pr.grasp.points.empty()) {
    std::vector<double> g;
    for (const std::string& j : model.gripper_joint_names) {
      const auto it = std::find(pr.grasp.joint_names.begin(), pr.grasp.joint_names.end(), j);
      if (it == pr.grasp.joint_names.end()) break;
      g.push_back(pr.grasp.points.front()
                      .positions[static_cast<std::size_t>(it - pr.grasp.joint_names.begin())]);
    }
    if (g.size() == model.gripper_joint_names.size()) open = driver::gripperWidth(model, g, open);
  }
  r->open_width = static_cast<float>(open);
  r->close_width = static_cast<float>(pr.closed_width);
  std::ostringstream s;
  s << "grasp " << pr.grasp_index << " planned for " << model.name << " in " << pr.planning_time
    << " s: approach " << pr.approach.points.size() << " points / " << pr.approach.duration()
    << " s, final approach " << pr.grasp.points.size() << " / " << pr.grasp.duration()
    << " s, lift " << pr.lift.points.size() << " / " << pr.lift.duration() << " s, standoff "
    << pr.standoff << " m";
  r->message = s.str();
}

uint32_t graspsTried(const planning::PlanResult& pr) {
  std::vector<int> tried;
  for (const auto& a : pr.attempts)
    if (std::find(tried.begin(), tried.end(), a.grasp_index) == tried.end())
      tried.push_back(a.grasp_index);
  return static_cast<uint32_t>(tried.size());
}

}  // namespace

PlanGraspResult ApproachPlanner::plan(const PlanGraspGoal& goal, std::atomic<bool>* cancel) {
  PlanGraspResult r;
  const auto start = std::chrono::steady_clock::now();
  const Snapshot snap = snapshot();  // a reconfigure during this goal applies to the next one
  try {
    const std::shared_ptr<const planning::Planner> pl = plannerFor(goal, snap);
    std_msgs::Header th;
    th.frame_id = goal.table_frame.empty() ? snap.params.table_frame : goal.table_frame;
    const planning::PlanRequest req = request(goal, pl->robot(), th.frame_id, snap.params);
    const planning::PlanResult pr = pl->plan(req, Termination(cancel));
    r.status = toStatus(pr.status);
    r.message =
        pr.status == planning::PlanStatus::kCancelled ? "preempted: " + pr.message : pr.message;
    r.grasps_tried = graspsTried(pr);
    if (pr.status == planning::PlanStatus::kOk) fillPlanned(pr, pl->robot(), th, &r);
  } catch (const Abort& e) {
    r.status = e.status;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.status = PlanGraspResult::INTERNAL_ERROR;
    r.message = std::string("internal error: ") + e.what();
  } catch (...) {
    r.status = PlanGraspResult::INTERNAL_ERROR;
    r.message = "internal error: unknown exception";
  }
  r.planning_time = std::chrono::duration<float>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void ApproachPlanner::execute(const PlanGraspGoalConstPtr& goal) {
  cancel_ = server_->isPreemptRequested();
  PlanGraspFeedback fb;
  fb.stage = "planning";
  fb.grasp_index = 0;
  server_->publishFeedback(fb);
  const Snapshot snap = snapshot();
  const PlanGraspResult r = plan(*goal, &cancel_);
  fb.stage = "done";
  fb.grasp_index = r.grasp_index;
  server_->publishFeedback(fb);
  if (snap.params.publish_markers) {
    std_msgs::Header h;
    h.frame_id = goal->table_frame.empty() ? snap.params.table_frame : goal->table_frame;
    h.stamp = ros::Time::now();
    std::vector<std::vector<Eigen::Vector3d>> paths;
    if (r.status == PlanGraspResult::OK) {
      try {
        paths = tcpPaths(*planner(goal->robot.empty() ? snap.params.robot : goal->robot, snap), r);
      } catch (const std::exception& e) {
        ROS_WARN_STREAM("approach_planner: no TCP path markers: " << e.what());
      }
    }
    markers_pub_.publish(ros_markers::planMarkers(r, h, paths));
  }
  if (r.status == PlanGraspResult::OK) {
    ROS_INFO_STREAM("approach_planner: goal succeeded: " << r.message);
    server_->setSucceeded(r, r.message);
  } else if (r.status == PlanGraspResult::PREEMPTED) {
    ROS_INFO_STREAM("approach_planner: goal preempted: " << r.message);
    server_->setPreempted(r, r.message);
  } else {
    ROS_WARN_STREAM("approach_planner: goal aborted: " << r.message);
    server_->setAborted(r, r.message);
  }
}

}  // namespace haf_grasp
