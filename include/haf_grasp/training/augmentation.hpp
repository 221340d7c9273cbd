// Training-set augmentation (IJRR 2015 section 4.1: "scaling, mirroring, truncating, and
// inverting"), on W x W height windows. Each transform is applied to the original example
// (they are not compounded); the original is always kept first.
#pragma once

#include "haf_grasp/training/first_model.hpp"

#include <vector>

namespace haf_grasp {
namespace training {

struct AugmentParameters {
  /// Mirroring about the closing axis, about the approach plane, and both (180 deg roll):
  /// a parallel gripper is symmetric, so the label is kept. 3 copies.
  bool mirror = true;
  /// Heights scaled about the table by these factors (taller / flatter objects), label kept.
  std::vector<double> height_scales{0.9, 1.1};
  /// Truncating: rows farther than this from the window centre (along y, i.e. outside the
  /// fingers' and palm's footprint) are cut to the table (0); what the gripper never touches
  /// does not change the outcome, so the label is kept. <= 0 disables.
  int truncate_keep_rows = 3;  ///< [cells] rows centre-3 .. centre+2 are kept for 3
  /// Inverting: a positive window turned upside down (h -> max - h) is a pit the fingers
  /// cannot enclose => a negative example.
  bool invert_positives = true;
};

/// Returns the originals followed by their transforms (order: per example, originals in the
/// input order first, then each transform for every example). Deterministic.
/// @p source (optional) receives, per output example, the index of the input example it was
/// made from, so that cross-validation can keep all copies of a window in one fold.
Dataset augment(const Dataset& in, const AugmentParameters& params,
                std::vector<int>* source = nullptr);

/// The rows of @p in followed by a copy of each in which every cell with |height| < @p below
/// [m] is exactly 0: the table as a noise-free or plane-projected
/// cloud shows it. Label kept. The trees' training rows: without them, trees learn the
/// simulated sensor's table noise (cells of 1-2 mm) and call a box on a perfectly flat table
/// ungraspable. @p source (optional) gets each row's index in @p in.
Dataset withFlatTableCopies(const Dataset& in, double below, std::vector<int>* source = nullptr);

/// Single-window transforms (row-major W x W), exposed for tests.
std::vector<float> mirrorColumns(const std::vector<float>& window, int w);
std::vector<float> mirrorRows(const std::vector<float>& window, int w);
std::vector<float> truncateRows(const std::vector<float>& window, int w, int keep);
std::vector<float> invertHeights(const std::vector<float>& window);

}  // namespace training
}  // namespace haf_grasp
