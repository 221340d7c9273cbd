#include "haf_grasp/ros/robot_driver.hpp"

#include "haf_grasp/driver/sim_backend.hpp"
#include "haf_grasp/driver/world_backend.hpp"
#include "haf_grasp/planning/robot_model.hpp"
#include "haf_grasp/ros/trajectory_conversions.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <haf_grasp/ExecuteGrasp.h>
#include <tf2_eigen/tf2_eigen.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <sstream>
#include <thread>

namespace haf_grasp {

namespace {

std::string robotsDirOrDefault(const std::string& dir) {
  return dir.empty() ? std::string(HAF_GRASP_DEFAULT_ROBOTS_DIR) : dir;
}

// driver::ExecuteStatus uses the action's numbers.
static_assert(static_cast<int>(driver::ExecuteStatus::kOk) == ExecuteTrajectoryResult::OK);
static_assert(static_cast<int>(driver::ExecuteStatus::kInvalidJoints) ==
              ExecuteTrajectoryResult::INVALID_JOINTS);
static_assert(static_cast<int>(driver::ExecuteStatus::kPositionLimit) ==
              ExecuteTrajectoryResult::POSITION_LIMIT);
static_assert(static_cast<int>(driver::ExecuteStatus::kVelocityLimit) ==
              ExecuteTrajectoryResult::VELOCITY_LIMIT);
static_assert(static_cast<int>(driver::ExecuteStatus::kInvalidTrajectory) ==
              ExecuteTrajectoryResult::INVALID_TRAJECTORY);
static_assert(static_cast<int>(driver::ExecuteStatus::kStartMismatch) ==
              ExecuteTrajectoryResult::START_MISMATCH);
static_assert(static_cast<int>(driver::ExecuteStatus::kPreempted) ==
              ExecuteTrajectoryResult::PREEMPTED);
static_assert(static_cast<int>(driver::ExecuteStatus::kBackendError) ==
              ExecuteTrajectoryResult::BACKEND_ERROR);

uint8_t toStatus(driver::ExecuteStatus s) { return static_cast<uint8_t>(s); }

/// The world backend's grasp executor: a call of sim_world's execute_grasp service.
driver::GraspExecutor worldExecutor(ros::NodeHandle nh, const std::string& service,
                                    const std::string& table_frame) {
  return [nh, service, table_frame](const driver::GraspCommand& c) mutable {
    ExecuteGrasp srv;
    srv.request.tool_pose.header.frame_id = table_frame;
    srv.request.tool_pose.pose = tf2::toMsg(c.tcp);
    tf2::toMsg(c.approach, srv.request.approach);
    tf2::toMsg(c.closing, srv.request.closing);
    srv.request.tip_offset = c.tip_offset;
    srv.request.opening = c.opening;
    driver::GraspReport r;
    if (!ros::service::call(nh.resolveName(service), srv)) {
      r.error = "service " + nh.resolveName(service) + " failed or does not exist";
      return r;
    }
    const auto& res = srv.response;
    if (res.outcome == ExecuteGraspResponse::REFUSED) r.error = res.message;
    r.collision = res.outcome == ExecuteGraspResponse::APPROACH_COLLISION;
    r.collision_with = res.collision_with;
    r.held = res.outcome == ExecuteGraspResponse::SUCCESS;
    r.touched = r.held || res.outcome == ExecuteGraspResponse::SLIPPED || !res.touched_ids.empty();
    r.width = res.final_opening;
    ROS_INFO_STREAM("robot_driver: world: " << res.message);
    return r;
  };
}

}  // namespace

RobotDriverParameters RobotDriverParameters::read(const ros::NodeHandle& pnh, ParamReader* reader) {
  RobotDriverParameters p;
  ParamReader local(pnh);
  ParamReader& r = reader ? *reader : local;
  r.get("robot", p.robot);
  r.get("robots_dir", p.robots_dir);
  r.get("backend", p.backend);
  r.get("table_frame", p.table_frame);
  r.get("rate", p.rate);
  r.get("publish_base_tf", p.publish_base_tf);
  r.get("start_tolerance", p.start_tolerance);
  r.get("gripper_speed", p.gripper_speed);
  r.get("gripper_timeout", p.gripper_timeout);
  r.get("initial_joints", p.initial_joints);
  r.get("initial_gripper_width", p.initial_gripper_width);
  r.get("interpolation", p.interpolation);
  if (p.backend == "world") {
    r.get("world_service", p.world_service);
    r.get("time_scale", p.time_scale);
    r.get("tip_offset", p.tip_offset);
    if (!(p.time_scale > 0.0)) throw std::runtime_error("parameter time_scale must be > 0");
  }
  if (p.robot.empty())
    throw std::runtime_error("parameter robot must not be empty (e.g. schunk_lwa, pr2, kuka_lwr)");
  if (p.interpolation != "linear" && p.interpolation != "cubic")
    throw std::runtime_error("parameter interpolation must be 'linear' or 'cubic' (got '" +
                             p.interpolation + "')");
  if (!(p.rate > 0.0 && p.rate <= 1000.0))
    throw std::runtime_error("parameter rate must be in (0, 1000] Hz");
  if (!(p.start_tolerance >= 0.0))
    throw std::runtime_error("parameter start_tolerance must be >= 0");
  if (!(p.gripper_speed > 0.0)) throw std::runtime_error("parameter gripper_speed must be > 0 m/s");
  if (!(p.gripper_timeout > 0.0))
    throw std::runtime_error("parameter gripper_timeout must be > 0 s");
  if (p.table_frame.empty()) throw std::runtime_error("parameter table_frame must not be empty");
  return p;
}

RobotDriver::RobotDriver(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), t0_(std::chrono::steady_clock::now()) {
  ParamReader reader(pnh_);
  params_ = RobotDriverParameters::read(pnh_, &reader);
  ROS_INFO_STREAM("robot_driver: " << reader.summary());
  planning::RobotModel model =
      planning::loadRobotModel(robotsDirOrDefault(params_.robots_dir), params_.robot);
  std::unique_ptr<driver::DriverBackend> backend;
  driver::SimParameters sp;
  sp.gripper_speed = params_.gripper_speed;
  sp.initial_arm = params_.initial_joints;
  sp.initial_gripper_width = params_.initial_gripper_width;
  sp.interpolation = params_.interpolation == "cubic" ? driver::Interpolation::kCubic
                                                      : driver::Interpolation::kLinear;
  try {
    if (params_.backend == "sim") {
      backend = std::make_unique<driver::SimBackend>(model, sp);
    } else if (params_.backend == "world") {
      driver::WorldBackendParameters wp;
      wp.sim = sp;
      wp.time_scale = params_.time_scale;
      wp.tip_offset = params_.tip_offset;
      backend = std::make_unique<driver::WorldBackend>(
          model, worldExecutor(nh_, params_.world_service, params_.table_frame), wp);
    } else {
      throw std::runtime_error("unknown backend '" + params_.backend + "' (available: sim, world)");
    }
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(params_.backend + " backend: " + e.what());
  }
  driver::DriverParameters dp;
  dp.start_tolerance = params_.start_tolerance;
  driver_ = std::make_unique<driver::Driver>(model, std::move(backend), dp);

  // Movable URDF joints outside the arm and gripper (held still) so that robot_state_publisher
  // can place every link; mimic joints are left to robot_state_publisher.
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(model.urdf_xml);
  if (urdf) {
    for (const auto& [name, joint] : urdf->joints_) {
      if (joint->type == urdf::Joint::FIXED || joint->type == urdf::Joint::UNKNOWN || joint->mimic)
        continue;
      const auto& own = driver_->jointNames();
      if (std::find(own.begin(), own.end(), name) != own.end()) continue;
      double q = 0.0;
      if (joint->limits &&
          (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::PRISMATIC))
        q = std::clamp(0.0, joint->limits->lower, joint->limits->upper);
      extra_joints_.push_back(name);
      extra_positions_.push_back(q);
    }
    if (urdf->getRoot() && urdf->getRoot()->name != model.base_link)
      ROS_WARN_STREAM("robot_driver: URDF root '" << urdf->getRoot()->name << "' is not base_link '"
                                                  << model.base_link
                                                  << "': the base tf is published to base_link");
  }

  if (params_.publish_base_tf) {
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(model.table_from_base);
    t.header.frame_id = params_.table_frame;
    t.header.stamp = ros::Time::now();
    t.child_frame_id = model.base_link;
    static_tf_.sendTransform(t);
  }
  std::string names;
  for (const auto& n : driver_->jointNames()) names += (names.empty() ? "" : " ") + n;
  ROS_INFO_STREAM("robot_driver: robot " << model.name << ", backend " << params_.backend
                                         << ", joints " << names);

  joint_state_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  state_nh_ = nh_;
  state_nh_.setCallbackQueue(&state_queue_);
  state_timer_ =
      state_nh_.createSteadyTimer(ros::WallDuration(1.0 / params_.rate),
                                  [this](const ros::SteadyTimerEvent&) { publishState(); });
  state_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &state_queue_);
  state_spinner_->start();
  service_nh_ = nh_;
  service_nh_.setCallbackQueue(&service_queue_);
  gripper_srv_ =
      service_nh_.advertiseService("gripper_command", &RobotDriver::gripperCommand, this);
  service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
  service_spinner_->start();

