#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/core/types.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace haf_grasp {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::vector<double> evenRolls(int count, double span) {
  std::vector<double> r;
  for (int i = 0; i < count; ++i) r.push_back(span * i / count);
  return r;
}

// One picked cell: its eq. 5 value and weighted margin.
struct Pick {
  Cell cell;
  float value = 0, weighted_margin = 0;
};

// The classifier's values of one hypothesis's windows, on the grid of window-centre corners
// ((rows + 1) x (cols + 1)): the decision value, the indicator (value > 0) and the margin
// (max(value, 0)) of eq. 5.
class WindowScores {
 public:
  WindowScores(const WindowGrid& grid, int window, IndicatorGrid* decision)
      : grid_(grid), half_(window / 2), decision_(*decision) {
    decision_.setConstant(grid.rows() + 1, grid.cols() + 1,
                          std::numeric_limits<float>::quiet_NaN());
    indicator_ = IndicatorGrid::Zero(grid.rows() + 1, grid.cols() + 1);
    margin_ = IndicatorGrid::Zero(grid.rows() + 1, grid.cols() + 1);
  }

  /// Features of every window and the classifier's (possibly provisional) values, a chunk of
  /// windows at a time, so that the classifier reads the chunk's features from the cache the
  /// features were just written to (a hypothesis's rows are megabytes; per chunk the values
  /// are the same).
  void classify(const FeatureSet& features, const Classifier& classifier,
                std::map<std::string, double>* cpu_ms) {
    const std::size_t n = grid_.windows.size();
    // Per-thread feature buffer, grown once and reused by every hypothesis. It keeps every
    // row when settleAround() may ask for provisional ones later, else one chunk.
    thread_local std::vector<double> buffer;
    thread_local Eigen::VectorXd chunk_values;
    thread_local std::vector<Eigen::Index> chunk_provisional;
    const std::size_t d = static_cast<std::size_t>(features.size());
    const std::size_t chunk = std::max<std::size_t>(16, kChunkBytes / (d * sizeof(double)));
    const bool keep_rows = classifier.mayBeProvisional();
    const std::size_t kept = keep_rows ? n : std::min(n, chunk);
    if (buffer.size() < kept * d) buffer.resize(kept * d);
    rows_ = buffer.data();
    cols_ = features.size();
    if (n == 0) return;
    dec_.resize(static_cast<Eigen::Index>(n));
    std::vector<Eigen::Index> provisional;
    double features_ms = 0, classify_ms = 0;
    for (std::size_t c0 = 0; c0 < n; c0 += chunk) {
      const std::size_t c1 = std::min(n, c0 + chunk);
      double* at = keep_rows ? rows_ + c0 * d : rows_;
      auto t0 = Clock::now();
      evaluateWindows(features, c0, c1, d, at);
      if (cpu_ms) features_ms += msSince(t0);
      t0 = Clock::now();
      const Eigen::Map<const FeatureMatrix> rows(at, static_cast<Eigen::Index>(c1 - c0), cols_);
      classifier.decideProvisional(rows, chunk_values, &chunk_provisional);
      dec_.segment(static_cast<Eigen::Index>(c0), static_cast<Eigen::Index>(c1 - c0)) =
          chunk_values;
      if (!keep_rows && !chunk_provisional.empty())
        throw std::logic_error(
            "GraspDetector: the classifier left rows provisional but says it never does "
            "(Classifier::mayBeProvisional)");
      for (Eigen::Index i : chunk_provisional)
        provisional.push_back(static_cast<Eigen::Index>(c0) + i);
      if (cpu_ms) classify_ms += msSince(t0);
    }
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) set(static_cast<Eigen::Index>(i));
    if (!provisional.empty()) {
      known_.assign(n, 1);
      for (Eigen::Index i : provisional) known_[static_cast<std::size_t>(i)] = 0;
      window_at_.assign(static_cast<std::size_t>(grid_.rows() + 1) * (grid_.cols() + 1), -1);
      for (std::size_t i = 0; i < n; ++i)
        window_at_[corner(static_cast<Eigen::Index>(i))] = static_cast<int>(i);
    }
    if (cpu_ms) {
      (*cpu_ms)["features"] += features_ms;
      (*cpu_ms)["classify"] += classify_ms + msSince(t0);
    }
  }

  /// Final values for the provisional windows in the kernel neighbourhood of each pick.
  /// @return false when there was none (the picks stand).
  bool settleAround(const std::vector<Pick>& picks, const WeightingKernel& kernel,
                    const Classifier& classifier) {
    if (known_.empty()) return false;
    std::vector<Eigen::Index> unknown;
    const int kr = static_cast<int>(kernel.weights.rows()) / 2,
              kc = static_cast<int>(kernel.weights.cols()) / 2;
    for (const Pick& pk : picks)
      for (int dr = -kr; dr <= kr; ++dr)
        for (int dc = -kc; dc <= kc; ++dc) {
          const int r = pk.cell.row + dr, c = pk.cell.col + dc;
          if (r < 0 || c < 0 || r > grid_.rows() || c > grid_.cols()) continue;
          const int i = window_at_[static_cast<std::size_t>(r) * (grid_.cols() + 1) + c];
          if (i < 0 || known_[static_cast<std::size_t>(i)]) continue;
          known_[static_cast<std::size_t>(i)] = 1;  // listed once
          unknown.push_back(i);
        }
    if (unknown.empty()) return false;
    classifier.decideListed(x(), unknown, dec_);
    for (Eigen::Index i : unknown) set(i);
    return true;
  }

  const IndicatorGrid& indicator() const { return indicator_; }
  const IndicatorGrid& margin() const { return margin_; }

 private:
  Eigen::Map<const FeatureMatrix> x() const {
    return Eigen::Map<const FeatureMatrix>(rows_, static_cast<Eigen::Index>(grid_.windows.size()),
                                           cols_);
  }
  std::size_t corner(Eigen::Index i) const {
    const Window& w = grid_.windows[static_cast<std::size_t>(i)];
    return static_cast<std::size_t>(w.row0 + half_) * (grid_.cols() + 1) + w.col0 + half_;
  }
  void set(Eigen::Index i) {
    const double value = dec_[i];
    const int r = grid_.windows[static_cast<std::size_t>(i)].row0 + half_;
    const int c = grid_.windows[static_cast<std::size_t>(i)].col0 + half_;
    decision_(r, c) = static_cast<float>(value);
    indicator_(r, c) = value > 0.0 ? 1.0f : 0.0f;
    margin_(r, c) = value > 0.0 ? static_cast<float>(value) : 0.0f;
  }

  /// Features of windows [c0, c1) into the rows from @p out on: runs of neighbouring windows
  /// of one grid row (the grid lists them row by row) in SIMD lanes.
  void evaluateWindows(const FeatureSet& features, std::size_t c0, std::size_t c1, std::size_t d,
                       double* out) const {
    for (std::size_t i = c0; i < c1;) {
      const Window& w0 = grid_.windows[i];
      std::size_t j = i + 1;
      while (j < c1 && grid_.windows[j].row0 == w0.row0 &&
             grid_.windows[j].col0 == w0.col0 + static_cast<int>(j - i))
        ++j;
      features.evaluateRun(grid_.accumulated, w0.row0, w0.col0, static_cast<int>(j - i),
                           out + (i - c0) * d);
      i = j;
    }
  }

  /// [bytes] of feature rows per classified chunk: well inside a 1 MB L2 cache.
  static constexpr std::size_t kChunkBytes = 256 * 1024;

  const WindowGrid& grid_;
  const int half_;
  IndicatorGrid& decision_;
  IndicatorGrid indicator_, margin_;
  double* rows_ = nullptr;  // the per-thread feature buffer (windows x cols_, or one chunk)
  Eigen::Index cols_ = 0;
  Eigen::VectorXd dec_;
  std::vector<unsigned char> known_;  // per window: final value (empty: all final)
  std::vector<int> window_at_;        // corner cell -> window index (when some are provisional)
};

