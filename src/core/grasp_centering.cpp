#include "haf_grasp/core/grasp_centering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace haf_grasp {

const char* toString(CenteringOutcome o) {
  switch (o) {
    case CenteringOutcome::kShifted:
      return "shifted";
    case CenteringOutcome::kCentred:
      return "centred";
    case CenteringOutcome::kOff:
      return "off";
    case CenteringOutcome::kNoObject:
      return "no_object";
    case CenteringOutcome::kTooWide:
      return "too_wide";
    case CenteringOutcome::kFingerBlocked:
      return "finger_blocked";
  }
  return "unknown";
}

const char* toString(FingerOutcome o) {
  switch (o) {
    case FingerOutcome::kClear:
      return "clear";
    case FingerOutcome::kOff:
      return "off";
    case FingerOutcome::kBlocked:
      return "blocked";
    case FingerOutcome::kUnseen:
      return "unseen";
    case FingerOutcome::kSteep:
      return "steep";
  }
  return "unknown";
}

namespace {

/// The band's points binned along the closing axis (their highest rise above the grasp centre,
/// and occupancy down to `level` below it): bin j covers u in [lo + j res, lo + (j+1) res).
struct ClosingBins {
  double lo = 0.0, res = 0.005;
  std::vector<float> rise;  ///< [m] highest point above the centre (-inf: none)
  float level = 0.005f;     ///< [m] a bin is occupied if it has a point at most this far below
  int bin(double u) const { return static_cast<int>(std::floor((u - lo) / res)); }
  /// Above the table near the centre (|u| < finger_width / 2), on each side of the closing
  /// line: the points' count and highest rise (across the band: v < 0, v >= 0).
  int n_side[2] = {0, 0};
  float top_side[2] = {-std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  bool at(int j) const {
    return j >= 0 && j < static_cast<int>(rise.size()) &&
           rise[static_cast<std::size_t>(j)] >= -level;
  }
  /// The occupied bin nearest the centre, at most 1 cm from it; -1 if none.
  int seed() const {
    const int c0 = bin(0.0);
    for (int k = 0; k * res < 0.01; ++k)
      for (int j : {c0 - k - 1, c0 + k})
        if (at(j)) return j;
    return -1;
  }
  double edge(int j) const { return lo + j * res; }  ///< lower edge of bin j
  /// Last bin of the run from @p j in direction @p step (+-1), bridging gaps of one bin.
  int runEnd(int j, int step) const {
    for (;;) {
      if (at(j + step))
        j += step;
      else if (at(j + 2 * step))
        j += 2 * step;
      else
        return j;
    }
  }
  /// Whether any bin in [from, to] is occupied.
  bool anyIn(int from, int to) const {
    for (int j = from; j <= to; ++j)
      if (at(j)) return true;
    return false;
  }
  /// The highest rise in bins [from, to] (-inf if none has a point).
  float maxRise(int from, int to) const {
    float m = -std::numeric_limits<float>::infinity();
    for (int j = std::max(from, 0); j <= to && j < static_cast<int>(rise.size()); ++j)
      m = std::max(m, rise[static_cast<std::size_t>(j)]);
    return m;
  }
};

/// The raised points within the band around the closing line, binned along it.
ClosingBins binBand(const std::vector<Eigen::Vector3f>& points, const Grasp& g, double range,
                    double height, const CenteringParameters& p) {
  const Eigen::Vector3d x = g.closing.normalized(), a = g.approach.normalized();
  const Eigen::Vector3d y = a.cross(x);
  ClosingBins b;
  b.res = p.resolution;
  const int half = static_cast<int>(std::ceil(range / b.res));
  b.lo = -half * b.res;
  b.level = static_cast<float>(p.drop);
  b.rise.assign(static_cast<std::size_t>(2 * half), -std::numeric_limits<float>::infinity());
  const Eigen::Vector3f xf = x.cast<float>(), yf = y.cast<float>(), af = a.cast<float>();
  const Eigen::Vector3f c = g.center.cast<float>();
  const float band = static_cast<float>(0.5 * p.finger_width);
  const float reach = static_cast<float>(half * b.res);
  const float table = static_cast<float>(p.table_margin - height);
  for (const Eigen::Vector3f& pt : points) {
    const Eigen::Vector3f d = pt - c;
    const float u = d.dot(xf), v = d.dot(yf);
    if (std::abs(u) >= reach || std::abs(v) > band) continue;
    const float rise = -d.dot(af);
    const auto j = static_cast<std::size_t>(b.bin(u));
    b.rise[j] = std::max(b.rise[j], rise);
    if (std::abs(u) < band && rise > table) {
      const int side = v >= 0.0f ? 1 : 0;
      ++b.n_side[side];
      b.top_side[side] = std::max(b.top_side[side], rise);
    }
  }
  return b;
}

/// centerGrasp() on bins of the band around @p grasp's closing line (range >= half the opening
/// + max_shift + finger_thickness).
CenteringResult centreOn(const ClosingBins& b, Grasp& grasp, const CenteringParameters& p) {
  CenteringResult r;
  const double half_open = 0.5 * grasp.opening_width;
  const double reach = half_open + p.max_shift;
  // The run through the centre.
  const int seed = b.seed();
  if (seed < 0) {
    r.outcome = CenteringOutcome::kNoObject;
    return r;
  }
  const int left = b.runEnd(seed, -1), right = b.runEnd(seed, +1);
  const double u_lo = b.edge(left), u_hi = b.edge(right + 1);
  if (u_lo < -reach || u_hi > reach || u_hi - u_lo > grasp.opening_width - 2.0 * p.clearance) {
    r.outcome = CenteringOutcome::kTooWide;
    return r;
  }
  const double shift = std::clamp(0.5 * (u_lo + u_hi), -p.max_shift, p.max_shift);
  if (std::abs(shift) < 0.5 * p.resolution) {
    r.outcome = CenteringOutcome::kCentred;
    return r;
  }
  // Each shifted finger's zone, from its inner to its outer face, outside the run.
  if (b.anyIn(b.bin(shift - half_open - p.finger_thickness), left - 1) ||
      b.anyIn(right + 1, b.bin(shift + half_open + p.finger_thickness))) {
    r.outcome = CenteringOutcome::kFingerBlocked;
    return r;
  }
  const Eigen::Vector3d x = grasp.closing.normalized();
  grasp.center += shift * x;
  grasp.finger_points = {grasp.center - half_open * x, grasp.center + half_open * x};
  r.outcome = CenteringOutcome::kShifted;
  r.shift = shift;
  return r;
}

/// checkFingers() on bins made for the grasp before it moved by @p shift along its closing axis
/// (range >= |shift| + half the opening + finger_thickness).
FingerCheck fingersOn(const ClosingBins& b, double shift, const Grasp& grasp, double height,
                      const CenteringParameters& p) {
  FingerCheck r;
  const double half_open = 0.5 * grasp.opening_width, t = p.finger_thickness, eps = 1e-9;
  r.required = std::max(0.0, std::min(p.min_reach, height - p.table_margin));
  // The zones [-h - t, -h) and [h, h + t) around the shifted centre.
  const double l = shift - half_open, h = shift + half_open;
  const float hi =
      std::max(b.maxRise(b.bin(l - t), b.bin(l - eps)), b.maxRise(b.bin(h), b.bin(h + t - eps)));
  r.reach = -static_cast<double>(hi);
  r.outcome = r.reach < r.required ? FingerOutcome::kBlocked : FingerOutcome::kClear;
  // The highest points of the band's halves [-w/2, 0) and [0, w/2] across the line (w =
  // finger_width), taken w/2 apart: the top surface's slope, not pulled down by points seen on
  // a side wall below an edge.
  constexpr int kMinSide = 3;
  if (b.n_side[0] >= kMinSide && b.n_side[1] >= kMinSide) {
    r.cross_slope =
        std::abs(static_cast<double>(b.top_side[1] - b.top_side[0])) / (0.5 * p.finger_width);
    if (r.outcome == FingerOutcome::kClear && p.max_cross_slope > 0.0 &&
        r.cross_slope > p.max_cross_slope)
      r.outcome = FingerOutcome::kSteep;
  }
  return r;
}

/// The deepest (along the approach, below the centre) that the segment from @p s to @p p, both
/// in the grasp frame (x closing, y across, z approach), is inside the prism u in [u0, u1),
/// |y| <= band (-inf if it misses it).
float deepestInside(const Eigen::Vector3f& s, const Eigen::Vector3f& p, float u0, float u1,
                    float band) {
  const Eigen::Vector3f d = p - s;
  float t0 = 0.0f, t1 = 1.0f;
  const auto clip = [&](float start, float delta, float lo, float hi) {
    if (std::abs(delta) < 1e-12f) return start >= lo && start <= hi;
    float a = (lo - start) / delta, b = (hi - start) / delta;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (!clip(s.x(), d.x(), u0, u1) || !clip(s.y(), d.y(), -band, band))
    return -std::numeric_limits<float>::infinity();
  return std::max(s.z() + t0 * d.z(), s.z() + t1 * d.z());
}

/// How deep the sensor sees into each finger zone of @p grasp (its centre already shifted):
/// the smaller of the two zones' deepest line of sight, stopping once both see @p required.
double seenDepth(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& sensor,
                 const Grasp& grasp, double required, const CenteringParameters& p) {
  const Eigen::Vector3f x = grasp.closing.normalized().cast<float>(),
                        a = grasp.approach.normalized().cast<float>();
  Eigen::Matrix3f to_grasp;
  to_grasp.row(0) = x;
  to_grasp.row(1) = a.cross(x);
  to_grasp.row(2) = a;
  const Eigen::Vector3f c = grasp.center.cast<float>();
  const Eigen::Vector3f s = to_grasp * (sensor - c);
  const float h = static_cast<float>(0.5 * grasp.opening_width),
              t = static_cast<float>(p.finger_thickness),
              band = static_cast<float>(0.5 * p.finger_width), need = static_cast<float>(required);
  float left = -std::numeric_limits<float>::infinity(), right = left;
  for (const Eigen::Vector3f& pt : points) {
    const Eigen::Vector3f q = to_grasp * (pt - c);
    if (left < need) left = std::max(left, deepestInside(s, q, -h - t, -h, band));
    if (right < need) right = std::max(right, deepestInside(s, q, h, h + t, band));
    if (left >= need && right >= need) break;
  }
  return static_cast<double>(std::min(left, right));
}

}  // namespace

GraspFit centerAndCheck(const std::vector<Eigen::Vector3f>& points, Grasp& grasp, double height,
                        const CenteringParameters& p,
                        const std::optional<Eigen::Vector3f>& sensor) {
  GraspFit fit;
  const bool centre = p.max_shift > 0.0, check = p.min_reach > 0.0;
  if (!centre && !check) return fit;
  const double range =
      0.5 * grasp.opening_width + (centre ? p.max_shift : 0.0) + p.finger_thickness;
  const ClosingBins b = binBand(points, grasp, range + p.resolution, height, p);
  if (centre) fit.centering = centreOn(b, grasp, p);
  if (check) fit.fingers = fingersOn(b, fit.centering.shift, grasp, height, p);
  if (check && sensor && fit.fingers.outcome == FingerOutcome::kClear) {
    const double need = std::min(p.min_seen, fit.fingers.required);
    fit.fingers.seen = seenDepth(points, *sensor, grasp, need, p);
    if (fit.fingers.seen < need) fit.fingers.outcome = FingerOutcome::kUnseen;
  }
  return fit;
}

CenteringResult centerGrasp(const std::vector<Eigen::Vector3f>& points, Grasp& grasp,
                            const CenteringParameters& p) {
  CenteringParameters centre_only = p;
  centre_only.min_reach = 0.0;
  return centerAndCheck(points, grasp, 0.0, centre_only).centering;
}

FingerCheck checkFingers(const std::vector<Eigen::Vector3f>& points, const Grasp& grasp,
                         double height, const CenteringParameters& p,
                         const std::optional<Eigen::Vector3f>& sensor) {
  CenteringParameters check_only = p;
  check_only.max_shift = 0.0;
  Grasp unchanged = grasp;
  return centerAndCheck(points, unchanged, height, check_only, sensor).fingers;
}

}  // namespace haf_grasp
