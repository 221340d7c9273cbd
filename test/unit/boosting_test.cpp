#include "haf_grasp/training/boosting.hpp"
#include "haf_grasp/training/augmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using namespace haf_grasp;
using namespace haf_grasp::training;

namespace {

FeatureMatrix column(std::initializer_list<double> v) {
  FeatureMatrix x(static_cast<Eigen::Index>(v.size()), 1);
  Eigen::Index i = 0;
  for (double d : v) x(i++, 0) = d;
  return x;
}

BoostingParameters stump(double l2) {
  BoostingParameters p;
  p.trees = 1;
  p.max_depth = 1;
  p.learning_rate = 1.0;
  p.min_leaf = 1;
  p.l2 = l2;
  p.threads = 1;
  return p;
}

// n rows of 3 features uniform in [-1, 1], labelled by the XOR of the first two's signs.
void xorRows(unsigned seed, int n, FeatureMatrix& x, std::vector<int>& y) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  x.resize(n, 3);
  y.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = u(rng);
    y[static_cast<std::size_t>(i)] = (x(i, 0) > 0) == (x(i, 1) > 0) ? 1 : -1;
  }
}

// Rows of x whose sign of m's decision is their label's.
int rightCount(const TreeEnsemble& m, const FeatureMatrix& x, const std::vector<int>& y) {
  int right = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    right += (m.decide(x.row(i).data()) > 0) == (y[static_cast<std::size_t>(i)] > 0);
  return right;
}

}  // namespace

TEST(Boosting, BinThresholdsAreMidpointsBetweenDistinctValues) {
  EXPECT_EQ(binThresholds({3, 1, 2, 2}, 255), (std::vector<double>{1.5, 2.5}));
  EXPECT_TRUE(binThresholds({4, 4, 4}, 255).empty());
  // 1000 distinct values in 4 bins: cuts after the 250th, 500th and 750th (the quartiles).
  std::vector<double> v;
  for (int i = 999; i >= 0; --i) v.push_back(i);
  EXPECT_EQ(binThresholds(v, 4), (std::vector<double>{250.5, 500.5, 750.5}));
}

// x = 0 1 2 3, labels - - + +: base log(2/2) = 0, every p = 0.5, gradients p - y = +-0.5,
// hessians 0.25. The split at 1.5 gains (1^2 / 0.5 + 1^2 / 0.5) - 0 = 4, the most of the three;
// Newton leaves -G / (H + l2): -1 / 0.5 = -2 and +2 without the penalty, -+1 / 1.5 with l2 = 1.
TEST(Boosting, OneStumpByHand) {
  const FeatureMatrix x = column({0, 1, 2, 3});
  const std::vector<int> y = {-1, -1, 1, 1};
  for (double l2 : {0.0, 1.0}) {
    const TreeEnsemble m = trainBoostedTrees(x, y, stump(l2));
    EXPECT_DOUBLE_EQ(m.base, 0.0);
    ASSERT_EQ(m.nodes.size(), 3u);
    EXPECT_EQ(m.nodes[0].feature, 0);
    EXPECT_DOUBLE_EQ(m.nodes[0].threshold, 1.5);
    EXPECT_EQ(m.nodes[0].left, 1);
    EXPECT_EQ(m.nodes[0].right, 2);
    const double leaf = 1.0 / (0.5 + l2);
    EXPECT_DOUBLE_EQ(m.nodes[1].value, -leaf) << l2;
    EXPECT_DOUBLE_EQ(m.nodes[2].value, leaf) << l2;
  }
  // Unbalanced labels start at their log-odds: 1 of 4 positive -> log(1/3).
  EXPECT_DOUBLE_EQ(trainBoostedTrees(x, {-1, -1, -1, 1}, stump(0)).base, std::log(1.0 / 3.0));
}