struct PickParameters {
  int count = 3;              // picks per grid
  double radius_cells = 3.0;  // suppression radius [cells along y]
  double scale_x = 1.0;       // grid x cells per y cell
};

// Eq. 5 (weighted indicators into `evaluation`, weighted margins), then up to pp.count best cells,
// each suppressing the cells within its radius for the next.
std::vector<Pick> weightAndPick(const IndicatorGrid& indicator, const IndicatorGrid& margin,
                                const WeightingKernel& kernel, const PickParameters& pp,
                                IndicatorGrid* evaluation) {
  IndicatorGrid weighted_margin;
  weightIndicators(indicator, kernel, *evaluation);
  weightValues(indicator, margin, kernel, weighted_margin);
  const int rows = static_cast<int>(indicator.rows()) - 1,
            cols = static_cast<int>(indicator.cols()) - 1;
  std::vector<unsigned char> mask(static_cast<std::size_t>(rows + 1) * (cols + 1), 1);
  std::vector<Pick> picks;
  const double sx = pp.scale_x, rad = pp.radius_cells;
  for (int k = 0; k < pp.count; ++k) {
    const Cell best = pickBestCell(*evaluation, &mask);
    if (!best.valid()) break;
    picks.push_back({best, (*evaluation)(best.row, best.col), weighted_margin(best.row, best.col)});
    const int rr = static_cast<int>(std::ceil(rad));
    const int rc = static_cast<int>(std::ceil(rad * sx));
    for (int dr = -rr; dr <= rr; ++dr)
      for (int dc = -rc; dc <= rc; ++dc) {
        const int r = best.row + dr, c = best.col + dc;
        if (r < 0 || c < 0 || r > rows || c > cols) continue;
        const double dx = dc / sx, dy = dr;
        if (dx * dx + dy * dy <= rad * rad || (dr == 0 && dc == 0))
          mask[static_cast<std::size_t>(r) * (cols + 1) + c] = 0;
      }
  }
  return picks;
}

