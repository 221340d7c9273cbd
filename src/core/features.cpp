#include "haf_grasp/core/features.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace haf_grasp {
namespace {

constexpr unsigned char kHafCode = static_cast<unsigned char>(Feature::Type::kHaf);
constexpr unsigned char kMaxCode = static_cast<unsigned char>(Feature::Type::kMax);
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kMaxCells = 4096;  // cells one MAX feature may cover

bool overlaps(const Rect& a, const Rect& b) {
  return a.r0 <= b.r1 && b.r0 <= a.r1 && a.c0 <= b.c1 && b.c0 <= a.c1;
}

// evaluateRun's kernel: the features of L neighbouring windows at once, one SIMD lane per
// window, with evaluate()'s operations in evaluate()'s order (this file is compiled with
// -ffp-contract=off, so no FMA changes a value). Writes feature i of window j to tmp[i * L + j].
template <int L>
struct LanesOf;
template <>
struct LanesOf<8> {
  typedef double type __attribute__((vector_size(64)));
};
template <>
struct LanesOf<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <int L>
using Lanes = typename LanesOf<L>::type;

// Each distinct rectangle of the set is summed once per chunk of L windows (into `sums`,
// distinct x L); the features then combine those sums. The raw heights, the MAX cells and the
// centre block of the relative heights share most of their rectangles.
struct RunProgram {
  const int* dr0;  // per distinct rectangle: corner offsets (structure of arrays)
  const int* dc0;
  const int* dr1;
  const int* dc1;
  int distinct;
  const double* weight;       // per region of a feature
  const int* rect;            // per region of a feature: its distinct rectangle
  const int* first;           // per feature, plus end sentinel
  const unsigned char* type;  // per feature: Feature::Type as a number
  int features;
  double* sums;
};

// Sum of region k for the L windows (no vector is passed by value: that would change the ABI).
template <int L>
__attribute__((always_inline)) inline void rectLanes(const RunProgram& p, int k, const double* base,
                                                     std::size_t stride, Lanes<L>& out) {
  Lanes<L> c11, c01, c10, c00;
  std::memcpy(&c11, base + p.dr1[k] * stride + p.dc1[k], sizeof c11);
  std::memcpy(&c01, base + p.dr0[k] * stride + p.dc1[k], sizeof c01);
  std::memcpy(&c10, base + p.dr1[k] * stride + p.dc0[k], sizeof c10);
  std::memcpy(&c00, base + p.dr0[k] * stride + p.dc0[k], sizeof c00);
  out = c11 - c01 - c10 + c00;
}

// Region k of a feature: the sum of its rectangle, computed at the start of the chunk.
template <int L>
__attribute__((always_inline)) inline void regionLanes(const RunProgram& p, int k, Lanes<L>& out) {
  std::memcpy(&out, p.sums + static_cast<std::size_t>(p.rect[k]) * L, sizeof out);
}

template <int L>
__attribute__((always_inline)) inline void runLanes(const RunProgram& p, const double* base,
                                                    std::size_t stride, double* tmp) {
  for (int q = 0; q < p.distinct; ++q) {
    Lanes<L> sum;
    rectLanes<L>(p, q, base, stride, sum);
    std::memcpy(p.sums + static_cast<std::size_t>(q) * L, &sum, sizeof sum);
  }
  for (int i = 0; i < p.features; ++i) {
    const int k0 = p.first[i], k1 = p.first[i + 1];
    Lanes<L> v;
    if (p.type[i] == kHafCode) {
      v = Lanes<L>{} + 0.0;
      for (int k = k0; k < k1; ++k) {
        Lanes<L> s;
        regionLanes<L>(p, k, s);
        v += p.weight[k] * s;
      }
    } else if (p.type[i] == kMaxCode) {
      // One 1 x 1 region per cell, the +1 cells first (compile()); the same comparisons as
      // evaluate(), lane by lane (vector selects).
      const Lanes<L> none = Lanes<L>{} - kInf;
      Lanes<L> plus = none, minus = none;
      int k = k0;
      for (; k < k1 && p.weight[k] > 0.0; ++k) {
        Lanes<L> c;
        regionLanes<L>(p, k, c);
        plus = c > plus ? c : plus;
      }
      for (; k < k1; ++k) {
        Lanes<L> c;
        regionLanes<L>(p, k, c);
        minus = c > minus ? c : minus;
      }
      v = plus - (minus == none ? Lanes<L>{} : minus);
    } else {
      Lanes<L> a, g, b;
      regionLanes<L>(p, k0, a);
      regionLanes<L>(p, k0 + 1, g);
      regionLanes<L>(p, k0 + 2, b);
      const Lanes<L> ga = g - a, gb = g - b;
      // min(g - a, g - b) as std::min picks it, and g > a && g > b <=> that minimum > 0 (a
      // difference of finite doubles is 0 only when they are equal). Plain loops: GCC turns
      // them into masked blends, where vector-extension masks of 64-bit lanes are split into
      // scalar compares.
      double x[L], y[L];
      std::memcpy(x, &ga, sizeof ga);
      std::memcpy(y, &gb, sizeof gb);
      for (int w = 0; w < L; ++w) {
        const double lo = y[w] < x[w] ? y[w] : x[w];
        x[w] = lo > 0.0 ? lo : -1.0;
      }
      std::memcpy(&v, x, sizeof v);
    }
    std::memcpy(tmp + static_cast<std::size_t>(i) * L, &v, sizeof v);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx512f"))) void runLanes8(const RunProgram& p, const double* base,
                                                  std::size_t stride, double* tmp) {
  runLanes<8>(p, base, stride, tmp);
}
__attribute__((target("avx2"))) void runLanes4(const RunProgram& p, const double* base,
                                               std::size_t stride, double* tmp) {
  runLanes<4>(p, base, stride, tmp);
}
int simdLanes() {
  static const int lanes = __builtin_cpu_supports("avx512f") ? 8
                           : __builtin_cpu_supports("avx2")  ? 4
                                                             : 1;
  return lanes;
}
#else
void runLanes8(const RunProgram&, const double*, std::size_t, double*) {}
void runLanes4(const RunProgram&, const double*, std::size_t, double*) {}
int simdLanes() { return 1; }
#endif

std::string rectText(const Rect& r) {
  std::ostringstream s;
  s << r.r0 << ' ' << r.c0 << ' ' << r.r1 << ' ' << r.c1;
  return s.str();
}

}  // namespace

void Feature::validate(int window) const {
  for (const Rect& r : regions) {
    if (r.r0 < 0 || r.c0 < 0 || r.r1 >= window || r.c1 >= window || r.r0 > r.r1 || r.c0 > r.c1) {
      throw std::invalid_argument("region " + rectText(r) + " is empty or outside the " +
                                  std::to_string(window) + "x" + std::to_string(window) +
                                  " window");
    }
  }
  if (type == Type::kMax) {
    if (regions.empty() || regions.size() > 4)
      throw std::invalid_argument("a MAX needs 1 to 4 regions, got " +
                                  std::to_string(regions.size()));
    if (weights.size() != regions.size())
      throw std::invalid_argument("a MAX needs one weight per region");
    bool plus = false;
    for (double w : weights) {
      if (w != 1.0 && w != -1.0) throw std::invalid_argument("MAX weights must be +1 or -1");
      plus = plus || w > 0.0;
    }
    if (!plus) throw std::invalid_argument("a MAX needs a region weighted +1");
    // It is evaluated cell by cell: a bound on its cost (and on what a feature file can make
    // the detector allocate), far above the window-shape features' 40.
    long cells = 0;
    for (const Rect& r : regions) cells += r.cells();
    if (cells > kMaxCells)
      throw std::invalid_argument("a MAX may cover at most " + std::to_string(kMaxCells) +
                                  " cells, got " + std::to_string(cells));
  } else if (type == Type::kHaf) {
    if (regions.size() < 2 || regions.size() > 4)
      throw std::invalid_argument("a HAF needs 2 to 4 regions, got " +
                                  std::to_string(regions.size()));
    if (weights.size() != regions.size())
      throw std::invalid_argument("a HAF needs one weight per region");
    for (double w : weights)
      if (!std::isfinite(w)) throw std::invalid_argument("HAF weight is not finite");
  } else {
    if (regions.size() != 3)
      throw std::invalid_argument("a SHAF needs exactly 3 regions, got " +
                                  std::to_string(regions.size()));
    if (!weights.empty()) throw std::invalid_argument("a SHAF has no weights");
    if (regions[0].cells() != regions[1].cells() || regions[1].cells() != regions[2].cells())
      throw std::invalid_argument("SHAF regions must have equal size");
    if (overlaps(regions[0], regions[1]) || overlaps(regions[1], regions[2]) ||
        overlaps(regions[0], regions[2]))
      throw std::invalid_argument("SHAF regions must be disjoint");
  }
}

FeatureSet::FeatureSet(int window, std::vector<Feature> features)
    : window_(window), features_(std::move(features)) {
  if (window_ < 2) throw std::invalid_argument("feature window must be >= 2 cells");
  for (std::size_t i = 0; i < features_.size(); ++i) {
    try {
      features_[i].validate(window_);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("feature " + std::to_string(i + 1) + ": " + e.what());
    }
  }
  compile();
}

void FeatureSet::compile() {
  regions_.clear();
  first_region_.clear();
  type_.clear();
  for (const Feature& f : features_) {
    first_region_.push_back(static_cast<int>(regions_.size()));
    type_.push_back(static_cast<unsigned char>(f.type));
    for (std::size_t k = 0; k < f.regions.size(); ++k) {
      const Rect& r = f.regions[k];
      const double w = f.type == Feature::Type::kShaf ? 1.0 : f.weights[k];
      if (f.type != Feature::Type::kMax) regions_.push_back({r.r0, r.c0, r.r1 + 1, r.c1 + 1, w});
    }
    if (f.type != Feature::Type::kMax) continue;
    // A MAX: one 1 x 1 region per cell, those of the +1 regions first (evaluateRun relies on it).
    for (const double sign : {1.0, -1.0})
      for (std::size_t k = 0; k < f.regions.size(); ++k) {
        const Rect& r = f.regions[k];
        if (f.weights[k] != sign) continue;
        for (int row = r.r0; row <= r.r1; ++row)
          for (int col = r.c0; col <= r.c1; ++col)
            regions_.push_back({row, col, row + 1, col + 1, sign});
      }
  }
  first_region_.push_back(static_cast<int>(regions_.size()));
  // The distinct rectangles, in order of first use, as evaluateRun's structure of arrays.
  const std::size_t nr = regions_.size();
  std::map<std::array<int, 4>, int> index;
  std::vector<std::array<int, 4>> distinct;
  region_weight_.resize(nr);
  region_rect_.resize(nr);
  for (std::size_t k = 0; k < nr; ++k) {
    const CompiledRegion& g = regions_[k];
    const std::array<int, 4> key{g.dr0, g.dc0, g.dr1, g.dc1};
    const auto it = index.emplace(key, static_cast<int>(distinct.size())).first;
    if (it->second == static_cast<int>(distinct.size())) distinct.push_back(key);
    region_weight_[k] = g.weight;
    region_rect_[k] = it->second;
  }
  const std::size_t nd = distinct.size();
  region_soa_.resize(4 * nd);
  for (std::size_t q = 0; q < nd; ++q)
    for (std::size_t j = 0; j < 4; ++j) region_soa_[j * nd + q] = distinct[q][j];
}

FeatureSet FeatureSet::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open feature file");
  return parse(in, path);
}

