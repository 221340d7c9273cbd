#include "haf_grasp/core/tree_ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace haf_grasp {
namespace {

// Reads the non-comment lines of a model.trees file, one at a time, with their line numbers.
class LineReader {
 public:
  LineReader(std::istream& in, const std::string& path) : in_(in), path_(path) {}
  // The next content line's words in `words`; false at the end of the file.
  bool next(std::istringstream& words) {
    std::string line;
    while (std::getline(in_, line)) {
      ++number_;
      if (line.find('\0') != std::string::npos) fail("NUL byte (not a text file?)");
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      words.clear();
      words.str(line);
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": line " + std::to_string(number_) + ": " + what);
  }
  // The next line must be "<key> <value>" (nothing after it).
  template <typename T>
  T keyed(const char* key) {
    std::istringstream w;
    if (!next(w)) fail(std::string("expected '") + key + " ...', got the end of the file");
    std::string k;
    T v{};
    if (!(w >> k) || k != key || !(w >> v)) fail(std::string("expected '") + key + " <value>'");
    expectEnd(w);
    return v;
  }
  void expectEnd(std::istringstream& w) const {
    std::string rest;
    if (w >> rest) fail("unexpected '" + rest + "' at the end of the line");
  }

 private:
  std::istream& in_;
  std::string path_;
  int number_ = 0;
};

TreeNode readNode(LineReader& r) {
  std::istringstream w;
  if (!r.next(w)) r.fail("expected a node line, got the end of the file");
  std::string kind;
  w >> kind;
  TreeNode n;
  if (kind == "leaf") {
    if (!(w >> n.value)) r.fail("expected 'leaf <value>'");
  } else if (kind == "split") {
    if (!(w >> n.feature >> n.threshold >> n.left >> n.right))
      r.fail("expected 'split <feature> <threshold> <left> <right>'");
  } else {
    r.fail("expected 'split' or 'leaf', got '" + kind + "'");
  }
  r.expectEnd(w);
  return n;
}

}  // namespace

double TreeEnsemble::treeValue(int k, const double* row) const {
  const TreeNode* t = &nodes[static_cast<std::size_t>(roots[static_cast<std::size_t>(k)])];
  const TreeNode* n = t;
  while (n->feature >= 0) n = t + (row[n->feature] <= n->threshold ? n->left : n->right);
  return n->value;
}

double TreeEnsemble::decide(const double* row) const {
  double sum = base;
  for (int k = 0; k < treeCount(); ++k) sum += treeValue(k, row);
  return sum;
}

void TreeEnsemble::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("tree model: " + what); };
  if (features < 1) bad("features must be >= 1");
  if (!std::isfinite(base)) bad("base is not finite");
  if (roots.empty()) bad("no trees");
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const int begin = roots[k];
    const int end = k + 1 < roots.size() ? roots[k + 1] : static_cast<int>(nodes.size());
    if (begin < 0 || begin >= end || end > static_cast<int>(nodes.size()))
      bad("tree " + std::to_string(k) + " has no nodes");
    for (int i = begin; i < end; ++i) {
      const TreeNode& n = nodes[static_cast<std::size_t>(i)];
      const std::string where = "tree " + std::to_string(k) + " node " + std::to_string(i - begin);
      if (n.feature < 0) {
        if (!std::isfinite(n.value)) bad(where + ": leaf value is not finite");
        continue;
      }
      if (n.feature >= features)
        bad(where + ": feature " + std::to_string(n.feature) + " out of 0.." +
            std::to_string(features - 1));
      if (std::isnan(n.threshold)) bad(where + ": threshold is NaN");
      for (int c : {n.left, n.right})
        if (c <= i - begin || begin + c >= end)
          bad(where + ": child " + std::to_string(c) + " is not a later node of its tree");
    }
  }
}