// The grasp of one pick of hypothesis `h` on `grid` (table frame).
Grasp graspAt(const WindowGrid& grid, const Hypothesis& h, const Pick& pk, float kernel_total,
              double max_opening_width) {
  const Eigen::Matrix3d rot = grid.table_from_grasp.linear();
  const Eigen::Vector3d approach = rot * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d closing = rot * Eigen::Vector3d(1, 0, 0);
  const double opening = h.width_fraction * max_opening_width;
  Grasp g;
  // Integer part: eq. 5. Fraction (tie-break among equal eq. 5 values, e.g. across rolls):
  // first the length of the run of maxima (the paper's robustness criterion), then the
  // weighted SVM margin; t/(1+t) keeps it in [0.5, 1).
  const double m = pk.weighted_margin / kernel_total;
  const double t = pk.cell.run + m / (1.0 + m);
  g.score = pk.value + t / (1.0 + t);
  grid.cornerCenter(pk.cell.row, pk.cell.col, g.center);
  g.approach = approach;
  g.closing = closing;
  g.roll = h.roll;
  g.tilt = h.tilt;
  g.width_fraction = h.width_fraction;
  g.opening_width = opening;
  g.finger_points = {g.center - 0.5 * opening * closing, g.center + 0.5 * opening * closing};
  return g;
}

}  // namespace

const char* toString(DetectionStatus s) {
  switch (s) {
    case DetectionStatus::kOk:
      return "ok";
    case DetectionStatus::kNoGrasp:
      return "no_grasp";
    case DetectionStatus::kTimeout:
      return "timeout";
    case DetectionStatus::kCancelled:
      return "cancelled";
    case DetectionStatus::kThresholdReached:
      return "threshold_reached";
  }
  return "unknown";
}

ApproachAngles approachAngles(const Vec3& approach) {
  if (!approach.allFinite()) throw std::invalid_argument("approach_vector is not finite");
  if (!(approach.norm() > 1e-9)) throw std::invalid_argument("approach_vector is zero");
  const Vec3 u = approach.normalized();
  ApproachAngles a;
  a.tilt = std::acos(std::max(-1.0, std::min(1.0, -u.z())));
  if (a.vertical()) return a;
  if (a.tilt >= kPi / 2)
    throw std::invalid_argument("approach_vector must point downwards (z < 0) in the grasp frame");
  a.roll = std::atan2(-u.x(), u.y());
  if (a.roll < 0) a.roll += 2 * kPi;
  return a;
}

void DetectorParameters::restrictToApproach(const Vec3& approach) {
  if (approach.allFinite() && approach.norm() <= 1e-9) return;  // no restriction
  const ApproachAngles a = approachAngles(approach);
  if (a.vertical()) {
    tilts = {0.0};
  } else {
    rolls = {a.roll};
    tilts = {a.tilt};
  }
}