FeatureSet FeatureSet::parse(std::istream& in, const std::string& source) {
  std::string line;
  int line_no = 0;
  int window = -1;
  bool have_magic = false;
  std::vector<Feature> features;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(source + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (!have_magic) {
      int version = 0;
      if (key != "haf_grasp_features" || !(ls >> version) || version != 1)
        fail("not a haf_grasp feature file (expected 'haf_grasp_features 1')");
      have_magic = true;
      continue;
    }
    if (key == "window") {
      if (!(ls >> window) || window < 2 || window > 256) fail("bad window size");
      continue;
    }
    if (window < 0) fail("'window N' must come before the first feature");
    Feature f;
    if (key == "haf" || key == "max") {
      f.type = key == "haf" ? Feature::Type::kHaf : Feature::Type::kMax;
      double w;
      Rect r;
      while (ls >> w) {
        if (!(ls >> r.r0 >> r.c0 >> r.r1 >> r.c1))
          fail(key == "haf" ? "HAF region needs 'weight r0 c0 r1 c1'"
                            : "MAX region needs 'weight r0 c0 r1 c1'");
        f.weights.push_back(w);
        f.regions.push_back(r);
      }
    } else if (key == "shaf") {
      f.type = Feature::Type::kShaf;
      Rect r;
      while (ls >> r.r0) {
        if (!(ls >> r.c0 >> r.r1 >> r.c1)) fail("SHAF region needs 'r0 c0 r1 c1'");
        f.regions.push_back(r);
      }
    } else {
      fail("unknown keyword '" + key + "'");
    }
    if (!ls.eof()) fail("unparseable value");
    try {
      f.validate(window);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    features.push_back(std::move(f));
  }
  if (!have_magic) fail("empty feature file");
  if (features.empty()) fail("no features");
  return FeatureSet(window, std::move(features));
}

void FeatureSet::write(std::ostream& out) const {
  out << "haf_grasp_features 1\n"
      << "# haf  w r0 c0 r1 c1  w r0 c0 r1 c1 ...   (2-4 regions, value = sum_i w_i * sum(H in "
         "R_i))\n"
      << "# shaf r0 c0 r1 c1 (side a)  r0 c0 r1 c1 (centre)  r0 c0 r1 c1 (side b)\n"
      << "# max  +-1 r0 c0 r1 c1 ...  (1-4 regions, value = highest cell of the +1 regions - "
         "highest cell of the -1 regions)\n"
      << "# rectangles are inclusive window cells; rows along +y, cols along +x (closing axis)\n"
      << "window " << window_ << "\n";
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (const Feature& f : features_) {
    out << (f.type == Feature::Type::kHaf ? "haf" : f.type == Feature::Type::kMax ? "max" : "shaf");
    for (std::size_t k = 0; k < f.regions.size(); ++k) {
      out << "  ";
      if (f.type != Feature::Type::kShaf) out << f.weights[k] << ' ';
      out << rectText(f.regions[k]);
    }
    out << '\n';
  }
}

void FeatureSet::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write feature file");
  write(out);
  if (!out) throw std::runtime_error(path + ": write failed");
}

