#include "haf_grasp/training/feature_selection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>

namespace haf_grasp {
namespace training {
namespace {

using Key = std::vector<long>;

Key keyOf(const Feature& f) {
  Key k{f.type == Feature::Type::kHaf ? 0L : 1L};
  for (std::size_t i = 0; i < f.regions.size(); ++i) {
    const Rect& r = f.regions[i];
    k.insert(k.end(), {r.r0, r.c0, r.r1, r.c1});
    if (!f.weights.empty()) k.push_back(std::lround(f.weights[i] * 1000.0));
  }
  return k;
}

}  // namespace

std::vector<Feature> generateCandidates(const CandidateParameters& params, std::uint64_t seed) {
  const int w = params.window;
  if (w < 6) throw std::invalid_argument("generateCandidates: window must be >= 6 cells");
  std::mt19937_64 rng(seed);
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto coin = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
  std::set<Key> seen;
  std::vector<Feature> out;
  const int n_shaf = static_cast<int>(params.count * params.shaf_fraction);
  const int c = w / 2;  // window centre is the corner between cells c-1 and c

  // A rectangle symmetric about the window centre (grasps are symmetric in the gripper).
  auto centred = [&](int half_rows, int half_cols) {
    return Rect{c - half_rows, c - half_cols, c + half_rows - 1, c + half_cols - 1};
  };
  auto randomRect = [&]() {
    const int r0 = uni(0, w - 1), r1 = uni(r0, w - 1), c0 = uni(0, w - 1), c1 = uni(c0, w - 1);
    return Rect{r0, c0, r1, c1};
  };
  auto push = [&](Feature f) {
    try {
      f.validate(w);
    } catch (const std::invalid_argument&) {
      return false;
    }
    if (!seen.insert(keyOf(f)).second) return false;
    out.push_back(std::move(f));
    return true;
  };

  // SHAF: side a | gap | centre | gap | side b along the closing axis (columns), three equal
  // disjoint regions; rows roughly centred. There are only a few thousand distinct ones, so
  // the loop gives up after a bounded number of repeats.
  int guard = 0;
  while (static_cast<int>(out.size()) < n_shaf && ++guard < 50 * std::max(1, n_shaf)) {
    const int cw = uni(1, c), gap = uni(0, 3), hr = uni(1, c);
    const int rs = coin(0.4) ? uni(-2, 2) : 0;
    const int r0 = std::max(0, c - hr + rs), r1 = std::min(w - 1, c + hr - 1 + rs);
    const int shift = coin(0.3) ? uni(-2, 2) : 0;
    const int cc0 = c - (cw + 1) / 2 + shift, cc1 = cc0 + cw - 1;
    Feature f;
    f.type = Feature::Type::kShaf;
    f.regions = {Rect{r0, cc0 - gap - cw, r1, cc0 - gap - 1}, Rect{r0, cc0, r1, cc1},
                 Rect{r0, cc1 + gap + 1, r1, cc1 + gap + cw}};
    push(f);
  }
  guard = 0;
  while (static_cast<int>(out.size()) < params.count && ++guard < 200 * params.count) {
    Feature f;
    f.type = Feature::Type::kHaf;
    const double kind = std::uniform_real_distribution<double>(0, 1)(rng);
    if (kind < 0.45) {
      // Two nested regions; zero when both have the same mean height, times an emphasis.
      const Rect outer = coin(0.6) ? centred(uni(2, c), uni(2, c)) : randomRect();
      Rect inner = coin(0.6) ? centred(uni(1, c), uni(1, c)) : randomRect();
      inner.r0 = std::max(inner.r0, outer.r0);
      inner.c0 = std::max(inner.c0, outer.c0);
      inner.r1 = std::min(inner.r1, outer.r1);
      inner.c1 = std::min(inner.c1, outer.c1);
      if (inner.r0 > inner.r1 || inner.c0 > inner.c1 || inner == outer) continue;
      static const double emphasis[] = {1.0, 1.0, 0.5, 1.5, 2.0, 3.0};
      const double e = emphasis[uni(0, 5)];
      f.regions = {inner, outer};
      f.weights = {coin(0.8) ? 1.0 : -1.0, 0.0};
      f.weights[1] = -f.weights[0] * e * inner.cells() / static_cast<double>(outer.cells());
    } else if (kind < 0.8) {
      // Three regions: a centre band against the two finger bands (closing axis = columns).
      const int hr = uni(1, c), cw = uni(1, c - 1), fw = uni(1, 3);
      const int off = uni(cw, c - fw + 1 > cw ? c - fw + 1 : cw);
      const Rect mid{c - hr, c - cw, c + hr - 1, c + cw - 1};
      const Rect left{c - hr, c - off - fw, c + hr - 1, c - off - 1};
      const Rect right{c - hr, c + off, c + hr - 1, c + off + fw - 1};
      f.regions = {mid, left, right};
      const double k = mid.cells() / (2.0 * left.cells());
      const double e = coin(0.5) ? 1.0 : std::uniform_real_distribution<double>(0.5, 3.0)(rng);
      f.weights = {1.0, -e * k, -e * k};
    } else {
      // Four regions: centre, two finger bands and the whole window (context).
      const int hr = uni(1, c), cw = uni(1, c - 2), fw = uni(1, 2);
      const int off = uni(cw, c - fw);
      const Rect mid{c - hr, c - cw, c + hr - 1, c + cw - 1};
      const Rect left{c - hr, c - off - fw, c + hr - 1, c - off - 1};
      const Rect right{c - hr, c + off, c + hr - 1, c + off + fw - 1};
      const Rect all = centred(c, c);
      f.regions = {mid, left, right, all};
      const double k = mid.cells() / (2.0 * left.cells());
      const double ctx =
          std::uniform_real_distribution<double>(-0.5, 0.5)(rng) * mid.cells() / all.cells();
      f.weights = {1.0, -k, -k, ctx};
    }
    push(f);
  }
  return out;
}

std::vector<double> fScores(const FeatureMatrix& x, const std::vector<int>& y) {
  if (static_cast<Eigen::Index>(y.size()) != x.rows())
    throw std::invalid_argument("fScores: label count != rows");
  const Eigen::Index d = x.cols();
  Eigen::VectorXd sum_p = Eigen::VectorXd::Zero(d), sum_n = Eigen::VectorXd::Zero(d);
  double np = 0, nn = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (y[static_cast<std::size_t>(i)] > 0) {
      sum_p += x.row(i).transpose();
      ++np;
    } else {
      sum_n += x.row(i).transpose();
      ++nn;
    }
  }
  if (np < 2 || nn < 2) throw std::invalid_argument("fScores: need >= 2 examples per class");
  const Eigen::VectorXd mean = (sum_p + sum_n) / (np + nn);
  const Eigen::VectorXd mp = sum_p / np, mn = sum_n / nn;
  Eigen::VectorXd var_p = Eigen::VectorXd::Zero(d), var_n = Eigen::VectorXd::Zero(d);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (y[static_cast<std::size_t>(i)] > 0)
      var_p += (x.row(i).transpose() - mp).array().square().matrix();
    else
      var_n += (x.row(i).transpose() - mn).array().square().matrix();
  }
  std::vector<double> f(static_cast<std::size_t>(d));
  for (Eigen::Index j = 0; j < d; ++j) {
    const double num =
        (mp[j] - mean[j]) * (mp[j] - mean[j]) + (mn[j] - mean[j]) * (mn[j] - mean[j]);
    const double den = var_p[j] / (np - 1) + var_n[j] / (nn - 1);
    f[static_cast<std::size_t>(j)] = den > 0 ? num / den : (num > 0 ? 1e12 : 0.0);
  }
  return f;
}