DetectorParameters DetectorParameters::top() { return DetectorParameters(); }

DetectorParameters DetectorParameters::full() {
  DetectorParameters p;
  p.tilts = {0.0, 20.0 * kPi / 180.0, 40.0 * kPi / 180.0};
  p.width_fractions = {1.0, 1.0 / 2.0, 1.0 / 3.0};
  return p;
}

void DetectorParameters::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(cell_size > 0.0 && cell_size < 1.0)) bad("cell_size must be in (0, 1) m");
  for (double r : rolls)
    if (!std::isfinite(r)) bad("rolls must be finite");
  if (tilts.empty()) bad("tilts must not be empty");
  for (double t : tilts)
    if (!(t >= 0.0 && t < kPi / 2)) bad("tilts must be in [0, 90) deg");
  if (width_fractions.empty()) bad("width_fractions must not be empty");
  for (double f : width_fractions)
    if (!(f > 0.0 && f <= 1.0)) bad("width_fractions must be in (0, 1]");
  if (!search_center.allFinite()) bad("search_center must be finite");
  if (!(search_size.x() >= 0.0 && search_size.y() >= 0.0 && search_size.allFinite()))
    bad("search_size must be >= 0 m (0 = automatic)");
  if (search_size.maxCoeff() > kMaxSearchSize)  // the grids grow with the area (~3.5 MB per m^2)
    bad("search_size must be <= " + std::to_string(static_cast<int>(kMaxSearchSize)) +
        " m per side");
  if (!(max_auto_search_size > 0.0 && max_auto_search_size <= kMaxSearchSize))
    bad("max_auto_search_size must be in (0, " + std::to_string(static_cast<int>(kMaxSearchSize)) +
        "] m");
  if (!(max_time > 0.0)) bad("max_time must be > 0 s");
  if (std::isnan(quality_threshold)) bad("quality_threshold must not be NaN");
  if (top_k < 1) bad("top_k must be >= 1");
  if (picks_per_hypothesis < 1) bad("picks_per_hypothesis must be >= 1");
  if (!(suppression_radius >= 0.0)) bad("suppression_radius must be >= 0 m");
  if (!std::isfinite(min_center_height)) bad("min_center_height must be finite");
  if (!std::isfinite(flat_object_height)) bad("flat_object_height must be finite");
  if (!(flat_object_prominence >= 0.0 && std::isfinite(flat_object_prominence)))
    bad("flat_object_prominence must be >= 0 m");
  if (!(max_opening_width > 0.0)) bad("max_opening_width must be > 0 m");
  const CenteringParameters& cp = centering;
  if (!(cp.max_shift >= 0.0 && std::isfinite(cp.max_shift)))
    bad("centering.max_shift must be >= 0 m");
  for (double v : {cp.drop, cp.finger_width, cp.resolution})
    if (!(v > 0.0 && std::isfinite(v)))
      bad("centering.drop, finger_width and resolution must be > 0 m");
  for (double v : {cp.finger_thickness, cp.clearance})
    if (!(v >= 0.0 && std::isfinite(v)))
      bad("centering.finger_thickness and clearance must be >= 0 m");
  for (double v : {cp.min_reach, cp.table_margin})
    if (!(v >= 0.0 && std::isfinite(v))) bad("centering.min_reach and table_margin must be >= 0 m");
  if (!(cp.min_seen >= 0.0 && std::isfinite(cp.min_seen))) bad("centering.min_seen must be >= 0 m");
  if (!(cp.max_cross_slope >= 0.0 && std::isfinite(cp.max_cross_slope)))
    bad("centering.max_cross_slope must be >= 0");
  const BalanceParameters& bp = balance;
  if (!(bp.max_moment >= 0.0 && std::isfinite(bp.max_moment)))
    bad("balance.max_moment must be >= 0 m^4");
  for (double v : {bp.radius, bp.cell_size, bp.max_step})
    if (!(v > 0.0 && std::isfinite(v))) bad("balance.radius, cell_size and max_step must be > 0 m");
  if (!(bp.radius <= 1.0)) bad("balance.radius must be <= 1 m");
  if (!(bp.radius <= 200.0 * bp.cell_size))  // the grid has (2 radius / cell_size + 1)^2 cells
    bad("balance.radius must be <= 200 cell_size");
  if (!(bp.half_width >= 0.0 && std::isfinite(bp.half_width)))
    bad("balance.half_width must be >= 0 m");
  if (!std::isfinite(bp.min_height)) bad("balance.min_height must be finite");
  if (!std::isfinite(search_score_offset)) bad("search_score_offset must be finite");
  if (!(bp.max_tilt_fraction >= 0.0 && std::isfinite(bp.max_tilt_fraction)))
    bad("balance.max_tilt_fraction must be >= 0");
  if (threads < 0) bad("threads must be >= 0");
  if (table_from_input_set) {
    const Eigen::Matrix3d r = table_from_input.linear();
    if (!table_from_input.matrix().allFinite() ||
        !(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-4) || r.determinant() < 0)
      bad("table_from_input must be a finite rigid transform");
  }
}

