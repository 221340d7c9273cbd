// Approach planner (section 4.4 of the paper, FCL + OMPL + KDL instead of OpenRAVE). ROS-free.
//
// For the ranked grasps (table frame), in order, and for each grasp its variations
// (approach +-tilt_step/2, roll +-roll_step/2, roll + pi): move the open hand along the grasp's
// approach from above until it first touches the scene, back off by a standoff (from 1 mm,
// growing until the closing fingers clear the table), close the fingers to find the contact
// points, put the pre-grasp `pre_grasp_distance` back along the approach, solve IK for both,
// plan a joint-space path (OMPL) from the current state to the pre-grasp, a straight Cartesian
// final approach, the closing, and a lift. The first grasp that gets all of it is used.
// The lower-level pieces are public too: kinematics.hpp (FK/IK), collision.hpp (FCL world),
// approach.hpp (the contact search of section 4.4).
#pragma once

#include "haf_grasp/core/termination.hpp"
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/planning/robot_model.hpp"
#include "haf_grasp/planning/trajectory.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace haf_grasp {
namespace planning {

struct PlannerParameters {
  // --- final approach (section 4.4) ---
  double approach_start_distance =
      0.30;  ///< [m] contact search starts this far back along the approach from the grasp centre
  double approach_step =
      0.002;  ///< [m] coarse step of the contact search (refined by bisection to 0.1 mm)
  double standoff_start = 0.001;     ///< [m] first back-off after the first contact (paper: 1 mm)
  double standoff_step = 0.001;      ///< [m] increment while the closing fingers hit the table
  double max_standoff = 0.05;        ///< [m] give up (approach_collision) beyond this
  int finger_close_steps = 20;       ///< closing sweep samples (table check, contact search)
  double pre_grasp_distance = 0.07;  ///< [m] pre-grasp back along the approach (paper: 7 cm)
  double table_clearance = 0.0;      ///< [m] fingers must stay this far above the table top (z = 0)

  // --- grasp variations (section 4.4) ---
  double tilt_step = 20.0 * kPi / 180.0;  ///< [rad] approach varied by +-tilt_step/2
  double roll_step = 15.0 * kPi / 180.0;  ///< [rad] roll varied by +-roll_step/2
  bool try_flipped_roll = true;           ///< also try roll + pi (symmetric parallel gripper)
  int max_grasps = 10;                    ///< ranked grasps tried (<= 0: all)
  /// Variations of one grasp that may fail because OMPL found no joint path within
  /// planning_time (the expensive failure) before the next grasp is tried (<= 0: no limit).
  /// Neighbouring variations reach the same region of the workspace, so after two such failures
  /// the rest rarely plan, and 18 variations x planning_time would spend a whole budget on one
  /// grasp.
  int max_path_failures_per_grasp = 2;

  // --- inverse kinematics ---
  int ik_restarts = 16;                 ///< random seeds after the given seed(s) (fixed RNG seed)
  double ik_position_tolerance = 1e-4;  ///< [m]
  double ik_orientation_tolerance = 1e-3;  ///< [rad]
  int ik_max_iterations = 300;

  // --- collision world ---
  double cell_size = 0.005;          ///< [m] height-grid cell of the scene columns (2.5D world)
  double min_column_height = 0.003;  ///< [m] cells lower than this are table (not a column)
  double collision_padding = 0.0;    ///< [m] added to every robot primitive vs the scene/table
  double table_size =
      2.0;  ///< [m] edge of the table box (top at z = 0, centred on the table origin)
  double table_thickness = 0.05;  ///< [m]

  // --- joint-space path (OMPL) ---
  std::string ompl_planner = "RRTConnect";  ///< RRTConnect | RRT | RRTstar | PRM | KPIECE1 |
                                            ///< BKPIECE1 | LBKPIECE1 | EST | SBL
  double planning_time = 1.0;               ///< [s] OMPL time limit per attempt
  double total_time = 10.0;                 ///< [s] whole plan() wall limit (timeout status)
  double state_check_resolution =
      0.002;  ///< fraction of the joint space extent between OMPL motion checks
  double path_padding =
      0.01;  ///< [m] robot primitives grown by this for the OMPL path (not for the final approach)
  double path_check_step =
      0.005;  ///< [rad] max joint change between the dense unpadded re-checks of the final path
  bool simplify = true;           ///< OMPL path simplification
  unsigned int random_seed = 42;  ///< ompl::RNG::setSeed and the IK restarts (0: not seeded)