FeatureSet rawHeightFeatures(int window) {
  std::vector<Feature> out;
  for (int r = 0; r < window; ++r)
    for (int c = 0; c < window; ++c) {
      Feature f;
      f.type = Feature::Type::kHaf;
      f.regions = {Rect{r, c, r, c}, Rect{r, c, r, c}};
      f.weights = {1.0, 0.0};
      out.push_back(f);
    }
  return FeatureSet(window, std::move(out));
}

namespace {

Feature maxFeature(std::vector<Rect> regions, std::vector<double> weights) {
  return Feature{Feature::Type::kMax, std::move(regions), std::move(weights)};
}

}  // namespace

FeatureSet windowShapeFeatures(int window) {
  if (window < 8)
    throw std::invalid_argument("windowShapeFeatures: the window must be >= 8 cells, got " +
                                std::to_string(window));
  const int w = window, m = window / 2, last = window - 1;
  std::vector<Feature> out;
  for (int c = 0; c < w; ++c)
    for (const int half : {0, 1, 2})
      out.push_back(maxFeature({Rect{m - 1 - half, c, m + half, c}}, {1.0}));
  for (int c = 0; c < w; ++c) out.push_back(maxFeature({Rect{0, c, last, c}}, {1.0}));
  for (int r = 0; r < w; ++r) {
    out.push_back(maxFeature({Rect{r, 3, r, w - 4}}, {1.0}));
    out.push_back(maxFeature({Rect{r, 0, r, last}}, {1.0}));
  }
  const Rect left{m - 2, 1, m + 1, 3}, right{m - 2, w - 4, m + 1, w - 2};
  const Rect centre{m - 1, m - 2, m, m + 1}, band{m - 1, 3, m, w - 4};
  for (const Rect& r : {left, right, centre, band}) out.push_back(maxFeature({r}, {1.0}));
  out.push_back(maxFeature({left, right}, {1.0, 1.0}));
  out.push_back(maxFeature({centre, left, right}, {1.0, -1.0, -1.0}));
  out.push_back(maxFeature({band, left, right}, {1.0, -1.0, -1.0}));
  out.push_back(maxFeature({centre, left}, {1.0, -1.0}));
  out.push_back(maxFeature({centre, right}, {1.0, -1.0}));
  for (int r = 0; r < w; ++r)
    for (int c = 0; c < w; ++c) {
      Feature f;
      f.type = Feature::Type::kHaf;
      f.regions = {Rect{r, c, r, c}, Rect{m - 1, m - 1, m, m}};
      f.weights = {1.0, -0.25};
      out.push_back(f);
    }
  return FeatureSet(window, std::move(out));
}