struct GraspDetector::Prepared {
  Eigen::Isometry3d table_from_input = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> points;  // table frame, cropped around the search area
  SearchArea area;
  std::optional<Eigen::Vector3f> sensor;  // table frame (use_sensor_origin)
};

void setSensorOrigin(pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector3d& origin) {
  cloud.sensor_origin_ =
      Eigen::Vector4f(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                      static_cast<float>(origin.z()), 0.0f);
}

GraspDetector::GraspDetector(FeatureSet features, std::shared_ptr<const Classifier> classifier,
                             DetectorParameters params)
    : features_(std::move(features)),
      classifier_(std::move(classifier)),
      params_(std::move(params)),
      kernel_(params_.weighting) {
  params_.validate();
  if (!classifier_) throw std::invalid_argument("GraspDetector: no classifier");
  if (classifier_->featureCount() != features_.size())
    throw std::invalid_argument("GraspDetector: classifier expects " +
                                std::to_string(classifier_->featureCount()) +
                                " features, feature set has " + std::to_string(features_.size()));
}

GraspDetector::GraspDetector(const DetectorModels& models, DetectorParameters params)
    : GraspDetector(models.vertical ? models.vertical->features : FeatureSet(),
                    models.vertical ? models.vertical->classifier : nullptr, std::move(params)) {
  if (models.search) setSearchModel(models.search);
}

void GraspDetector::setSearchModel(std::shared_ptr<const WindowModel> search) {
  if (!search->classifier) throw std::invalid_argument("GraspDetector: no search classifier");
  if (search->classifier->featureCount() != search->features.size())
    throw std::invalid_argument("GraspDetector: search classifier expects " +
                                std::to_string(search->classifier->featureCount()) +
                                " features, its feature set has " +
                                std::to_string(search->features.size()));
  if (search->features.window() != features_.window())
    throw std::invalid_argument("GraspDetector: search model window " +
                                std::to_string(search->features.window()) +
                                " != " + std::to_string(features_.window()));
  search_ = std::move(search);
}

namespace {
WindowModel loadWindowModel(const std::string& dir, bool use_prefilter) {
  const ModelFiles files = ModelFiles::inFolder(dir);
  WindowModel m{FeatureSet::load(files.features), nullptr};
  m.classifier = loadClassifier(files, m.features.size(), use_prefilter);
  return m;
}
}  // namespace

DetectorModels DetectorModels::load(const std::string& model_dir, bool use_prefilter) {
  DetectorModels m;
  m.vertical = std::make_shared<const WindowModel>(loadWindowModel(model_dir, use_prefilter));
  const std::string search_dir = model_dir + "/search";
  if (std::ifstream(ModelFiles::inFolder(search_dir).features).good())
    m.search = std::make_shared<const WindowModel>(loadWindowModel(search_dir, use_prefilter));
  return m;
}

GraspDetector GraspDetector::fromModelDir(const std::string& model_dir, DetectorParameters params) {
  const bool use_prefilter = params.use_prefilter;
  return GraspDetector(DetectorModels::load(model_dir, use_prefilter), std::move(params));
}

std::vector<Hypothesis> GraspDetector::hypotheses() const {
  std::vector<Hypothesis> out;
  for (double tilt : params_.tilts) {
    const std::vector<double> rolls =
        !params_.rolls.empty() ? params_.rolls
                               : (tilt == 0.0 ? evenRolls(12, kPi) : evenRolls(24, 2 * kPi));
    for (double f : params_.width_fractions)
      for (double roll : rolls) out.push_back({roll, tilt, f});
  }
  return out;
}

