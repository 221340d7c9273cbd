// The stop rules of a clutter-removal task (IJRR 2015 sections 8.2, 8.3): attempt after attempt
// until the table is empty, no grasp is found, too many failures in a row, the attempt limit,
// or a preempt. ROS-free: the clear_table node and the benchmark's rounds both run their loop
// through a TaskLoop, so their counts and stop reasons mean the same.
#pragma once

#include "haf_grasp/sim/grasp_judge.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace haf_grasp {
namespace sim {

/// Why a task ended (same numbers as haf_grasp/ClearTable's STOP_* result constants).
enum class StopReason {
  kEmpty = 0,         ///< nothing left on the table (in the basket)
  kNoGrasp = 1,       ///< the detector found no grasp
  kFailureLimit = 2,  ///< max_consecutive_failures failed attempts in a row
  kAttemptLimit = 3,  ///< max_attempts attempts made
  kPreempted = 4,     ///< cancelled between attempts
  kError = 5,         ///< a stage failed in a way that is not a grasp failure (message says why)
};
const char* toString(StopReason reason);

/// What one attempt ended with (same numbers as haf_grasp/ClearTable's OUTCOME_* constants).
enum class AttemptOutcome {
  kSuccess = 0,            ///< an object was lifted and is held
  kNoGrasp = 1,            ///< the detector returned no grasp (ends the task)
  kNoPlan = 2,             ///< no grasp could be reached (IK, path, approach)
  kApproachCollision = 3,  ///< the hand hit something on the final approach
  kEmpty = 4,              ///< the fingers closed on nothing
  kSlipped = 5,            ///< something was between the fingers but lost in the lift
  kExecutionError = 6,     ///< the driver refused or failed a trajectory
};
const char* toString(AttemptOutcome outcome);
/// The task's outcome of a judged grasp (the judge's outcomes have the same names).
AttemptOutcome attemptOutcome(GraspOutcome outcome);
/// A failure for the consecutive-failure rule: every outcome but kSuccess and kNoGrasp.
bool isFailure(AttemptOutcome outcome);

struct TaskLimits {
  int max_attempts = 10;             ///< attempts per task (> 0)
  int max_consecutive_failures = 2;  ///< failures in a row that end the task (> 0; VGN/GIGA: 2)
  /// "" if valid, else one line naming the bad field.
  std::string check() const;
};

/// Counts and stop decisions of one task. Call beforeAttempt() before each attempt and
/// afterAttempt() with its outcome; each returns the reason to stop now, if any.
class TaskLoop {
 public:
  /// @throw SimError(kBadInput) if @p limits fails check().
  explicit TaskLoop(TaskLimits limits);

  /// @param objects_left objects on the table now (< 0: unknown, never "empty").
  std::optional<StopReason> beforeAttempt(int objects_left, bool preempt_requested) const;
  /// Counts the attempt; @p removed objects it took off the table.
  std::optional<StopReason> afterAttempt(AttemptOutcome outcome, int removed);

  int attempts() const { return attempts_; }
  int successes() const { return successes_; }
  int removed() const { return removed_; }
  int consecutiveFailures() const { return consecutive_; }
  const TaskLimits& limits() const { return limits_; }

 private:
  TaskLimits limits_;
  int attempts_ = 0, successes_ = 0, removed_ = 0, consecutive_ = 0;
};

/// What the gripper's width told after a pick (no approach collision): [m] the commanded pre-grasp
/// opening, the width after closing and the width after the lift.
struct GripperReading {
  double open = 0.0, closed = 0.0, lifted = 0.0;
};
/// [m] a closed width this near the opening: the fingers never closed.
constexpr double kNotClosedMargin = 0.001;
/// From the gripper alone, as on a real robot: kEmpty if the fingers never closed (closed width
/// within kNotClosedMargin of the opening, e.g. a planned contact width equal to the opening) or
/// closed to <= held_width; kSuccess if still open wider than held_width after the lift;
/// kSlipped if something was between the fingers after closing but not after the lift.
AttemptOutcome pickOutcome(const GripperReading& r, double held_width);
/// The attempt's one-line message for that outcome ("held at 0.027 m", "lost in the lift", ...).
std::string describePick(AttemptOutcome outcome, const GripperReading& r);

/// The grasps that failed since an object was last removed. Detection on an unchanged scene
/// returns the same ranking, so without it the task repeats one failing grasp until the failure
/// limit. order() puts the grasps that are not near a failed one first; the near ones follow,
/// both in rank order (demoted, not dropped: a pushed object may become graspable there).
struct FailedGraspParameters {
  double radius = 0.02;               ///< [m] centres closer than this are near (0: off)
  double angle = 20.0 * kPi / 180.0;  ///< [rad] closing axes (mod pi) within this are near
};

class FailedGrasps {
 public:
  using Parameters = FailedGraspParameters;
  FailedGrasps() = default;
  explicit FailedGrasps(Parameters params) : params_(params) {}
  /// Remembers a failed grasp (any frame, the same for every call).
  void remember(const Eigen::Vector3d& center, const Eigen::Vector3d& closing);
  /// Forgets all: call when an object was removed (the scene has changed).
  void clear() { failed_.clear(); }
  bool near(const Eigen::Vector3d& center, const Eigen::Vector3d& closing) const;
  /// Indices into the ranked grasps, not-near first, each group in rank order.
  std::vector<std::size_t> order(const std::vector<Eigen::Vector3d>& centers,
                                 const std::vector<Eigen::Vector3d>& closings) const;
  std::size_t size() const { return failed_.size(); }

 private:
  Parameters params_;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> failed_;  // centre, unit closing
};

}  // namespace sim
}  // namespace haf_grasp
