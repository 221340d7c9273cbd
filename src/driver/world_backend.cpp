#include "haf_grasp/driver/world_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace haf_grasp {
namespace driver {

namespace {

constexpr double kWidthEps = 1e-4;  ///< [m] smaller width changes are not a closing / opening

/// Corners of a collision shape's bounding box in its own frame.
std::vector<Eigen::Vector3d> shapeCorners(const planning::CollisionShape& s) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (s.type) {
    case planning::CollisionShape::Type::kBox:
      half = s.size / 2;
      break;
    case planning::CollisionShape::Type::kCylinder:
      half = Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y() / 2);
      break;
    case planning::CollisionShape::Type::kSphere:
      half = Eigen::Vector3d::Constant(s.size.x());
      break;
  }
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < 8; ++i)
    c.emplace_back(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(),
                   i & 4 ? half.z() : -half.z());
  return c;
}

/// The gripper width of a trajectory point (gripper joints in robot order; others from
/// `fallback` widths).
double pointWidth(const planning::RobotModel& robot, const planning::JointTrajectory& traj,
                  std::size_t point, double fallback) {
  std::vector<double> g = robot.gripperPositions(fallback);
  for (std::size_t j = 0; j < traj.joint_names.size(); ++j) {
    const auto it = std::find(robot.gripper_joint_names.begin(), robot.gripper_joint_names.end(),
                              traj.joint_names[j]);
    if (it != robot.gripper_joint_names.end())
      g[static_cast<std::size_t>(it - robot.gripper_joint_names.begin())] =
          traj.points[point].positions[j];
  }
  return gripperWidth(robot, g, fallback);
}

}  // namespace

double fingertipOffset(const planning::RobotModel& robot) {
  const planning::Kinematics kin(robot);
  std::vector<Eigen::Isometry3d> poses;
  kin.linkPoses(robot.home, {}, &poses);
  const Eigen::Isometry3d tcp = kin.tcpPose(robot.home);
  const Eigen::Vector3d approach = tcp.linear() * robot.approach_axis;
  double offset = 0.0;
  for (std::size_t i = 0; i < robot.links.size() && i < poses.size(); ++i) {
    if (!robot.links[i].is_finger) continue;
    for (const auto& shape : robot.links[i].shapes)
      for (const auto& c : shapeCorners(shape))
        offset = std::max(offset,
                          (poses[i] * shape.link_from_shape * c - tcp.translation()).dot(approach));
  }
  return offset;
}

WorldBackend::WorldBackend(const planning::RobotModel& robot, GraspExecutor executor,
                           WorldBackendParameters params)
    : robot_(robot),
      kin_(robot),
      executor_(std::move(executor)),
      params_(std::move(params)),
      sim_(robot, params_.sim) {
  if (!executor_) throw std::invalid_argument("WorldBackend: no grasp executor");
  if (!(params_.time_scale > 0.0 && std::isfinite(params_.time_scale)))
    throw std::invalid_argument("WorldBackendParameters.time_scale must be > 0");
  tip_offset_ = params_.tip_offset >= 0.0 ? params_.tip_offset : fingertipOffset(robot_);
}

WorldBackend::~WorldBackend() {
  if (pending_.valid()) pending_.wait();
}

std::string WorldBackend::start(const planning::JointTrajectory& trajectory, double now) {
  if (pending_.valid()) return "the simulated world is still executing the last grasp";
  const DriverState before = state(now);
  const std::string err = sim_.start(trajectory, simTime(now));
  if (!err.empty()) return err;
  error_.clear();
  launched_ = false;
  closes_ = false;
  slip_armed_ = slip_pending_;
  // Where does this trajectory start closing the gripper?
  const double w0 = before.gripper_width;
  for (std::size_t k = 0; k + 1 < trajectory.points.size(); ++k) {
    const double wk = pointWidth(robot_, trajectory, k, w0);
    if (pointWidth(robot_, trajectory, k + 1, w0) < wk - kWidthEps) {
      closes_ = true;
      close_time_ = trajectory.points[k].time_from_start;
      close_opening_ = wk;
      break;
    }
  }
  return "";
}

void WorldBackend::launchGrasp(const DriverState& s) {
  const std::vector<double> arm(s.positions.begin(), s.positions.begin() + robot_.dof());
  GraspCommand cmd;
  cmd.tcp = kin_.tcpPose(arm);
  cmd.approach = (cmd.tcp.linear() * robot_.approach_axis).normalized();
  cmd.closing = (cmd.tcp.linear() * robot_.closing_axis).normalized();
  cmd.tip_offset = tip_offset_;
  cmd.opening = close_opening_;
  width_override_ = false;
  slip_pending_ = slip_armed_ = false;
  pending_ = std::async(std::launch::async, executor_, cmd);
  launched_ = true;
}

void WorldBackend::finishGrasp() {
  try {
    report_ = pending_.get();
  } catch (const std::exception& e) {
    report_ = GraspReport{};
    report_.error = e.what();
  }
  if (!report_.error.empty())
    error_ = "simulated world: " + report_.error;
  else if (report_.collision)
    error_ = "approach collision with " + report_.collision_with + " (simulated world)";
  width_override_ = true;  // the fingers closed with force: on the object, or fully
  override_width_ = report_.touched ? report_.width : 0.0;
  slip_pending_ = report_.touched && !report_.held;
}

void WorldBackend::overrideGripper(DriverState& s) const {
  if (!width_override_) return;
  s.gripper_width = override_width_;
  const std::vector<double> g = robot_.gripperPositions(override_width_);
  for (std::size_t j = 0; j < g.size() && robot_.dof() + j < s.positions.size(); ++j)
    s.positions[robot_.dof() + j] = g[j];
}

DriverState WorldBackend::state(double now) {
  DriverState s = sim_.state(simTime(now));
  if (closes_ && !launched_ && s.motion != Motion::kIdle && s.time_from_start >= close_time_)
    launchGrasp(s);
  if (pending_.valid()) {
    if (pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      finishGrasp();
    else {
      s.gripper_moving = true;  // the fingers are still closing in the world
      if (s.motion == Motion::kSucceeded) s.motion = Motion::kMoving;
    }
  }
  if (slip_armed_ && s.motion == Motion::kSucceeded) {  // the lift is over: a slipped one is gone
    slip_armed_ = slip_pending_ = false;
    override_width_ = 0.0;
  }
  if (!error_.empty() && s.motion == Motion::kSucceeded) {
    s.motion = Motion::kError;
    s.error = error_;
  }
  overrideGripper(s);
  return s;
}

void WorldBackend::stop(double now) { sim_.stop(simTime(now)); }

std::string WorldBackend::gripper(double width, double now) {
  if (pending_.valid()) return "the simulated world is still executing the last grasp";
  const DriverState s = state(now);
  if (width > s.gripper_width + kWidthEps) {  // opening: whatever was held drops (into the bin)
    width_override_ = false;
    slip_pending_ = slip_armed_ = false;
  }
  const std::string err = sim_.gripper(width, simTime(now));
  if (err.empty() && width < s.gripper_width - kWidthEps && !width_override_) {
    close_opening_ = s.gripper_width;  // closing by command: the world judges it now
    launchGrasp(s);
  }
  return err;
}

}  // namespace driver
}  // namespace haf_grasp