void FeatureSet::evaluate(const AccumulatedGrid& ah, int row0, int col0, double* out) const {
  const std::size_t stride = ah.stride();
  const double* base = ah.data() + static_cast<std::size_t>(row0) * stride + col0;
  // Region k's sum: the same four-corner expression as rectLanes.
  auto sum = [&](int k) {
    const CompiledRegion& g = regions_[static_cast<std::size_t>(k)];
    return base[g.dr1 * stride + g.dc1] - base[g.dr0 * stride + g.dc1] -
           base[g.dr1 * stride + g.dc0] + base[g.dr0 * stride + g.dc0];
  };
  const int n = size();
  for (int i = 0; i < n; ++i) {
    const int k0 = first_region_[static_cast<std::size_t>(i)];
    const int k1 = first_region_[static_cast<std::size_t>(i) + 1];
    const Feature::Type type = features_[static_cast<std::size_t>(i)].type;
    if (type == Feature::Type::kHaf) {
      double v = 0.0;
      for (int k = k0; k < k1; ++k) v += regions_[static_cast<std::size_t>(k)].weight * sum(k);
      out[i] = v;
    } else if (type == Feature::Type::kMax) {
      double hi[2] = {-kInf, -kInf};
      for (int k = k0; k < k1; ++k) {
        const double s = sum(k);
        double& h = hi[regions_[static_cast<std::size_t>(k)].weight > 0.0 ? 0 : 1];
        h = s > h ? s : h;
      }
      out[i] = hi[0] - (hi[1] == -kInf ? 0.0 : hi[1]);
    } else {
      out[i] = shafValue(sum(k0), sum(k0 + 1), sum(k0 + 2));
    }
  }
}

