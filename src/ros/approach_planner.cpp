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
  return x.robots_dir == y.robots_dir && x.ompl_planner == y.ompl_planner && x.planning_time == y.planning_time &&
         x.pre_grasp_distance == y.pre_grasp_distance && x.lift_height == y.lift_height &&
         x.velocity_scale == y.velocity_scale && x.cartesian_speed == y.cartesian_speed &&
         x.random_seed == y.random_seed;
}

uint8_t toStatus(planning::PlanStatus s) {
  switch (s) {
    case planning::PlanStatus::kOk: return PlanGraspResult::OK;
    case planning::PlanStatus::kNoIk: return PlanGraspResult::NO_IK;
    case planning::PlanStatus::kNoPath: return PlanGraspResult::NO_PATH;
    case planning::PlanStatus::kApproachCollision: return PlanGraspResult::APPROACH_COLLISION;
    case planning::PlanStatus::kTimeout: return PlanGraspResult::TIMEOUT;
    case planning::PlanStatus::kEmptyCloud: return PlanGraspResult::EMPTY_CLOUD;
    case planning::PlanStatus::kInvalidInput: return PlanGraspResult::INVALID_INPUT;
  }
  return PlanGraspResult::INTERNAL_ERROR;
}

/// Sets `stop` when `preempt` is set or `budget_s` has passed, whichever comes first; remembers
/// which. Joined on destruction.
class Watchdog {
 public:
  Watchdog(std::atomic<bool>& stop, const std::atomic<bool>* preempt, double budget_s)
      : thread_([this, &stop, preempt, budget_s] {
          const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(budget_s);
          std::unique_lock<std::mutex> lock(mutex_);
          while (!done_) {
            if (preempt && preempt->load()) {
              preempted_ = true;
              stop = true;
              return;
            }
            if (std::chrono::steady_clock::now() >= deadline) {
              timed_out_ = true;
              stop = true;
              return;
            }
            cv_.wait_for(lock, std::chrono::milliseconds(5));
          }
        }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  bool preempted() {
    std::lock_guard<std::mutex> lock(mutex_);
    return preempted_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false, preempted_ = false, timed_out_ = false;
  std::thread thread_;
};

/// TCP positions along the three trajectories (50 samples each, linear in joint space as the
/// planner checked them and the sim driver executes them).
std::vector<std::vector<Eigen::Vector3d>> tcpPaths(const planning::Planner& planner, const PlanGraspResult& r) {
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
      arm.push_back(static_cast<std::size_t>(std::find(t.joint_names.begin(), t.joint_names.end(), j) - t.joint_names.begin()));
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
  p.total_time = 3600.0;  // the goal's budget is enforced by the node's watchdog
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
  inRange("pre_grasp_distance", planner.pre_grasp_distance, lo.pre_grasp_distance, hi.pre_grasp_distance);
  inRange("lift_height", planner.lift_height, lo.lift_height, hi.lift_height);
  inRange("velocity_scale", planner.velocity_scale, lo.velocity_scale, hi.velocity_scale);
  inRange("cartesian_speed", planner.cartesian_speed, lo.cartesian_speed, hi.cartesian_speed);
  try {
    planner.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("planner parameter: ") + e.what());
  }
}

ApproachPlannerParameters ApproachPlannerParameters::read(const ros::NodeHandle& pnh, ParamReader* reader) {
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
  r.get("pre_grasp_distance", p.planner.pre_grasp_distance);
  r.get("lift_height", p.planner.lift_height);
  r.get("velocity_scale", p.planner.velocity_scale);
  r.get("cartesian_speed", p.planner.cartesian_speed);
  int seed = static_cast<int>(p.planner.random_seed);
  r.get("random_seed", seed);
  if (seed < 0) throw std::runtime_error("parameter random_seed must be >= 0 (got " + std::to_string(seed) + ")");
  p.planner.random_seed = static_cast<unsigned int>(seed);
  p.validate();
  return p;
}

ApproachPlanner::ApproachPlanner(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  ParamReader reader(pnh_);
  params_ = ApproachPlannerParameters::read(pnh_, &reader);
  ROS_INFO_STREAM("approach_planner: " << reader.summary());
  const std::string dir = robotsDirOrDefault(params_.robots_dir);
  std::string known;
  for (const auto& r : planning::listRobots(dir)) known += (known.empty() ? "" : ", ") + r;
  ROS_INFO_STREAM("approach_planner: robots in " << dir << ": " << (known.empty() ? "none" : known)
                                                 << "; default robot '" << params_.robot << "', table frame "
                                                 << params_.table_frame << ", max_time " << params_.max_time << " s");
  if (!params_.robot.empty()) {
    try {
      planner(params_.robot, snapshot());  // load early: a broken default robot shows up at start
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("approach_planner: default robot: " << e.what());
    }
  }
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  server_ = std::make_unique<ActionServer>(nh_, "plan_grasp", [this](const PlanGraspGoalConstPtr& g) { execute(g); },
                                           false);
  server_->registerPreemptCallback([this] { cancel_ = true; });
  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<ApproachPlannerConfig>>(reconfigure_mutex_, pnh_);
  reconfigure_server_->updateConfig(toConfig(params_));
  reconfigure_server_->setCallback([this](ApproachPlannerConfig& c, uint32_t level) { reconfigure(c, level); });
  server_->start();
  ROS_INFO_STREAM("approach_planner: serving " << nh_.resolveName("plan_grasp") << "; parameters: dynamic_reconfigure on "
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
      ROS_INFO_STREAM("approach_planner: reconfigured (robot '" << p.robot << "', max_time " << p.max_time
                                                              << " s, ompl_planner " << p.planner.ompl_planner
                                                              << "); applies from the next goal");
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

std::shared_ptr<const planning::Planner> ApproachPlanner::planner(const std::string& robot, const Snapshot& snap) {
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
    if (snap.generation == generation_) planners_[robot] = p;  // not if the parameters changed meanwhile
  }
  return p;
}

PlanGraspResult ApproachPlanner::plan(const PlanGraspGoal& goal, std::atomic<bool>* cancel) {
  PlanGraspResult r;
  const auto start = std::chrono::steady_clock::now();
  const Snapshot snap = snapshot();  // a reconfigure during this goal applies to the next one
  const ApproachPlannerParameters& params = snap.params;
  try {
    // --- goal fields ---
    const double goal_time = goal.max_time.toSec();
    if (goal_time < 0.0) {
      std::ostringstream s;
      s << "max_time must be >= 0 s (0 = the planner's ~max_time, " << params.max_time << " s; got " << goal_time
        << " s)";
      throw Abort(PlanGraspResult::INVALID_INPUT, s.str());
    }
    // --- robot ---
    const std::string robot = goal.robot.empty() ? params.robot : goal.robot;
    if (robot.empty()) throw Abort(PlanGraspResult::INVALID_INPUT, "no robot: set the goal's robot or ~robot");
    std::shared_ptr<const planning::Planner> pl;
    try {
      pl = planner(robot, snap);
    } catch (const planning::RobotModelError& e) {
      if (e.code() == planning::RobotModelError::Code::kUnknownRobot)
        throw Abort(PlanGraspResult::UNKNOWN_ROBOT, e.what());  // names the known robots
      throw Abort(PlanGraspResult::ROBOT_MODEL_ERROR, e.what());
    } catch (const std::invalid_argument& e) {
      throw Abort(PlanGraspResult::ROBOT_MODEL_ERROR, std::string("robot '") + robot + "': " + e.what());
    }
    const planning::RobotModel& model = pl->robot();

    // --- frames ---
    const std::string table = goal.table_frame.empty() ? params.table_frame : goal.table_frame;
    std_msgs::Header th;
    th.frame_id = table;
    auto tableFrom = [&](const std_msgs::Header& h, const std::string& what) -> Eigen::Isometry3d {
      if (h.frame_id.empty()) throw Abort(PlanGraspResult::INVALID_INPUT, what + " has no header.frame_id");
      if (h.frame_id == table) return Eigen::Isometry3d::Identity();
      try {
        return tf2::transformToEigen(
            tf_buffer_.lookupTransform(table, h.frame_id, h.stamp, ros::Duration(params.tf_timeout)));
      } catch (const tf2::TransformException& e) {
        std::ostringstream s;
        s << "no transform from " << what << " frame '" << h.frame_id << "' to table frame '" << table << "' within "
          << params.tf_timeout << " s: " << e.what();
        throw Abort(PlanGraspResult::TF_ERROR, s.str());
      }
    };

    // --- cloud ---
    planning::PlanRequest req;
    req.robot = model.name;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    try {
      cloud = ros_conversions::cloudFromMessage(goal.cloud);
    } catch (const ros_conversions::CloudMessageError& e) {
      throw Abort(PlanGraspResult::INVALID_INPUT, std::string("cloud: ") + e.what());
    }
    if (cloud.empty()) throw Abort(PlanGraspResult::EMPTY_CLOUD, "the cloud is empty (no points)");
    ros_conversions::transformCloud(cloud, tableFrom(goal.cloud.header, "cloud"));
    req.cloud.reserve(cloud.size());
    for (const auto& p : cloud.points)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) req.cloud.emplace_back(p.x, p.y, p.z);
    if (req.cloud.empty())
      throw Abort(PlanGraspResult::EMPTY_CLOUD, "all " + std::to_string(cloud.size()) + " points are NaN or infinite");

    // --- grasps ---
    if (goal.grasps.empty()) throw Abort(PlanGraspResult::INVALID_INPUT, "the goal has no grasps");
    const std::size_t limit = goal.max_grasps > 0 ? goal.max_grasps : static_cast<std::size_t>(params.max_grasps);
    const std::size_t n = limit > 0 ? std::min(limit, goal.grasps.size()) : goal.grasps.size();
    for (std::size_t i = 0; i < n; ++i) {
      const GraspMsg& m = goal.grasps[i];
      const Grasp g = ros_conversions::graspFromMessage(m);
      if (!g.center.allFinite() || !g.approach.allFinite() || !g.closing.allFinite() ||
          std::abs(g.approach.norm() - 1.0) > 1e-3 || std::abs(g.closing.norm() - 1.0) > 1e-3)
        throw Abort(PlanGraspResult::INVALID_INPUT,
                    "grasp " + std::to_string(i) + ": center must be finite, approach and closing unit vectors");
      req.grasps.push_back(haf_grasp::transformed(g, tableFrom(m.pose.header, "grasp " + std::to_string(i))));
    }

    // --- start state ---
    if (!goal.start_state.name.empty()) {
      if (goal.start_state.position.size() != goal.start_state.name.size())
        throw Abort(PlanGraspResult::INVALID_INPUT, "start_state has " + std::to_string(goal.start_state.name.size()) +
                                                        " names but " + std::to_string(goal.start_state.position.size()) +
                                                        " positions");
      for (const std::string& j : model.arm_joint_names) {
        const auto it = std::find(goal.start_state.name.begin(), goal.start_state.name.end(), j);
        if (it == goal.start_state.name.end())
          throw Abort(PlanGraspResult::INVALID_INPUT, "start_state lacks arm joint '" + j + "' of robot '" + model.name + "'");
        req.joint_state.push_back(goal.start_state.position[static_cast<std::size_t>(it - goal.start_state.name.begin())]);
      }
    }

    // --- plan ---
    const double budget = goal_time > 0.0 ? goal_time : params.max_time;
    std::atomic<bool> stop{false};
    planning::PlanResult pr;
    bool preempted = false;
    {
      Watchdog watchdog(stop, cancel, budget);
      pr = pl->plan(req, &stop);
      preempted = watchdog.preempted();
    }
    r.status = toStatus(pr.status);
    r.message = pr.message;
    r.grasps_tried = 0;
    {
      std::vector<int> tried;
      for (const auto& a : pr.attempts)
        if (std::find(tried.begin(), tried.end(), a.grasp_index) == tried.end()) tried.push_back(a.grasp_index);
      r.grasps_tried = static_cast<uint32_t>(tried.size());
    }
    if (pr.status == planning::PlanStatus::kTimeout) {
      if (preempted) {
        r.status = PlanGraspResult::PREEMPTED;
        r.message = "preempted: " + pr.message;
      } else if (stop) {
        std::ostringstream s;
        s << "max_time " << budget << " s reached: " << pr.message;
        r.message = s.str();
      }
    }
    if (pr.status == planning::PlanStatus::kOk) {
      r.approach = ros_conversions::trajectoryToMessage(pr.approach, th);
      r.final_approach = ros_conversions::trajectoryToMessage(pr.grasp, th);
      r.lift = ros_conversions::trajectoryToMessage(pr.lift, th);
      r.grasp = ros_conversions::graspToMessage(pr.adjusted_grasp, th);
      r.grasp_index = static_cast<uint32_t>(std::max(0, pr.grasp_index));
      r.pre_grasp_pose.header = th;
      r.pre_grasp_pose.pose = ros_conversions::poseToMessage(pr.pre_grasp_pose);
      r.grasp_pose.header = th;
      r.grasp_pose.pose = ros_conversions::poseToMessage(pr.grasp_pose);
      for (int k = 0; k < 2; ++k) {
        geometry_msgs::Point c;
        c.x = pr.finger_contacts[k].x();
        c.y = pr.finger_contacts[k].y();
        c.z = pr.finger_contacts[k].z();
        r.contacts.push_back(c);
      }
      // Opening before the approach: the gripper positions at the start of the final approach.
      double open = pr.adjusted_grasp.opening_width;
      if (!pr.grasp.points.empty()) {
        std::vector<double> g;
        for (const std::string& j : model.gripper_joint_names) {
          const auto it = std::find(pr.grasp.joint_names.begin(), pr.grasp.joint_names.end(), j);
          if (it == pr.grasp.joint_names.end()) break;
          g.push_back(pr.grasp.points.front().positions[static_cast<std::size_t>(it - pr.grasp.joint_names.begin())]);
        }
        if (g.size() == model.gripper_joint_names.size()) open = driver::gripperWidth(model, g, open);
      }
      r.open_width = static_cast<float>(open);
      r.close_width = static_cast<float>(pr.closed_width);
      std::ostringstream s;
      s << "grasp " << pr.grasp_index << " planned for " << model.name << " in " << pr.planning_time
        << " s: approach " << pr.approach.points.size() << " points / " << pr.approach.duration() << " s, final approach "
        << pr.grasp.points.size() << " / " << pr.grasp.duration() << " s, lift " << pr.lift.points.size() << " / "
        << pr.lift.duration() << " s, standoff " << pr.standoff << " m";
      r.message = s.str();
    }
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
