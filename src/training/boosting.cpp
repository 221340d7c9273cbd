#include "haf_grasp/training/boosting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>

namespace haf_grasp {
namespace training {
namespace {

// Runs fn(begin, end) on [0, n) split into `threads` contiguous parts.
template <typename Fn>
void parallelFor(int n, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] { fn(n * t / threads, n * (t + 1) / threads); });
  fn(0, n / threads);
  for (auto& th : pool) th.join();
}

struct Bin {
  double g = 0, h = 0;
  int n = 0;
};

struct Split {
  double gain = 0;
  int feature = -1, bin = -1;
};

// Binned feature columns, column-major: bins[j * n + i].
struct BinnedRows {
  int n = 0, d = 0;
  std::vector<std::vector<double>> thresholds;  // per feature
  std::vector<std::uint8_t> bins;
  int binCount(int j) const { return static_cast<int>(thresholds[j].size()) + 1; }
};

BinnedRows binRows(const FeatureMatrix& x, int max_bins, int threads) {
  BinnedRows b;
  b.n = static_cast<int>(x.rows());
  b.d = static_cast<int>(x.cols());
  b.thresholds.resize(static_cast<std::size_t>(b.d));
  b.bins.resize(static_cast<std::size_t>(b.n) * b.d);
  parallelFor(b.d, threads, [&](int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      std::vector<double> col(static_cast<std::size_t>(b.n));
      for (int i = 0; i < b.n; ++i) col[static_cast<std::size_t>(i)] = x(i, j);
      const std::vector<double>& t = b.thresholds[static_cast<std::size_t>(j)] =
          binThresholds(col, max_bins);
      for (int i = 0; i < b.n; ++i)
        b.bins[static_cast<std::size_t>(j) * b.n + i] =
            static_cast<std::uint8_t>(std::lower_bound(t.begin(), t.end(), x(i, j)) - t.begin());
    }
  });
  return b;
}

// Grows one tree on the rows order[begin, end) (ascending within every node), depth first.
class TreeGrower {
 public:
  TreeGrower(const BinnedRows& rows, const std::vector<double>& g, const std::vector<double>& h,
             const std::vector<char>& use_feature, const BoostingParameters& p)
      : rows_(rows), g_(g), h_(h), use_(use_feature), p_(p) {}

  // Appends the tree's nodes to `nodes` and adds its leaf values to `score` of its rows.
  void grow(std::vector<int>& order, std::vector<TreeNode>& nodes, std::vector<double>& score) {
    order_ = &order;
    nodes_ = &nodes;
    score_ = &score;
    root_ = static_cast<int>(nodes.size());
    std::vector<Bin> hist = histogram(0, static_cast<int>(order.size()));
    node(0, static_cast<int>(order.size()), 0, hist);
  }

 private:
  std::size_t offset(int j) const { return static_cast<std::size_t>(j) * 256; }

  std::vector<Bin> histogram(int begin, int end) const {
    std::vector<Bin> hist(static_cast<std::size_t>(rows_.d) * 256);
    const std::vector<int>& order = *order_;
    parallelFor(rows_.d, p_.threads, [&](int j0, int j1) {
      for (int j = j0; j < j1; ++j) {
        Bin* hj = hist.data() + offset(j);
        const std::uint8_t* bj = rows_.bins.data() + static_cast<std::size_t>(j) * rows_.n;
        for (int k = begin; k < end; ++k) {
          const int i = order[static_cast<std::size_t>(k)];
          Bin& b = hj[bj[i]];
          b.g += g_[static_cast<std::size_t>(i)];
          b.h += h_[static_cast<std::size_t>(i)];
          ++b.n;
        }
      }
    });
    return hist;
  }

  Split bestSplit(const std::vector<Bin>& hist, const Bin& total) const {
    const double lambda = p_.l2;
    const double parent = total.g * total.g / (total.h + lambda);
    std::vector<Split> best(static_cast<std::size_t>(rows_.d));
    parallelFor(rows_.d, p_.threads, [&](int j0, int j1) {
      for (int j = j0; j < j1; ++j) {
        if (!use_[static_cast<std::size_t>(j)]) continue;
        Bin left;
        const Bin* hj = hist.data() + offset(j);
        Split& s = best[static_cast<std::size_t>(j)];
        for (int b = 0; b + 1 < rows_.binCount(j); ++b) {
          left.g += hj[b].g, left.h += hj[b].h, left.n += hj[b].n;
          const Bin right{total.g - left.g, total.h - left.h, total.n - left.n};
          if (left.n < p_.min_leaf || left.h < p_.min_hessian) continue;
          if (right.n < p_.min_leaf || right.h < p_.min_hessian) break;
          const double gain =
              left.g * left.g / (left.h + lambda) + right.g * right.g / (right.h + lambda) - parent;
          if (gain > s.gain) s = {gain, j, b};
        }
      }
    });
    Split out;
    for (const Split& s : best)
      if (s.gain > out.gain + 1e-12) out = s;
    return out;
  }