void FeatureSet::evaluateRun(const AccumulatedGrid& ah, int row0, int col0, int count, double* out,
                             int max_lanes) const {
  const int lanes = std::min(simdLanes(), max_lanes >= 8 ? 8 : max_lanes >= 4 ? 4 : 1);
  const int d = size();
  // Window columns that fit in the grid: a chunk of `lanes` windows may start at most here.
  const int last_start = ah.cols() - window_ - lanes + 1;
  int j = 0;
  if (lanes > 1 && last_start >= 0) {
    thread_local std::vector<double> tmp;
    tmp.resize(static_cast<std::size_t>(d) * 8);
    const std::size_t nr = region_soa_.size() / 4;  // distinct rectangles
    const int* soa = region_soa_.data();
    thread_local std::vector<double> sums;
    sums.resize(nr * 8);
    const RunProgram p{soa,
                       soa + nr,
                       soa + 2 * nr,
                       soa + 3 * nr,
                       static_cast<int>(nr),
                       region_weight_.data(),
                       region_rect_.data(),
                       first_region_.data(),
                       type_.data(),
                       d,
                       sums.data()};
    const std::size_t stride = ah.stride();
    for (; j < count; j += lanes) {
      // A short last chunk is computed as a whole one that starts earlier (or reaches past
      // the run) inside the grid; only its windows of the run are kept.
      const int start = std::min(col0 + j, last_start);
      const double* base = ah.data() + static_cast<std::size_t>(row0) * stride + start;
      if (lanes == 8)
        runLanes8(p, base, stride, tmp.data());
      else
        runLanes4(p, base, stride, tmp.data());
      const int skip = col0 + j - start, keep = std::min(lanes, count - j);
      for (int w = 0; w < keep; ++w) {
        double* o = out + static_cast<std::size_t>(j + w) * d;
        for (int i = 0; i < d; ++i) o[i] = tmp[static_cast<std::size_t>(i) * lanes + skip + w];
      }
    }
  }
  for (; j < count; ++j) evaluate(ah, row0, col0 + j, out + static_cast<std::size_t>(j) * d);
}

void FeatureSet::evaluateBatch(const AccumulatedGrid& ah, const std::vector<int>& rows0,
                               const std::vector<int>& cols0, Eigen::Ref<FeatureMatrix> out) const {
  if (rows0.size() != cols0.size() || out.rows() != static_cast<Eigen::Index>(rows0.size()) ||
      out.cols() != size())
    throw std::invalid_argument("FeatureSet::evaluateBatch: shape mismatch");
  for (std::size_t i = 0; i < rows0.size(); ++i) {
    if (rows0[i] < 0 || cols0[i] < 0 || rows0[i] + window_ > ah.rows() ||
        cols0[i] + window_ > ah.cols())
      throw std::out_of_range("FeatureSet::evaluateBatch: window outside the grid");
    evaluate(ah, rows0[i], cols0[i], out.row(static_cast<Eigen::Index>(i)).data());
  }
}

}  // namespace haf_grasp