GraspDetector::Prepared GraspDetector::prepare(const pcl::PointCloud<pcl::PointXYZ>& cloud) const {
  using Code = DetectionError::Code;
  if (cloud.empty()) throw DetectionError(Code::kEmptyCloud, "the cloud has no points");
  Prepared prep;
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(cloud.size());
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      finite.emplace_back(p.x, p.y, p.z);
  if (finite.empty())
    throw DetectionError(Code::kNoFinitePoints,
                         "all " + std::to_string(cloud.size()) + " points are NaN or infinite");
  if (params_.fit_table) {
    const TableFit fit = fitTable(cloud, params_.table_fit);
    if (!fit.found)
      throw DetectionError(Code::kTableNotFound, "no supporting plane found (fit_table)");
    prep.table_from_input = fit.table_from_input;
  } else if (params_.table_from_input_set) {
    prep.table_from_input = params_.table_from_input;
  }
  const Eigen::Isometry3f t = prep.table_from_input.cast<float>();
  for (auto& p : finite) p = t * p;

  // Search area (table frame).
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  auto grow = [&](bool objects_only) {
    for (const auto& p : finite) {
      if (objects_only && p.z() < params_.min_center_height) continue;
      lo = lo.cwiseMin(p.head<2>().cast<double>());
      hi = hi.cwiseMax(p.head<2>().cast<double>());
    }
  };
  grow(true);
  if (lo.x() > hi.x()) grow(false);
  const double cap = params_.max_auto_search_size;
  if (params_.search_center_set) {
    const Eigen::Vector3d c = prep.table_from_input * params_.search_center;
    prep.area.center = c.head<2>();
  } else {
    prep.area.center = 0.5 * (lo + hi);
  }
  for (int i = 0; i < 2; ++i) {
    double s = params_.search_size[i];
    if (s <= 0.0) {
      const double reach = params_.search_center_set
                               ? 2.0 * std::max(std::abs(hi[i] - prep.area.center[i]),
                                                std::abs(lo[i] - prep.area.center[i]))
                               : hi[i] - lo[i];
      s = std::min(std::max(reach, params_.cell_size), cap);
    }
    prep.area.size[i] = s;
  }

  double max_tilt = 0.0;
  for (double tl : params_.tilts) max_tilt = std::max(max_tilt, tl);
  double zmax = 0.0;
  for (const auto& p : finite) zmax = std::max(zmax, static_cast<double>(p.z()));
  const double margin = 0.5 * features_.window() * params_.cell_size + zmax * std::tan(max_tilt) +
                        2.0 * params_.cell_size;
  std::size_t inside = 0;
  prep.points.reserve(finite.size());
  for (const auto& p : finite) {
    const double dx = std::abs(p.x() - prep.area.center.x()),
                 dy = std::abs(p.y() - prep.area.center.y());
    if (dx <= 0.5 * prep.area.size.x() + margin && dy <= 0.5 * prep.area.size.y() + margin) {
      prep.points.push_back(p);
      if (dx <= 0.5 * prep.area.size.x() && dy <= 0.5 * prep.area.size.y()) ++inside;
    }
  }
  if (inside == 0)
    throw DetectionError(
        Code::kNoPointsInSearchArea,
        "no point inside the search area (centre " + std::to_string(prep.area.center.x()) + ", " +
            std::to_string(prep.area.center.y()) + ", size " + std::to_string(prep.area.size.x()) +
            " x " + std::to_string(prep.area.size.y()) + " m in the table frame)");
  prep.area.zmax = zmax;
  if (params_.use_sensor_origin) {
    const Eigen::Vector3d origin = cloud.sensor_origin_.head<3>().cast<double>();
    if (!origin.allFinite())
      throw DetectionError(Code::kBadSensorOrigin, "the cloud's sensor origin is not finite");
    prep.sensor = (prep.table_from_input * origin).cast<float>();
  }
  return prep;
}

