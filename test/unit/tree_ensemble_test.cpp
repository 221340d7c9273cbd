#include "haf_grasp/core/tree_ensemble.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

using namespace haf_grasp;

namespace {

const std::string& dir() {
  static const std::string d = test::scratchDir("haf_tree_ensemble_test");
  return d;
}

// base 0.1; tree 0: x0 <= 0.5 ? -1 : (x1 <= -2 ? 0.5 : 2); tree 1: the leaf 0.25.
const char* kTwoTrees =
    "haf_grasp_trees 1\n"
    "# a comment\n"
    "features 2\n"
    "base 0.1\n"
    "trees 2\n"
    "tree 5\n"
    "split 0 0.5 1 2\n"
    "leaf -1\n"
    "split 1 -2 3 4\n"
    "\n"
    "leaf 0.5\n"
    "leaf 2\n"
    "tree 1\n"
    "leaf 0.25\n";

std::string loadError(const std::string& name, const std::string& text) {
  const std::string path = test::writeFile(dir(), name, text);
  try {
    TreeEnsemble::load(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TreeEnsemble, DecisionIsTheBasePlusTheLeafOfEveryTree) {
  const TreeEnsemble m = TreeEnsemble::load(test::writeFile(dir(), "two.trees", kTwoTrees));
  ASSERT_EQ(m.features, 2);
  ASSERT_EQ(m.treeCount(), 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double x0, x1, expected;
  };
  for (const Case& c : {Case{0.3, 9, 0.1 - 1 + 0.25},     // left at the root
                        Case{0.5, 9, 0.1 - 1 + 0.25},     // a value equal to the threshold: left
                        Case{0.7, -3, 0.1 + 0.5 + 0.25},  // right, then left
                        Case{0.7, -2, 0.1 + 0.5 + 0.25},  // equal again: left
                        Case{0.7, 1, 0.1 + 2 + 0.25},     // right, right
                        Case{nan, 1, 0.1 + 2 + 0.25}}) {  // NaN goes right
    const double row[2] = {c.x0, c.x1};
    EXPECT_DOUBLE_EQ(m.decide(row), c.expected) << c.x0 << " " << c.x1;
  }
}

TEST(TreeEnsemble, SaveThenLoadGivesTheSameDecisions) {
  TreeEnsemble m = TreeEnsemble::load(test::writeFile(dir(), "two.trees", kTwoTrees));
  m.nodes[0].threshold = 0.1 + 0.2;  // not exactly representable in few digits
  m.nodes[3].value = 1.0 / 3.0;
  const std::string path = dir() + "/round_trip.trees";
  m.save(path);
  const TreeEnsemble back = TreeEnsemble::load(path);
  ASSERT_EQ(back.nodes.size(), m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    EXPECT_EQ(back.nodes[i].feature, m.nodes[i].feature);
    EXPECT_EQ(back.nodes[i].threshold, m.nodes[i].threshold);
    EXPECT_EQ(back.nodes[i].value, m.nodes[i].value);
    EXPECT_EQ(back.nodes[i].left, m.nodes[i].left);
    EXPECT_EQ(back.nodes[i].right, m.nodes[i].right);
  }
  EXPECT_EQ(back.roots, m.roots);
  EXPECT_EQ(back.base, m.base);
}

TEST(TreeEnsemble, BrokenFilesAreRefusedWithTheFileLineAndProblem) {
  const std::string head = "haf_grasp_trees 1\nfeatures 2\nbase 0\ntrees 1\n";
  struct Case {
    const char* name;
    std::string text, expected;
  };
  const Case cases[] = {
      {"magic.trees", "libsvm 1\n", "line 1: not a haf_grasp_trees file"},
      {"version.trees", "haf_grasp_trees 2\n", "line 1: format version 2 (expected 1)"},
      {"no_features.trees", "haf_grasp_trees 1\nbase 0\n", "line 2: expected 'features <value>'"},
      {"truncated.trees", head + "tree 3\nsplit 0 1 1 2\nleaf 1\n",
       "line 7: expected a node line, got the end of the file"},
      {"backwards.trees", head + "tree 3\nleaf 1\nsplit 0 1 0 2\nleaf 2\n",
       "tree 0 node 1: child 0 is not a later node of its tree"},
      {"outside.trees", head + "tree 3\nsplit 0 1 1 3\nleaf 1\nleaf 2\n",
       "tree 0 node 0: child 3 is not a later node of its tree"},
      {"feature.trees", head + "tree 3\nsplit 2 1 1 2\nleaf 1\nleaf 2\n",
       "tree 0 node 0: feature 2 out of 0..1"},
      {"nan_leaf.trees", head + "tree 1\nleaf nan\n", "line 6: expected 'leaf <value>'"},
      {"kind.trees", head + "tree 1\nnode 1\n", "line 6: expected 'split' or 'leaf', got 'node'"},
      {"trailing.trees", head + "tree 1\nleaf 1\nleaf 2\n",
       "line 7: unexpected content after the last tree"},
      {"extra.trees", head + "tree 1\nleaf 1 2\n", "line 6: unexpected '2' at the end of the line"},
      {"zero_trees.trees", "haf_grasp_trees 1\nfeatures 2\nbase 0\ntrees 0\n",
       "line 4: trees must be 1..100000"},
      {"nul.trees", std::string("haf_grasp_trees 1\nfeat\0ures 2\n", 30),
       "line 2: NUL byte (not a text file?)"},
  };
  for (const Case& c : cases) {
    const std::string e = loadError(c.name, c.text);
    EXPECT_NE(e.find(c.name), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(loadError("missing.trees/none", "").find("cannot open"), std::string::npos);
}

TEST(TreeEnsemble, AModelBuiltInMemoryIsValidatedToo) {
  TreeEnsemble m = TreeEnsemble::load(test::writeFile(dir(), "two.trees", kTwoTrees));
  m.nodes[1].value = std::numeric_limits<double>::infinity();
  try {
    TreeClassifier c(m);
    ADD_FAILURE() << "an infinite leaf was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tree 0 node 1: leaf value is not finite"),
              std::string::npos)
        << e.what();
  }
  m.nodes[1].value = 0;
  m.nodes[2].threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TreeClassifier{m}, std::invalid_argument);
}

TEST(TreeClassifier, DecidesEveryRowAndChecksTheFeatureCount) {
  const std::string path = test::writeFile(dir(), "two.trees", kTwoTrees);
  const TreeClassifier c(path, 2);
  FeatureMatrix x(3, 2);
  x << 0.3, 9, 0.7, -3, 0.7, 1;
  Eigen::VectorXd out;
  c.decide(x, out);
  ASSERT_EQ(out.size(), 3);
  EXPECT_DOUBLE_EQ(out[0], -0.65);
  EXPECT_DOUBLE_EQ(out[1], 0.85);
  EXPECT_DOUBLE_EQ(out[2], 2.35);
  try {
    TreeClassifier(path, 3);
    ADD_FAILURE() << "a 2-feature model was accepted for 3 features";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the model has 2 features, the feature file 3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(c.decide(FeatureMatrix::Zero(1, 3), out), std::invalid_argument);
}

TEST(TreeClassifier, AModelFolderWithTreesUsesThemInsteadOfAnSvm) {
  const std::string folder = dir() + "/folder";
  std::filesystem::create_directories(folder);
  test::writeFile(folder, "model.trees", kTwoTrees);
  // No model.svm or range.txt: the trees alone make the folder's classifier.
  const auto c = loadClassifier(ModelFiles::inFolder(folder), 2, true);
  ASSERT_NE(dynamic_cast<const TreeClassifier*>(c.get()), nullptr);
  FeatureMatrix x(1, 2);
  x << 0.7, 1;
  Eigen::VectorXd out;
  c->decide(x, out);
  EXPECT_DOUBLE_EQ(out[0], 2.35);
}

namespace {

// A random tree of up to `depth` levels appended to m in the file's layout (pre-order).
int randomTree(TreeEnsemble& m, int root, int depth, std::mt19937& rng) {
  const int me = static_cast<int>(m.nodes.size());
  TreeNode n;
  if (depth == 0 || rng() % 4 == 0) {
    n.value = static_cast<double>(rng() % 1000) / 100.0 - 5.0;
    m.nodes.push_back(n);
    return me;
  }
  n.feature = static_cast<int>(rng() % static_cast<unsigned>(m.features));
  n.threshold = static_cast<double>(rng() % 5);
  m.nodes.push_back(n);
  m.nodes[static_cast<std::size_t>(me)].left = randomTree(m, root, depth - 1, rng) - root;
  m.nodes[static_cast<std::size_t>(me)].right = randomTree(m, root, depth - 1, rng) - root;
  return me;
}

}  // namespace

// The batched, branch-free evaluation must give TreeEnsemble::decide's value bit for bit, also
// for values equal to a threshold (left), NaN (right), single-leaf trees and a last partial block.
TEST(TreeClassifier, BatchedEvaluationEqualsTheReferenceWalk) {
  std::mt19937 rng(11);
  TreeEnsemble m;
  m.features = 5;
  m.base = -0.3;
  for (int t = 0; t < 40; ++t) {
    const int root = static_cast<int>(m.nodes.size());
    m.roots.push_back(root);
    randomTree(m, root, t % 7, rng);  // t % 7 == 0: a single leaf
  }
  const TreeClassifier c(m);
  FeatureMatrix x(37, 5);  // two full blocks of 16 and a partial one
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      x(i, j) = rng() % 7 == 0 ? std::numeric_limits<double>::quiet_NaN()
                               : static_cast<double>(rng() % 11) / 2.0 - 0.5;
  Eigen::VectorXd out;
  c.decide(x, out);
  ASSERT_EQ(out.size(), x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) EXPECT_EQ(out[i], m.decide(x.row(i).data())) << i;
}
