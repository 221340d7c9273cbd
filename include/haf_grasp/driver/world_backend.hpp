// The "world" backend: the simulated arm (SimBackend) whose gripper acts in a simulated world.
// Trajectories run as in the sim backend, time_scale times faster than real time. When a
// trajectory closes the gripper (its gripper width decreases), the TCP pose from forward
// kinematics of the executed arm joints and the opening just before the closing go to a
// GraspExecutor (the sim_world node judges the grasp with physics and changes the world); the
// trajectory ends once the executor answered. From then on the gripper reports what a real
// gripper's width reading tells: the fingers closed with force and stopped on the object
// (width > 0), or closed fully (width 0); an object that slipped during the lift leaves them
// closed after it. A hand that hit something on the final approach ends the trajectory with
// Motion::kError ("approach collision ..."), as a real arm's collision detection would.
// ROS-free: the executor is a function (the robot_driver node passes a service call).
#pragma once

#include "haf_grasp/driver/sim_backend.hpp"
#include "haf_grasp/planning/kinematics.hpp"

#include <Eigen/Geometry>

#include <functional>
#include <future>
#include <memory>
#include <string>

namespace haf_grasp {
namespace driver {

/// A grasp for the world to execute (table frame).
struct GraspCommand {
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();  ///< table_T_tcp when closing starts
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();    ///< unit, the hand's approach axis
  Eigen::Vector3d closing = Eigen::Vector3d::UnitY();     ///< unit, the fingers' closing axis
  double tip_offset = 0.0;  ///< [m] from the TCP along approach to the fingertips' midpoint
  double opening = 0.0;     ///< [m] finger opening when closing starts
};

/// What the world did with it.
struct GraspReport {
  std::string error;           ///< "" = executed; else why not (the trajectory ends with kError)
  bool collision = false;      ///< the hand hit something on the final approach
  std::string collision_with;  ///< "table", "obstacle", "object <id>"
  bool touched = false;        ///< something between the fingers after closing
  bool held = false;           ///< still held after lift and hold
  double width = 0.0;          ///< [m] finger opening after closing on it
};

/// Executes a grasp in the world; may block for seconds (physics). Called from a worker thread,
/// never two at once.
using GraspExecutor = std::function<GraspReport(const GraspCommand&)>;

struct WorldBackendParameters {
  SimParameters sim;         ///< the arm (SimBackend)
  double time_scale = 1.0;   ///< > 0: trajectories and the gripper run this many times faster
  double tip_offset = -1.0;  ///< [m] TCP -> fingertips along approach; < 0 = from the URDF
};

/// [m] distance from the TCP, along the approach axis, to the farthest point of the finger
/// links' collision shapes with the gripper open (the fingertips).
double fingertipOffset(const planning::RobotModel& robot);

class WorldBackend : public DriverBackend {
 public:
  /// @throw std::invalid_argument for a null executor, time_scale <= 0, or as SimBackend.
  WorldBackend(const planning::RobotModel& robot, GraspExecutor executor,
               WorldBackendParameters params = {});
  ~WorldBackend() override;

  std::vector<std::string> jointNames() const override { return sim_.jointNames(); }
  std::string start(const planning::JointTrajectory& trajectory, double now) override;
  DriverState state(double now) override;
  void stop(double now) override;
  std::string gripper(double width, double now) override;

  double tipOffset() const { return tip_offset_; }

 private:
  double simTime(double now) const { return now * params_.time_scale; }
  void launchGrasp(const DriverState& s);  // sends the grasp to the executor (async)
  void finishGrasp();                      // the executor's answer into the gripper state
  void overrideGripper(DriverState& s) const;

  planning::RobotModel robot_;
  planning::Kinematics kin_;
  GraspExecutor executor_;
  WorldBackendParameters params_;
  SimBackend sim_;
  double tip_offset_ = 0.0;

  // The current trajectory's closing: the point where the gripper width starts to decrease.
  bool closes_ = false;
  double close_time_ = 0.0;  // [s] trajectory time of that point
  std::vector<double> close_arm_;
  double close_opening_ = 0.0;
  bool launched_ = false;
  std::future<GraspReport> pending_;
  GraspReport report_;  // of the last grasp
  bool have_report_ = false;

  // Physical gripper reading while something is (or was) in the hand.
  bool width_override_ = false;
  double override_width_ = 0.0;
  bool slip_pending_ = false;  // touched but not held: lost at the end of the next trajectory
  bool slip_armed_ = false;    // that next trajectory is running
  std::string error_;          // Motion::kError of the current trajectory
};

}  // namespace driver
}  // namespace haf_grasp
