// The HAF detector of haf_grasp_core as a benchmark method (in-process, no files).
#pragma once

#include "haf_grasp/core/grasp_balance.hpp"
#include "haf_grasp/core/grasp_centering.hpp"
#include "haf_grasp/sim/grasp_method.hpp"

#include <memory>
#include <optional>
#include <string>

namespace haf_grasp {
class GraspDetector;

namespace sim {

class HafMethod : public GraspMethod {
 public:
  /// Loads the model (features.txt, range.txt, model.svm) from @p model_dir with the detector
  /// profile @p profile ("top": vertical grasps, fully open; "full": the 7-D search with tilts
  /// and narrowed openings), single-threaded (the benchmark already runs rounds in parallel).
  /// The grasps go to the judge as the detector outputs them (approach, closing, opening).
  /// @p max_opening [m] is the judged gripper's full opening (the detector's
  /// max_opening_width: a width fraction f opens to f x max_opening, eq. 7); 0 keeps the
  /// detector's default. @p centering: the detector's grasp centring (its defaults).
  /// @p use_sensor_origin: on a one-view cloud the camera's position is the sensor's, so
  /// finger zones must be seen (DetectorParameters::use_sensor_origin); fused views never.
  /// @p balance: the detector's balance check (its defaults). @p search_score_offset: the
  /// detector's ranking offset of tilted and narrowed grasps (unset: its default).
  /// @throw std::runtime_error naming the model file and the problem; std::invalid_argument
  ///        for an unknown profile or a negative opening.
  explicit HafMethod(const std::string& model_dir, std::string name = "haf",
                     const std::string& profile = "top", double max_opening = 0.0,
                     const CenteringParameters& centering = CenteringParameters(),
                     bool use_sensor_origin = true,
                     const BalanceParameters& balance = BalanceParameters(),
                     std::optional<double> search_score_offset = std::nullopt);
  ~HafMethod() override;
  std::string name() const override { return name_; }
  /// The cloud is passed in the world (table) frame, z up, table at z = 0, NaNs removed.
  Proposal propose(const View& view, Rng& rng) const override;

 private:
  std::unique_ptr<GraspDetector> detector_;        // one view
  std::unique_ptr<GraspDetector> fused_detector_;  // views fused: no sensor position
  std::string name_;
};

}  // namespace sim
}  // namespace haf_grasp