  server_ = std::make_unique<ActionServer>(
      nh_, "execute_trajectory", [this](const ExecuteTrajectoryGoalConstPtr& g) { execute(g); },
      false);
  server_->start();
  ROS_INFO_STREAM("robot_driver: serving " << nh_.resolveName("execute_trajectory") << " and "
                                           << nh_.resolveName("gripper_command") << ", state on "
                                           << nh_.resolveName("joint_states") << " at "
                                           << params_.rate << " Hz");
}

RobotDriver::~RobotDriver() {
  if (server_) server_->shutdown();
  state_timer_.stop();
  if (state_spinner_) state_spinner_->stop();
  if (service_spinner_) service_spinner_->stop();
  std::lock_guard<std::mutex> lock(driver_mutex_);
  driver_->stop(now());
}

double RobotDriver::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

sensor_msgs::JointState RobotDriver::armState(const driver::DriverState& s) const {
  sensor_msgs::JointState js;
  js.header.stamp = ros::Time::now();
  js.name = driver_->jointNames();
  js.position = s.positions;
  js.velocity = s.velocities;
  return js;
}

void RobotDriver::publishState() {
  driver::DriverState s;
  {
    std::lock_guard<std::mutex> lock(driver_mutex_);
    s = driver_->state(now());
  }
  sensor_msgs::JointState js = armState(s);
  js.name.insert(js.name.end(), extra_joints_.begin(), extra_joints_.end());
  js.position.insert(js.position.end(), extra_positions_.begin(), extra_positions_.end());
  js.velocity.resize(js.name.size(), 0.0);
  joint_state_pub_.publish(js);
}