TreeEnsemble TreeEnsemble::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  LineReader r(in, path);
  {
    std::istringstream w;
    std::string magic;
    int version = 0;
    if (!r.next(w) || !(w >> magic >> version) || magic != "haf_grasp_trees")
      r.fail("not a haf_grasp_trees file");
    if (version != 1) r.fail("format version " + std::to_string(version) + " (expected 1)");
  }
  TreeEnsemble m;
  m.features = r.keyed<int>("features");
  m.base = r.keyed<double>("base");
  const long trees = r.keyed<long>("trees");
  if (trees < 1 || trees > 100000) r.fail("trees must be 1..100000");
  for (long k = 0; k < trees; ++k) {
    const long count = r.keyed<long>("tree");
    if (count < 1 || count > 1000000) r.fail("a tree must have 1..1000000 nodes");
    m.roots.push_back(static_cast<int>(m.nodes.size()));
    for (long i = 0; i < count; ++i) m.nodes.push_back(readNode(r));
  }
  std::istringstream w;
  if (r.next(w)) r.fail("unexpected content after the last tree");
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return m;
}

void TreeEnsemble::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  char buf[64];
  auto num = [&buf](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  out << "haf_grasp_trees 1\nfeatures " << features << "\nbase " << num(base) << "\ntrees "
      << roots.size() << "\n";
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const int begin = roots[k];
    const int end = k + 1 < roots.size() ? roots[k + 1] : static_cast<int>(nodes.size());
    out << "tree " << end - begin << "\n";
    for (int i = begin; i < end; ++i) {
      const TreeNode& n = nodes[static_cast<std::size_t>(i)];
      if (n.feature < 0)
        out << "leaf " << num(n.value) << "\n";
      else
        out << "split " << n.feature << " " << num(n.threshold) << " " << n.left << " " << n.right
            << "\n";
    }
  }
  if (!out.flush()) throw std::runtime_error(path + ": write failed");
}

TreeClassifier::TreeClassifier(const std::string& path, int expected_features)
    : model_(TreeEnsemble::load(path)) {
  if (model_.features != expected_features)
    throw std::runtime_error(path + ": the model has " + std::to_string(model_.features) +
                             " features, the feature file " + std::to_string(expected_features));
  compile();
}

TreeClassifier::TreeClassifier(TreeEnsemble model) : model_(std::move(model)) {
  model_.validate();
  compile();
}

void TreeClassifier::compile() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int root : model_.roots) {
    Compiled c;
    c.first = static_cast<int>(walk_.size());
    // Breadth first: (node of the file's tree, its depth); children get adjacent slots.
    std::vector<std::pair<int, int>> queue{{0, 0}};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const TreeNode& n = model_.nodes[static_cast<std::size_t>(root + queue[q].first)];
      const int me = c.first + static_cast<int>(q);
      c.depth = std::max(c.depth, queue[q].second);
      if (n.feature < 0) {
        walk_.push_back({nan, 0, me - 1});  // !(x <= NaN) always: child + 1 = itself
        leaf_value_.push_back(n.value);
        continue;
      }
      walk_.push_back({n.threshold, n.feature, c.first + static_cast<int>(queue.size())});
      leaf_value_.push_back(0.0);
      queue.push_back({n.left, queue[q].second + 1});
      queue.push_back({n.right, queue[q].second + 1});
    }
    trees_.push_back(c);
  }
}

void TreeClassifier::decide(const FeatureRows& raw, Eigen::VectorXd& out) const {
  if (raw.cols() != model_.features)
    throw std::invalid_argument("TreeClassifier: rows have " + std::to_string(raw.cols()) +
                                " features, the model " + std::to_string(model_.features));
  out.setConstant(raw.rows(), model_.base);
  constexpr int kBlock = 16;
  const WalkNode* node = walk_.data();
  for (Eigen::Index r0 = 0; r0 < raw.rows(); r0 += kBlock) {
    const int m = static_cast<int>(std::min<Eigen::Index>(kBlock, raw.rows() - r0));
    const double* row[kBlock];
    for (int k = 0; k < m; ++k) row[k] = raw.row(r0 + k).data();
    for (const Compiled& t : trees_) {
      int at[kBlock];
      for (int k = 0; k < m; ++k) at[k] = t.first;
      for (int level = 0; level < t.depth; ++level)
        for (int k = 0; k < m; ++k) {
          const WalkNode& n = node[at[k]];
          at[k] = n.child + !(row[k][n.feature] <= n.threshold);
        }
      for (int k = 0; k < m; ++k) out[r0 + k] += leaf_value_[static_cast<std::size_t>(at[k])];
    }
  }
}

}  // namespace haf_grasp