// Class-balance weights on x = 0 1 2 3, labels - - - +: n / (2 n_class) = 4 / 6 for the
// negatives, 4 / 2 for the positive; the weighted positive share is 2 / 4, so the base is 0.
// At p = 0.5 the gradients are w (p - y): 1/3 per negative, -1 for the positive; hessians
// w / 4: 1/6 and 1/2. The split at 2.5 gains 1^2 / 0.5 + 1^2 / 0.5 = 4 (1.5: 2, 0.5: 0.8);
// leaves -G / H = -2 and +2. A weight of 2 is the row repeated: the same tree.
TEST(Boosting, WeightsScaleGradientsAndHessiansByHand) {
  const std::vector<int> y = {-1, -1, -1, 1};
  const std::vector<double> w = classBalanceWeights(y);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_DOUBLE_EQ(w[0], 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(w[3], 2.0);
  EXPECT_EQ(classBalanceWeights({1, 1}), (std::vector<double>{1.0, 1.0}));
  const TreeEnsemble m = trainBoostedTrees(column({0, 1, 2, 3}), y, stump(0), w);
  EXPECT_NEAR(m.base, 0.0, 1e-12);
  ASSERT_EQ(m.nodes.size(), 3u);
  EXPECT_DOUBLE_EQ(m.nodes[0].threshold, 2.5);
  EXPECT_NEAR(m.nodes[1].value, -2.0, 1e-12);
  EXPECT_NEAR(m.nodes[2].value, 2.0, 1e-12);

  BoostingParameters p = stump(1.0);
  p.trees = 3;
  const TreeEnsemble weighted =
      trainBoostedTrees(column({0, 1, 2, 3}), {-1, 1, -1, 1}, p, {1, 2, 1, 1});
  const TreeEnsemble repeated = trainBoostedTrees(column({0, 1, 1, 2, 3}), {-1, 1, 1, -1, 1}, p);
  EXPECT_DOUBLE_EQ(weighted.base, repeated.base);
  ASSERT_EQ(weighted.nodes.size(), repeated.nodes.size());
  for (std::size_t i = 0; i < weighted.nodes.size(); ++i) {
    EXPECT_EQ(weighted.nodes[i].threshold, repeated.nodes[i].threshold);
    EXPECT_NEAR(weighted.nodes[i].value, repeated.nodes[i].value, 1e-12);
  }
}

TEST(Boosting, MinLeafAndDepthZeroLeaveOneLeaf) {
  const FeatureMatrix x = column({0, 1, 2, 3});
  BoostingParameters p = stump(0);
  p.min_leaf = 3;  // no split keeps 3 rows on both sides
  EXPECT_EQ(trainBoostedTrees(x, {-1, -1, 1, 1}, p).nodes.size(), 1u);
  p = stump(0);
  p.max_depth = 0;
  const TreeEnsemble m = trainBoostedTrees(x, {-1, -1, 1, 1}, p);
  ASSERT_EQ(m.nodes.size(), 1u);
  EXPECT_DOUBLE_EQ(m.nodes[0].value, 0.0);  // the gradients sum to 0
}

// XOR of the signs of two features: no single feature predicts it, two levels of splits do
// (greedy growth needs a few more: the first split of a balanced XOR gains almost nothing).
TEST(Boosting, LearnsXorWithDepthTwoAndTheSameModelOnAnyThreadCount) {
  FeatureMatrix x;
  std::vector<int> y;
  xorRows(5, 400, x, y);
  BoostingParameters p;
  p.trees = 50;
  p.max_depth = 3;
  p.min_leaf = 5;
  p.threads = 1;
  const TreeEnsemble one = trainBoostedTrees(x, y, p);
  const int right = rightCount(one, x, y);
  EXPECT_GE(right, 392);  // 98 %
  p.threads = 3;
  const TreeEnsemble three = trainBoostedTrees(x, y, p);
  ASSERT_EQ(three.nodes.size(), one.nodes.size());
  for (std::size_t i = 0; i < one.nodes.size(); ++i) {
    EXPECT_EQ(three.nodes[i].feature, one.nodes[i].feature);
    EXPECT_EQ(three.nodes[i].threshold, one.nodes[i].threshold);
    EXPECT_EQ(three.nodes[i].value, one.nodes[i].value);
  }
}

// Stochastic boosting: each tree on about half the rows and two of the three features still
// learns the XOR (the rows left out of a tree get its value too, else their gradients go
// stale), the same model for the same seed on any thread count, another for another seed.
TEST(Boosting, RowAndFeatureSubsamplingLearnsXorAndIsSeeded) {
  FeatureMatrix x;
  std::vector<int> y;
  xorRows(7, 600, x, y);
  BoostingParameters p;
  p.trees = 120;
  p.max_depth = 3;
  p.min_leaf = 5;
  p.row_fraction = 0.5;
  p.feature_fraction = 0.67;
  p.threads = 1;
  const TreeEnsemble one = trainBoostedTrees(x, y, p);
  const int right = rightCount(one, x, y);
  EXPECT_GE(right, 576);  // 96 %
  p.threads = 2;
  const TreeEnsemble two = trainBoostedTrees(x, y, p);
  ASSERT_EQ(two.nodes.size(), one.nodes.size());
  for (std::size_t i = 0; i < one.nodes.size(); ++i)
    EXPECT_EQ(two.nodes[i].value, one.nodes[i].value);
  p.seed = 2;
  const TreeEnsemble other = trainBoostedTrees(x, y, p);
  bool differs = other.nodes.size() != one.nodes.size();
  for (std::size_t i = 0; !differs && i < one.nodes.size(); ++i)
    differs = other.nodes[i].value != one.nodes[i].value;
  EXPECT_TRUE(differs);
}

// With noisy labels the ensemble converges to the log-odds of each side: 80 % positive for
// x > 0 gives log(0.8 / 0.2) = log 4, 20 % for x < 0 gives -log 4. Rows left out of a tree must
// still get its value; if they did not, their gradients would go stale and every later tree
// would add to the sum again, overshooting to about twice that.
TEST(Boosting, RowSubsamplingConvergesToTheLogOdds) {
  FeatureMatrix x(1000, 1);
  std::vector<int> y(1000);
  for (int i = 0; i < 1000; ++i) {
    x(i, 0) = (i - 499.5) / 500.0;
    const bool majority = i % 5 != 0;
    y[static_cast<std::size_t>(i)] = (x(i, 0) > 0) == majority ? 1 : -1;
  }
  BoostingParameters p = stump(0);
  p.trees = 60;
  p.learning_rate = 0.3;
  p.min_leaf = 200;
  p.row_fraction = 0.5;
  const TreeEnsemble m = trainBoostedTrees(x, y, p);
  const double right = 0.5, left = -0.5;
  EXPECT_NEAR(m.decide(&right), std::log(4.0), 0.15);
  EXPECT_NEAR(m.decide(&left), -std::log(4.0), 0.15);
}

TEST(Boosting, BadInputIsRefusedWithTheReason) {
  const FeatureMatrix x = column({0, 1});
  const BoostingParameters p = stump(0);
  EXPECT_THROW(trainBoostedTrees(FeatureMatrix(0, 1), {}, p), std::invalid_argument);
  EXPECT_THROW(trainBoostedTrees(x, {1}, p), std::invalid_argument);
  EXPECT_THROW(trainBoostedTrees(x, {1, 0}, p), std::invalid_argument);
  EXPECT_THROW(trainBoostedTrees(column({0, std::nan("")}), {1, -1}, p), std::invalid_argument);
  EXPECT_THROW(trainBoostedTrees(x, {1, -1}, p, {1.0}), std::invalid_argument);
  EXPECT_THROW(trainBoostedTrees(x, {1, -1}, p, {1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(trainBoostedTrees(x, {1, -1}, p, {1.0, std::nan("")}), std::invalid_argument);
  auto bad = [&](void (*change)(BoostingParameters&), const char* what) {
    BoostingParameters q = p;
    change(q);
    try {
      trainBoostedTrees(x, {1, -1}, q);
      ADD_FAILURE() << what << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  bad([](BoostingParameters& q) { q.trees = 0; }, "trees must be >= 1");
  bad([](BoostingParameters& q) { q.learning_rate = 0; }, "learning_rate must be in (0, 1]");
  bad([](BoostingParameters& q) { q.max_bins = 256; }, "max_bins must be 2..255");
  bad([](BoostingParameters& q) { q.min_leaf = 0; }, "min_leaf must be >= 1");
  bad([](BoostingParameters& q) { q.l2 = -1; }, "l2 must be >= 0");
  bad([](BoostingParameters& q) { q.max_depth = -1; }, "max_depth must be 0..30");
  bad([](BoostingParameters& q) { q.row_fraction = 0; }, "row_fraction must be in (0, 1]");
  bad([](BoostingParameters& q) { q.feature_fraction = 1.5; },
      "feature_fraction must be in (0, 1]");
}

// The trees' flat-table copies: every cell with |height| < the limit becomes exactly 0 in the
// copy, the rest and the labels stay; the originals come first.
TEST(Augmentation, FlatTableCopiesZeroTheLowCellsAndKeepTheLabels) {
  Dataset d;
  d.window = 2;
  d.heights = {0.001f, -0.002f, 0.05f, 0.003f, 0.0029f, 0.2f, -0.004f, 0.0f};
  d.labels = {1, -1};
  std::vector<int> source;
  const Dataset out = withFlatTableCopies(d, 0.003, &source);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out.labels, (std::vector<int>{1, -1, 1, -1}));
  EXPECT_EQ(source, (std::vector<int>{0, 1, 0, 1}));
  const std::vector<float> copies(out.heights.begin() + 8, out.heights.end());
  EXPECT_EQ(std::vector<float>(out.heights.begin(), out.heights.begin() + 8), d.heights);
  EXPECT_EQ(copies, (std::vector<float>{0.0f, 0.0f, 0.05f, 0.003f, 0.0f, 0.2f, -0.004f, 0.0f}));
  EXPECT_THROW(withFlatTableCopies(d, 0.0), std::invalid_argument);
  EXPECT_THROW(withFlatTableCopies(d, std::nan("")), std::invalid_argument);
}
