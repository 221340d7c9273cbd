#include "haf_grasp/sim/world_task.hpp"

#include "haf_grasp/sim/error.hpp"

namespace haf_grasp {
namespace sim {

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::kEmpty:
      return "empty";
    case StopReason::kNoGrasp:
      return "no_grasp";
    case StopReason::kFailureLimit:
      return "failure_limit";
    case StopReason::kAttemptLimit:
      return "attempt_limit";
    case StopReason::kPreempted:
      return "preempted";
    case StopReason::kError:
      return "error";
  }
  return "?";
}

const char* toString(AttemptOutcome outcome) {
  switch (outcome) {
    case AttemptOutcome::kSuccess:
      return "success";
    case AttemptOutcome::kNoGrasp:
      return "no_grasp";
    case AttemptOutcome::kNoPlan:
      return "no_plan";
    case AttemptOutcome::kApproachCollision:
      return "approach_collision";
    case AttemptOutcome::kEmpty:
      return "empty";
    case AttemptOutcome::kSlipped:
      return "slipped";
    case AttemptOutcome::kExecutionError:
      return "execution_error";
  }
  return "?";
}

AttemptOutcome attemptOutcome(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::kSuccess:
      return AttemptOutcome::kSuccess;
    case GraspOutcome::kApproachCollision:
      return AttemptOutcome::kApproachCollision;
    case GraspOutcome::kEmpty:
      return AttemptOutcome::kEmpty;
    case GraspOutcome::kSlipped:
      return AttemptOutcome::kSlipped;
  }
  return AttemptOutcome::kEmpty;
}

bool isFailure(AttemptOutcome outcome) {
  return outcome != AttemptOutcome::kSuccess && outcome != AttemptOutcome::kNoGrasp;
}

std::string TaskLimits::check() const {
  if (max_attempts <= 0)
    return "max_attempts must be > 0 (got " + std::to_string(max_attempts) + ")";
  if (max_consecutive_failures <= 0)
    return "max_consecutive_failures must be > 0 (got " + std::to_string(max_consecutive_failures) +
           ")";
  return "";
}

TaskLoop::TaskLoop(TaskLimits limits) : limits_(limits) {
  const std::string why = limits_.check();
  if (!why.empty()) throw SimError(SimErrorCode::kBadInput, why);
}

std::optional<StopReason> TaskLoop::beforeAttempt(int objects_left, bool preempt_requested) const {
  if (objects_left == 0) return StopReason::kEmpty;
  if (preempt_requested) return StopReason::kPreempted;
  if (attempts_ >= limits_.max_attempts) return StopReason::kAttemptLimit;
  return std::nullopt;
}

std::optional<StopReason> TaskLoop::afterAttempt(AttemptOutcome outcome, int removed) {
  ++attempts_;
  removed_ += removed;
  if (outcome == AttemptOutcome::kNoGrasp) return StopReason::kNoGrasp;
  if (outcome == AttemptOutcome::kSuccess) {
    ++successes_;
    consecutive_ = 0;
    return std::nullopt;
  }
  if (++consecutive_ >= limits_.max_consecutive_failures) return StopReason::kFailureLimit;
  return std::nullopt;
}

}  // namespace sim
}  // namespace haf_grasp