  static Bin sum(const std::vector<Bin>& hist) {
    Bin t;
    for (int b = 0; b < 256; ++b) t.g += hist[b].g, t.h += hist[b].h, t.n += hist[b].n;
    return t;
  }

  void leaf(int begin, int end, const Bin& total) {
    TreeNode n;
    n.value = -p_.learning_rate * total.g / (total.h + p_.l2);
    nodes_->push_back(n);
    for (int k = begin; k < end; ++k)
      (*score_)[static_cast<std::size_t>((*order_)[static_cast<std::size_t>(k)])] += n.value;
  }

  void node(int begin, int end, int depth, std::vector<Bin>& hist) {
    const Bin total = sum(hist);  // feature 0's bins hold every row of the node
    const Split s = depth < p_.max_depth ? bestSplit(hist, total) : Split{};
    if (s.feature < 0) return leaf(begin, end, total);
    const int me = static_cast<int>(nodes_->size());
    TreeNode n;
    n.feature = s.feature;
    n.threshold = rows_.thresholds[static_cast<std::size_t>(s.feature)][s.bin];
    nodes_->push_back(n);
    const std::uint8_t* bj = rows_.bins.data() + static_cast<std::size_t>(s.feature) * rows_.n;
    const auto mid = std::stable_partition(order_->begin() + begin, order_->begin() + end,
                                           [&](int i) { return bj[i] <= s.bin; });
    const int split = static_cast<int>(mid - order_->begin());
    // The smaller child's histogram is built, the larger one's is the parent's minus it.
    const bool left_smaller = split - begin <= end - split;
    std::vector<Bin> small = left_smaller ? histogram(begin, split) : histogram(split, end);
    for (std::size_t k = 0; k < hist.size(); ++k)
      hist[k].g -= small[k].g, hist[k].h -= small[k].h, hist[k].n -= small[k].n;
    std::vector<Bin>& lh = left_smaller ? small : hist;
    std::vector<Bin>& rh = left_smaller ? hist : small;
    (*nodes_)[static_cast<std::size_t>(me)].left = static_cast<int>(nodes_->size()) - root_;
    node(begin, split, depth + 1, lh);
    (*nodes_)[static_cast<std::size_t>(me)].right = static_cast<int>(nodes_->size()) - root_;
    node(split, end, depth + 1, rh);
  }

  const BinnedRows& rows_;
  const std::vector<double>& g_;
  const std::vector<double>& h_;
  const std::vector<char>& use_;
  const BoostingParameters& p_;
  std::vector<int>* order_ = nullptr;
  std::vector<TreeNode>* nodes_ = nullptr;
  std::vector<double>* score_ = nullptr;
  int root_ = 0;
};

// Seeded draw with probability `fraction` for item i of kind k (0 rows, 1 features) of tree t.
bool drawn(std::uint64_t seed, int t, int k, std::size_t i, double fraction) {
  if (fraction >= 1.0) return true;
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull +
                    static_cast<std::uint64_t>(t) * 0xD1B54A32D192ED03ull +
                    static_cast<std::uint64_t>(k) * 0x8CB92BA72F3D8DD7ull + i;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 < fraction;
}

}  // namespace

void BoostingParameters::validate() const {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("boosting parameters: " + what);
  };
  if (trees < 1) bad("trees must be >= 1");
  if (max_depth < 0 || max_depth > 30) bad("max_depth must be 0..30");
  if (!(learning_rate > 0 && learning_rate <= 1)) bad("learning_rate must be in (0, 1]");
  if (max_bins < 2 || max_bins > 255) bad("max_bins must be 2..255");
  if (min_leaf < 1) bad("min_leaf must be >= 1");
  if (!(min_hessian >= 0 && std::isfinite(min_hessian))) bad("min_hessian must be >= 0");
  if (!(l2 >= 0 && std::isfinite(l2))) bad("l2 must be >= 0");
  if (!(row_fraction > 0 && row_fraction <= 1)) bad("row_fraction must be in (0, 1]");
  if (!(feature_fraction > 0 && feature_fraction <= 1)) bad("feature_fraction must be in (0, 1]");
}

