// Candidate feature generation and F-score selection (section 5.3, eq. 6).
#pragma once

#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/core/features.hpp"

#include <cstdint>
#include <vector>

namespace haf_grasp {
namespace training {

struct CandidateParameters {
  int window = 14;             ///< [cells]
  int count = 4000;            ///< distinct candidates to generate (HAF + SHAF)
  double shaf_fraction = 0.3;  ///< share of SHAF candidates
};

/// Seeded generator of distinct HAF candidates (2, 3 and 4 nested or side-by-side regions
/// with weights) and SHAF candidates (three disjoint equal regions along the closing axis).
std::vector<Feature> generateCandidates(const CandidateParameters& params, std::uint64_t seed);

/// F-score (eq. 6) of every column of `x` for labels `y` (+1 / -1). Columns with zero
/// within-class variance get 0 unless their class means differ (then a large finite value).
std::vector<double> fScores(const FeatureMatrix& x, const std::vector<int>& y);

/// The paper's baseline of section 5.1 as a feature set: one feature per cell, its raw height
/// (a two-region HAF {cell, cell} with weights {1, 0}), row-major. Usable by the detector.
FeatureSet rawHeightFeatures(int window);

/// Window-shape features for the boosted trees, which split on one value at a time and so
/// cannot take a maximum or a difference of cells themselves (W = @p window, centre rows and
/// columns m-1 .. m with m = W / 2; for the 14-cell window of 1 cm cells the finger boxes are
/// the generic gripper's fully open finger footprints):
///  - per column, the highest cell of the rows m-1..m, m-2..m+1, m-3..m+2 and 0..W-1 (4 W);
///  - per row, the highest cell of the columns 3..W-4 (between the fingers) and 0..W-1 (2 W);
///  - the highest cell of the left finger box L (rows m-2..m+1, cols 1..3), of the right one R
///    (cols W-4..W-2), of the centre C (rows m-1..m, cols m-2..m+1), of the closing band B
///    (rows m-1..m, cols 3..W-4) and of L and R; C and B minus the highest of L and R; C - L,
///    C - R (9);
///  - every cell's height minus the mean of the centre 2 x 2 cells (W^2 HAFs), row-major.
/// @throw std::invalid_argument if @p window < 8.
FeatureSet windowShapeFeatures(int window);

/// Redundancy removal on top of F-score ranking: columns of @p values are candidates in
/// decreasing F-score; a column is kept unless its absolute correlation with an already kept
/// one exceeds @p max_correlation (constant columns are skipped). Returns up to @p k column
/// indices in order.
std::vector<int> decorrelatedOrder(const FeatureMatrix& values, int k, double max_correlation);

/// Indices of the `k` largest scores, best first (ties: lower index first).
std::vector<int> topK(const std::vector<double>& scores, int k);

}  // namespace training
}  // namespace haf_grasp
