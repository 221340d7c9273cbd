// Gradient-boosted decision trees on window features: the model, its file and its classifier.
//
// An ensemble is a sum of binary trees over the raw (unscaled) feature values; the decision
// value of a row is base + the leaf values its path reaches in every tree, a log-odds of
// graspability (> 0: graspable), so it drops into the detector like the SVM's decision value.
//
// File format (text, "model.trees"):
//
//   haf_grasp_trees 1
//   features F            number of feature values per row (the folder's features.txt)
//   base B                constant log-odds
//   trees T
//   then per tree: "tree N" and N node lines, node 0 the root:
//     split FEATURE THRESHOLD LEFT RIGHT   row goes LEFT if value <= THRESHOLD (NaN: RIGHT);
//                                          FEATURE 0-based, LEFT/RIGHT node indices > own
//     leaf VALUE
//
// Lines starting with '#' and blank lines are ignored.
#pragma once

#include "haf_grasp/core/classifier.hpp"

#include <string>
#include <vector>

namespace haf_grasp {

struct TreeNode {
  int feature = -1;        ///< -1: leaf
  double threshold = 0.0;  ///< split: left if value <= threshold
  int left = -1, right = -1;
  double value = 0.0;  ///< leaf: added to the decision value
};

struct TreeEnsemble {
  int features = 0;
  double base = 0.0;
  /// All trees' nodes, tree after tree; tree k's root is nodes[roots[k]] and its children are
  /// indexed relative to that root.
  std::vector<TreeNode> nodes;
  std::vector<int> roots;

  int treeCount() const { return static_cast<int>(roots.size()); }
  /// Decision value of one row of `features` values.
  double decide(const double* row) const;
  /// Tree k's leaf value for @p row (the plain walk; decide() sums it over the trees).
  double treeValue(int k, const double* row) const;
  /// @throw std::invalid_argument (saying what is wrong) if a child index is out of its tree,
  ///        not after its parent, a split feature is out of range, or a value is not finite.
  void validate() const;

  /// @throw std::runtime_error naming the file (and line) and the problem.
  static TreeEnsemble load(const std::string& path);
  /// @throw std::runtime_error if the file cannot be written.
  void save(const std::string& path) const;
};

/// The detector's classifier for a model folder with a model.trees. Evaluates a batch of rows
/// tree by tree, 16 rows at a time through each tree without branches (the trees re-laid out
/// breadth first, children side by side, a leaf a node that steps to itself): the same values
/// as TreeEnsemble::decide.
class TreeClassifier : public Classifier {
 public:
  /// @throw std::runtime_error naming the file and the problem, also when the model's feature
  ///        count is not @p expected_features.
  TreeClassifier(const std::string& path, int expected_features);
  explicit TreeClassifier(TreeEnsemble model);
  int featureCount() const override { return model_.features; }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override;
  const TreeEnsemble& model() const { return model_; }

 private:
  void compile();

  TreeEnsemble model_;
  // The compiled trees: node i goes to child + !(row[feature] <= threshold) of walk_[i]
  // (one 16-byte record per node, so a step reads one cache line); a leaf has threshold NaN
  // and child = itself - 1, so it stays; depth steps reach a leaf.
  struct Compiled {
    int first = 0, depth = 0;  // first node, levels
  };
  struct WalkNode {
    double threshold;
    int feature, child;
  };
  std::vector<Compiled> trees_;
  std::vector<WalkNode> walk_;
  std::vector<double> leaf_value_;
};

}  // namespace haf_grasp
