#include "haf_grasp/sim/world_task.hpp"

#include "haf_grasp/sim/error.hpp"

#include <cmath>
#include <sstream>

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

namespace {
bool fingersClosed(const GripperReading& r) { return r.closed < r.open - kNotClosedMargin; }
}  // namespace

AttemptOutcome pickOutcome(const GripperReading& r, double held_width) {
  if (!fingersClosed(r)) return AttemptOutcome::kEmpty;
  if (r.lifted > held_width) return AttemptOutcome::kSuccess;
  if (r.closed > held_width) return AttemptOutcome::kSlipped;
  return AttemptOutcome::kEmpty;
}

std::string describePick(AttemptOutcome outcome, const GripperReading& r) {
  std::ostringstream s;
  if (outcome == AttemptOutcome::kSuccess)
    s << "held at " << r.lifted << " m";
  else if (outcome == AttemptOutcome::kSlipped)
    s << "lost in the lift";
  else if (!fingersClosed(r))
    s << "the fingers did not close (" << r.closed << " m at the " << r.open << " m opening)";
  else
    s << "closed on nothing";
  return s.str();
}

void FailedGrasps::remember(const Eigen::Vector3d& center, const Eigen::Vector3d& closing) {
  if (params_.radius <= 0.0 || !center.allFinite() || !closing.allFinite() || closing.norm() < 1e-9)
    return;
  failed_.emplace_back(center, closing.normalized());
}

bool FailedGrasps::near(const Eigen::Vector3d& center, const Eigen::Vector3d& closing) const {
  if (closing.norm() < 1e-9) return false;
  const Eigen::Vector3d axis = closing.normalized();
  const double min_cos = std::cos(params_.angle);
  for (const auto& f : failed_)
    if ((f.first - center).norm() < params_.radius && std::abs(f.second.dot(axis)) >= min_cos)
      return true;
  return false;
}

std::vector<std::size_t> FailedGrasps::order(const std::vector<Eigen::Vector3d>& centers,
                                             const std::vector<Eigen::Vector3d>& closings) const {
  if (centers.size() != closings.size())
    throw SimError(SimErrorCode::kBadInput,
                   "FailedGrasps::order: centres and closings differ in size");
  std::vector<std::size_t> first, later;
  for (std::size_t i = 0; i < centers.size(); ++i)
    (near(centers[i], closings[i]) ? later : first).push_back(i);
  first.insert(first.end(), later.begin(), later.end());
  return first;
}

}  // namespace sim
}  // namespace haf_grasp