HypothesisGrids GraspDetector::run(const Prepared& prep, const Hypothesis& h,
                                   std::map<std::string, double>* cpu_ms) const {
  auto t0 = Clock::now();
  HypothesisGrids out;
  WindowGridParameters wp;
  wp.cell_size = params_.cell_size;
  wp.window = features_.window();
  wp.min_center_height = params_.min_center_height;
  wp.flat_object_height = params_.flat_object_height;
  wp.flat_object_prominence = params_.flat_object_prominence;
  out.grid = buildWindowGrid(prep.points, prep.area, h, wp);
  if (cpu_ms) (*cpu_ms)["grid"] += msSince(t0);

  out.windows_classified = static_cast<int>(out.grid.windows.size());
  const bool vertical_open = h.tilt == 0.0 && h.width_fraction == 1.0;
  const FeatureSet& features = search_ && !vertical_open ? search_->features : features_;
  const Classifier& classifier = search_ && !vertical_open ? *search_->classifier : *classifier_;
  WindowScores scores(out.grid, wp.window, &out.decision);
  scores.classify(features, classifier, cpu_ms);

  // Weighting (eq. 5) and picks. Windows whose value is provisional (a two-stage classifier's
  // first stage rejected them) around each pick (its eq. 5 neighbourhood) get their final value,
  // and the picks are redone until none of them has a provisional neighbour: every returned
  // grasp's eq. 5 value and margin are the full classifier's.
  t0 = Clock::now();
  PickParameters pp;
  pp.count = params_.picks_per_hypothesis;
  pp.radius_cells = params_.suppression_radius / params_.cell_size;
  pp.scale_x = out.grid.scale_x;
  std::vector<Pick> picks;
  do {
    picks = weightAndPick(scores.indicator(), scores.margin(), kernel_, pp, &out.evaluation);
  } while (scores.settleAround(picks, kernel_, classifier));
  for (const Pick& pk : picks)
    out.picks.push_back(graspAt(out.grid, h, pk, kernel_.total(), params_.max_opening_width));
  if (cpu_ms) (*cpu_ms)["weighting"] += msSince(t0);
  return out;
}

HypothesisGrids GraspDetector::evaluate(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                        const Hypothesis& hypothesis) const {
  const Prepared prep = prepare(cloud);
  HypothesisGrids g = run(prep, hypothesis, nullptr);
  return g;
}