std::vector<double> binThresholds(std::vector<double> column, int max_bins) {
  std::sort(column.begin(), column.end());
  std::vector<double> distinct = column;
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<double> t;
  if (distinct.size() < 2) return t;
  // Cut after distinct value u[i] at the midpoint to the next one.
  auto cut = [&](std::size_t i) {
    const double v = 0.5 * (distinct[i] + distinct[i + 1]);
    if (t.empty() || v > t.back()) t.push_back(v);
  };
  if (distinct.size() <= static_cast<std::size_t>(max_bins)) {
    for (std::size_t i = 0; i + 1 < distinct.size(); ++i) cut(i);
    return t;
  }
  const std::size_t n = column.size();
  for (int k = 1; k < max_bins; ++k) {
    const double q = column[n * static_cast<std::size_t>(k) / static_cast<std::size_t>(max_bins)];
    const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(distinct.begin(), distinct.end(), q) - distinct.begin());
    if (i + 1 < distinct.size()) cut(i);
  }
  return t;
}

std::vector<double> classBalanceWeights(const std::vector<int>& y) {
  const auto positives =
      static_cast<double>(std::count_if(y.begin(), y.end(), [](int v) { return v > 0; }));
  const double n = static_cast<double>(y.size()), negatives = n - positives;
  std::vector<double> w(y.size(), 1.0);
  if (positives == 0 || negatives == 0) return w;
  for (std::size_t i = 0; i < y.size(); ++i) w[i] = n / (2.0 * (y[i] > 0 ? positives : negatives));
  return w;
}

TreeEnsemble trainBoostedTrees(const FeatureMatrix& x, const std::vector<int>& y,
                               const BoostingParameters& params,
                               const std::vector<double>& weights) {
  params.validate();
  const int n = static_cast<int>(x.rows());
  if (n < 1 || x.cols() < 1) throw std::invalid_argument("trainBoostedTrees: no rows");
  if (y.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("trainBoostedTrees: " + std::to_string(y.size()) + " labels for " +
                                std::to_string(n) + " rows");
  if (!weights.empty() && weights.size() != y.size())
    throw std::invalid_argument("trainBoostedTrees: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(n) + " rows");
  double positives = 0.0, total = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] != 1 && y[i] != -1)
      throw std::invalid_argument("trainBoostedTrees: labels must be +1/-1");
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w > 0 && std::isfinite(w)))
      throw std::invalid_argument("trainBoostedTrees: weights must be finite and > 0");
    positives += y[i] > 0 ? w : 0.0;
    total += w;
  }
  if (!x.allFinite()) throw std::invalid_argument("trainBoostedTrees: a feature is not finite");
  BoostingParameters p = params;
  if (p.threads <= 0) p.threads = std::max(1u, std::thread::hardware_concurrency());
  const BinnedRows rows = binRows(x, p.max_bins, p.threads);

  TreeEnsemble m;
  m.features = static_cast<int>(x.cols());
  const double pos = std::clamp(positives / total, 1e-6, 1 - 1e-6);
  m.base = std::log(pos / (1 - pos));
  std::vector<double> score(static_cast<std::size_t>(n), m.base), g(score.size()), h(score.size());
  std::vector<int> order;
  std::vector<char> sampled(score.size()), use_feature(static_cast<std::size_t>(rows.d));
  for (int t = 0; t < p.trees; ++t) {
    order.clear();
    for (std::size_t i = 0; i < score.size(); ++i) {
      const double prob = 1.0 / (1.0 + std::exp(-score[i]));
      const double w = weights.empty() ? 1.0 : weights[i];
      g[i] = w * (prob - (y[i] > 0 ? 1.0 : 0.0));
      h[i] = w * std::max(prob * (1.0 - prob), 1e-16);
      sampled[i] = drawn(p.seed, t, 0, i, p.row_fraction);
      if (sampled[i]) order.push_back(static_cast<int>(i));
    }
    for (std::size_t j = 0; j < use_feature.size(); ++j)
      use_feature[j] = drawn(p.seed, t, 1, j, p.feature_fraction);
    const int root = static_cast<int>(m.nodes.size());
    m.roots.push_back(root);
    if (!order.empty())
      TreeGrower(rows, g, h, use_feature, p).grow(order, m.nodes, score);
    else
      m.nodes.push_back(TreeNode{});
    // The rows the tree was not grown on get its value too.
    for (std::size_t i = 0; i < score.size(); ++i)
      if (!sampled[i]) score[i] += m.treeValue(t, x.row(static_cast<Eigen::Index>(i)).data());
  }
  m.validate();
  return m;
}

}  // namespace training
}  // namespace haf_grasp
