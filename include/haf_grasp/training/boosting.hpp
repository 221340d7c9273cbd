// Gradient boosting of decision trees for the graspability classifier (logistic loss, Newton
// leaf values, histogram splits; Friedman 2001, Chen & Guestrin 2016). Deterministic: the same
// rows give the same model for any thread count.
#pragma once

#include "haf_grasp/core/features.hpp"
#include "haf_grasp/core/tree_ensemble.hpp"

#include <cstdint>
#include <vector>

namespace haf_grasp {
namespace training {

struct BoostingParameters {
  // 250 x 6: on the last 20 % of the shipped model's training windows (scene order), trained
  // on the first 80 %, 85.5 % validation accuracy against 84.5 % for 300 x 8, 84.7 % for 200 x 8,
  // 84.6 % for 400 x 5 and 83.9 % for 150 x 10; detection cost is trees x depth.
  int trees = 250;             ///< boosting rounds
  int max_depth = 6;           ///< levels of splits per tree
  double learning_rate = 0.1;  ///< shrinkage of every leaf value
  int max_bins = 255;          ///< split candidates per feature (quantiles of its values), <= 255
  int min_leaf = 20;           ///< rows a leaf must keep
  double min_hessian = 1e-3;   ///< sum of p (1 - p) a leaf must keep
  double l2 = 1.0;             ///< L2 penalty on leaf values (lambda)
  /// Stochastic boosting (Friedman 2002): each tree is grown on a seeded share of the rows and
  /// may split on a seeded share of the features (both redrawn per tree); 1 = all.
  double row_fraction = 1.0;
  double feature_fraction = 1.0;
  std::uint64_t seed = 1;  ///< of those draws
  int threads = 0;         ///< features scanned in parallel; 0 = hardware concurrency
  /// @throw std::invalid_argument saying which value is out of range.
  void validate() const;
};

/// Split candidates of one column: up to max_bins - 1 ascending distinct values; a value v
/// falls into bin (number of candidates < v), so "bin <= b" is "v <= candidate b".
std::vector<double> binThresholds(std::vector<double> column, int max_bins);

/// Fits an ensemble to rows @p x with labels @p y (+1 / -1). @p weights (optional, one per
/// row, > 0) scale each row's gradient and hessian, as if the row were repeated that often;
/// empty = every row weight 1. The start score is the weighted log-odds of the positives.
/// @throw std::invalid_argument on an empty set, a label that is not +-1, a non-finite feature
///        value, a weight that is not finite and > 0, mismatched sizes or bad parameters.
TreeEnsemble trainBoostedTrees(const FeatureMatrix& x, const std::vector<int>& y,
                               const BoostingParameters& params,
                               const std::vector<double>& weights = {});

/// Per-row weights that give both classes of @p y the same total weight, summing to the row
/// count (n / (2 n_class)); all 1 if a class is missing.
std::vector<double> classBalanceWeights(const std::vector<int>& y);

}  // namespace training
}  // namespace haf_grasp