DetectionResult GraspDetector::detect(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                      const Termination& stop,
                                      const ProgressCallback& progress) const {
  const auto start = Clock::now();
  const Termination term = stop.within(params_.max_time);
  DetectionResult result;
  const Prepared prep = prepare(cloud);
  result.table_from_input = prep.table_from_input;
  result.search_center = prep.area.center;
  result.search_size = prep.area.size;
  const double prepare_ms = msSince(start);

  const std::vector<Hypothesis> hyps = hypotheses();
  result.hypotheses_total = static_cast<int>(hyps.size());
  std::vector<std::vector<Grasp>> picks(hyps.size());
  std::vector<int> windows(hyps.size(), 0);
  std::vector<unsigned char> done(hyps.size(), 0);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> timed_out{false}, cancelled{false}, threshold_hit{false};
  std::mutex timing_mutex, progress_mutex;
  // Progress: each worker records a finished hypothesis (best score after the k-th one in
  // best_after[k - 1], allocated once); the calling thread, which merges, reports them in order.
  std::condition_variable progress_cv;
  std::vector<double> best_after(progress ? hyps.size() : 0);
  std::size_t finished = 0, running = 0;
  std::atomic<bool> callback_failed{false};
  double best_score = 0.0;
  std::map<std::string, double> cpu;
  const bool use_threshold = params_.quality_threshold > 0.0;

  auto worker = [&]() {
    std::map<std::string, double> local;
    for (;;) {
      const Termination::Reason why = term.reason();
      if (why != Termination::Reason::kNone) {
        (why == Termination::Reason::kCancelled ? cancelled : timed_out) = true;
        break;
      }
      if (threshold_hit || callback_failed) break;
      const std::size_t i = next.fetch_add(1);
      if (i >= hyps.size()) break;
      HypothesisGrids g = run(prep, hyps[i], &local);
      windows[i] = g.windows_classified;
      picks[i] = std::move(g.picks);
      done[i] = 1;
      if (use_threshold)
        for (const Grasp& gr : picks[i])
          if (gr.score >= params_.quality_threshold) threshold_hit = true;
      if (progress) {
        {
          std::lock_guard<std::mutex> lock(progress_mutex);
          for (const Grasp& gr : picks[i]) best_score = std::max(best_score, gr.score);
          best_after[finished++] = best_score;
        }
        progress_cv.notify_one();
      }
    }
    {
      std::lock_guard<std::mutex> lock(timing_mutex);
      for (const auto& kv : local) cpu[kv.first] += kv.second;
    }
    if (progress) {
      {
        std::lock_guard<std::mutex> lock(progress_mutex);
        --running;
      }
      progress_cv.notify_one();
    }
  };
  // Reports every finished hypothesis, in order, on this thread until the workers are done.
  auto report = [&]() {
    const int total = static_cast<int>(hyps.size());
    std::size_t reported = 0;
    std::unique_lock<std::mutex> lock(progress_mutex);
    for (;;) {
      progress_cv.wait(lock, [&] { return reported < finished || running == 0; });
      while (reported < finished) {
        const double best = best_after[reported++];
        lock.unlock();
        progress(static_cast<int>(reported), total, best);
        lock.lock();
      }
      if (running == 0) return;
    }
  };
  unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t nthreads = std::min<std::size_t>(
      params_.threads > 0 ? static_cast<std::size_t>(params_.threads) : hw, hyps.size());
  std::vector<std::thread> pool;
  if (!progress) {
    for (std::size_t t = 1; t < nthreads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
  } else {
    running = nthreads;
    for (std::size_t t = 0; t < nthreads; ++t) pool.emplace_back(worker);
    try {
      report();
    } catch (...) {
      callback_failed = true;
      for (auto& t : pool) t.join();
      throw;
    }
    for (auto& t : pool) t.join();
  }

  struct Ranked {
    const Grasp* g;
    std::size_t hyp, pick;
  };
  std::vector<Ranked> all;
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    result.hypotheses_done += done[i];
    result.windows_classified += windows[i];
    for (std::size_t k = 0; k < picks[i].size(); ++k) all.push_back({&picks[i][k], i, k});
  }
  const auto rankScore = [&](const Ranked& r) {
    const Hypothesis& h = hyps[r.hyp];
    const bool vertical_open = h.tilt == 0.0 && h.width_fraction == 1.0;
    return r.g->score + (vertical_open ? 0.0 : params_.search_score_offset);
  };
  std::sort(all.begin(), all.end(), [&](const Ranked& a, const Ranked& b) {
    const double sa = rankScore(a), sb = rankScore(b);
    if (sa != sb) return sa > sb;
    if (a.hyp != b.hyp) return a.hyp < b.hyp;
    return a.pick < b.pick;
  });
  const Eigen::Isometry3d input_from_table = prep.table_from_input.inverse();
  const CenteringParameters& cp = params_.centering;
  for (std::size_t k = 0;
       k < all.size() && result.grasps.size() < static_cast<std::size_t>(params_.top_k); ++k) {
    Grasp centred = *all[k].g;
    const FingerOutcome fingers =
        centerAndCheck(prep.points, centred, centred.center.z(), cp, prep.sensor).fingers.outcome;
    if (fingers != FingerOutcome::kClear && fingers != FingerOutcome::kOff) {
      ++result.grasps_unreachable;
      continue;
    }
    const BalanceOutcome balance = checkBalance(prep.points, centred, params_.balance).outcome;
    if (balance == BalanceOutcome::kUnbalanced || balance == BalanceOutcome::kTipping) {
      ++result.grasps_unbalanced;
      continue;
    }
    const Grasp g = transformed(centred, input_from_table);
    if (result.grasps.empty()) result.best_hypothesis = hyps[all[k].hyp];
    result.grasps.push_back(g);
  }
  const bool incomplete = result.hypotheses_done < result.hypotheses_total;
  if (incomplete && cancelled)
    result.status = DetectionStatus::kCancelled;
  else if (incomplete && timed_out)
    result.status = DetectionStatus::kTimeout;
  else if (incomplete && threshold_hit)
    result.status = DetectionStatus::kThresholdReached;
  else
    result.status = result.grasps.empty() ? DetectionStatus::kNoGrasp : DetectionStatus::kOk;
  result.timing_ms = cpu;
  result.timing_ms["prepare"] = prepare_ms;
  result.timing_ms["total"] = msSince(start);
  return result;
}

}  // namespace haf_grasp