void RobotDriver::execute(const ExecuteTrajectoryGoalConstPtr& goal) {
  ExecuteTrajectoryResult r;
  const planning::JointTrajectory traj = ros_conversions::trajectoryFromMessage(goal->trajectory);
  driver::CheckResult c;
  driver::DriverState s;
  {
    std::lock_guard<std::mutex> lock(driver_mutex_);
    c = driver_->start(traj, now());
    s = driver_->state(now());
  }
  if (!c.ok()) {
    r.status = toStatus(c.status);
    r.message = std::string(driver::toString(c.status)) + ": " + c.reason;
    r.final_state = armState(s);
    ROS_WARN_STREAM("robot_driver: trajectory refused: " << r.message);
    server_->setAborted(r, r.message);
    return;
  }
  ROS_INFO_STREAM("robot_driver: executing " << traj.points.size() << " points, " << s.duration
                                             << " s");
  ros::WallRate rate(params_.rate);
  while (true) {
    const bool preempt = server_->isPreemptRequested() || !ros::ok();
    {
      std::lock_guard<std::mutex> lock(driver_mutex_);
      if (preempt) driver_->stop(now());
      s = driver_->state(now());
    }
    r.final_state = armState(s);
    std::ostringstream at;
    at << s.time_from_start << " of " << s.duration << " s";
    if (preempt) {
      r.status = ExecuteTrajectoryResult::PREEMPTED;
      r.message = "preempted: stopped at " + at.str();
      ROS_INFO_STREAM("robot_driver: " << r.message);
      server_->setPreempted(r, r.message);
      return;
    }
    ExecuteTrajectoryFeedback fb;
    fb.fraction = s.duration > 0.0 ? static_cast<float>(s.time_from_start / s.duration) : 1.0f;
    fb.time_from_start = ros::Duration(s.time_from_start);
    server_->publishFeedback(fb);
    if (s.motion == driver::Motion::kSucceeded) {
      r.status = ExecuteTrajectoryResult::OK;
      r.message = "executed " + std::to_string(traj.points.size()) + " points in " + at.str();
      server_->setSucceeded(r, r.message);
      return;
    }
    if (s.motion != driver::Motion::kMoving) {
      r.status = ExecuteTrajectoryResult::BACKEND_ERROR;
      r.message = std::string("the backend ended the motion (") + driver::toString(s.motion) +
                  ") at " + at.str() + (s.error.empty() ? "" : ": " + s.error);
      ROS_WARN_STREAM("robot_driver: " << r.message);
      server_->setAborted(r, r.message);
      return;
    }
    rate.sleep();
  }
}

bool RobotDriver::gripperCommand(GripperCommand::Request& req, GripperCommand::Response& res) {
  std::string err;
  {
    std::lock_guard<std::mutex> lock(driver_mutex_);
    err = driver_->gripper(req.width, now());
  }
  if (!err.empty()) {
    res.success = false;
    res.message = err;
    std::lock_guard<std::mutex> lock(driver_mutex_);
    res.width = driver_->state(now()).gripper_width;
    ROS_WARN_STREAM("robot_driver: gripper command refused: " << err);
    return true;
  }
  const double deadline = now() + params_.gripper_timeout;
  driver::DriverState s;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(driver_mutex_);
      s = driver_->state(now());
    }
    if (!s.gripper_moving || now() > deadline || !ros::ok()) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / params_.rate));
  }
  res.width = s.gripper_width;
  res.success = !s.gripper_moving;
  std::ostringstream m;
  if (res.success)
    m << "gripper at " << s.gripper_width << " m";
  else
    m << "gripper still moving after " << params_.gripper_timeout << " s (at " << s.gripper_width
      << " m)";
  res.message = m.str();
  ROS_INFO_STREAM("robot_driver: " << res.message);
  return true;
}

}  // namespace haf_grasp