  // --- Cartesian approach, closing, lift ---
  double cartesian_step = 0.005;    ///< [m] interpolation step of the straight approach and lift
  double lift_height = 0.10;        ///< [m] straight up along table z after closing
  double velocity_scale = 0.5;      ///< fraction of the joint velocity limits used
  double cartesian_speed = 0.05;    ///< [m/s] TCP speed on the straight approach and lift
  double gripper_close_time = 1.0;  ///< [s] duration of the closing point(s)
  double max_joint_jump =
      0.3;  ///< [rad] largest joint change between Cartesian steps (IK branch flip -> no_path)
  double max_grasp_distance =
      100.0;  ///< [m] a grasp centre farther than this from the table origin is invalid input

  /// @throw std::invalid_argument naming the bad field.
  void validate() const;
};

enum class PlanStatus {
  kOk,
  kNoIk,               ///< no IK for any pre-grasp/grasp of any tried grasp and variation
  kNoPath,             ///< IK found but no collision-free joint path or straight approach
  kApproachCollision,  ///< the hand cannot be placed: collides at the start of the approach,
                       ///< touches nothing, no standoff clears the table, or the fingers close on
                       ///< nothing
  kTimeout,       ///< the time budget (PlanRequest::max_time, else total_time) or the termination's
                  ///< deadline ran out
  kCancelled,     ///< the termination's cancel token was set
  kEmptyCloud,    ///< no point, or no finite point, in the cloud
  kInvalidInput,  ///< no grasps; a grasp not finite, zero, not perpendicular or beyond
                  ///< max_grasp_distance; joint state size/NaN/out of limits; negative max_time;
                  ///< robot mismatch; start in collision
  kInternalError,  ///< an unexpected failure inside the planner (the message says what): not the
                   ///< request's fault
};
const char* toString(PlanStatus s);

struct PlanRequest {
  std::vector<Grasp> grasps;           ///< ranked best first, TABLE frame
  std::vector<Eigen::Vector3f> cloud;  ///< the scene, TABLE frame (z up, table top z = 0)
  std::vector<double>
      joint_state;    ///< current arm joints (RobotModel::arm_joint_names order); empty = home
  std::string robot;  ///< must equal the planner's RobotModel::name if non-empty
  double max_time =
      0.0;  ///< [s] time budget of this request; 0 = PlannerParameters::total_time; must be >= 0
};

/// What happened to one tried grasp (diagnostics).
struct GraspAttempt {
  int grasp_index = -1;
  int variation = 0;  ///< 0 = as given; then roll -/+, tilt -/+, flipped ...
  PlanStatus status = PlanStatus::kNoIk;
  std::string message;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::string message;  ///< one line; names the reason on failure

  JointTrajectory approach;  ///< arm joints: current state -> pre-grasp (OMPL, simplified, timed)
  JointTrajectory grasp;     ///< arm + gripper joints: straight final approach (open), then close
  JointTrajectory lift;      ///< arm + gripper joints (closed): straight up by lift_height
  // Each trajectory's times start at 0.

  int grasp_index = -1;   ///< index into PlanRequest::grasps actually used
  Grasp adjusted_grasp;   ///< the used grasp after variation and standoff (center = TCP at grasp),
                          ///< table frame
  double standoff = 0.0;  ///< [m] back-off used
  std::array<Eigen::Vector3d, 2> finger_contacts{
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};  ///< table frame
  std::array<bool, 2> finger_touches{
      {false, false}};        ///< false: that finger closed without touching the scene
  double closed_width = 0.0;  ///< [m] opening at contact (or fully closed)
  Eigen::Isometry3d pre_grasp_pose = Eigen::Isometry3d::Identity();  ///< TCP, table frame
  Eigen::Isometry3d grasp_pose = Eigen::Isometry3d::Identity();      ///< TCP, table frame
  std::vector<double> pre_grasp_joints, grasp_joints;                ///< arm joints

  std::vector<GraspAttempt> attempts;
  double planning_time = 0.0;  ///< [s] wall
};

class Planner {
 public:
  /// @throw std::invalid_argument for invalid parameters or a RobotModel without arm joints.
  Planner(RobotModel robot, PlannerParameters params = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Never throws: every check of the request is done here and a refusal is a status
  /// (kInvalidInput, kEmptyCloud, with the reason in the message); an unexpected failure inside
  /// is kInternalError. Thread-safe w.r.t. other Planner objects; one plan() at a time per Planner.
  /// @param stop polled often, together with the request's time budget: its token -> kCancelled,
  ///        its deadline or the budget -> kTimeout.
  PlanResult plan(const PlanRequest& request, const Termination& stop = {}) const;

  const RobotModel& robot() const;
  const PlannerParameters& parameters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace planning
}  // namespace haf_grasp