std::vector<int> decorrelatedOrder(const FeatureMatrix& values, int k, double max_correlation) {
  const Eigen::Index n = values.rows(), m = values.cols();
  if (n < 2) throw std::invalid_argument("decorrelatedOrder: need >= 2 rows");
  // Standardised columns: correlation = dot / n.
  Eigen::MatrixXd z = values;
  for (Eigen::Index j = 0; j < m; ++j) {
    const double mean = z.col(j).mean();
    z.col(j).array() -= mean;
    const double sd = std::sqrt(z.col(j).squaredNorm() / static_cast<double>(n));
    if (sd > 0) z.col(j) /= sd;
  }
  std::vector<int> kept;
  for (Eigen::Index j = 0; j < m && static_cast<int>(kept.size()) < k; ++j) {
    if (z.col(j).squaredNorm() == 0.0) continue;  // constant on these rows: no information
    bool redundant = false;
    for (int i : kept)
      if (std::abs(z.col(i).dot(z.col(j))) / static_cast<double>(n) > max_correlation) {
        redundant = true;
        break;
      }
    if (!redundant) kept.push_back(static_cast<int>(j));
  }
  return kept;
}

std::vector<int> topK(const std::vector<double>& scores, int k) {
  std::vector<int> idx(scores.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return scores[static_cast<std::size_t>(a)] > scores[static_cast<std::size_t>(b)];
  });
  if (static_cast<int>(idx.size()) > k) idx.resize(static_cast<std::size_t>(k));
  return idx;
}

}  // namespace training
}  // namespace haf_grasp
