#include "haf_grasp/core/grasp_centering.hpp"

#include <algorithm>
#include <cmath>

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

namespace {

/// Occupancy of bins along the closing axis: bin j covers u in [lo + j res, lo + (j+1) res).
struct ClosingBins {
  double lo = 0.0, res = 0.005;
  std::vector<unsigned char> occupied;
  int bin(double u) const { return static_cast<int>(std::floor((u - lo) / res)); }
  bool at(int j) const { return j >= 0 && j < static_cast<int>(occupied.size()) && occupied[j]; }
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
};

/// The raised points within the band around the closing line, binned along it.
ClosingBins binBand(const std::vector<Eigen::Vector3f>& points, const Grasp& g, double range,
                    const CenteringParameters& p) {
  const Eigen::Vector3d x = g.closing.normalized(), a = g.approach.normalized();
  const Eigen::Vector3d y = a.cross(x);
  ClosingBins b;
  b.res = p.resolution;
  const int half = static_cast<int>(std::ceil(range / b.res));
  b.lo = -half * b.res;
  b.occupied.assign(static_cast<std::size_t>(2 * half), 0);
  const Eigen::Vector3f xf = x.cast<float>(), yf = y.cast<float>(), af = a.cast<float>();
  const Eigen::Vector3f c = g.center.cast<float>();
  const float band = static_cast<float>(0.5 * p.finger_width), drop = static_cast<float>(p.drop);
  const float reach = static_cast<float>(half * b.res);
  for (const Eigen::Vector3f& pt : points) {
    const Eigen::Vector3f d = pt - c;
    const float u = d.dot(xf);
    if (std::abs(u) >= reach || std::abs(d.dot(yf)) > band || -d.dot(af) < -drop) continue;
    b.occupied[static_cast<std::size_t>(b.bin(u))] = 1;
  }
  return b;
}

}  // namespace

CenteringResult centerGrasp(const std::vector<Eigen::Vector3f>& points, Grasp& grasp,
                            const CenteringParameters& p) {
  CenteringResult r;
  if (!(p.max_shift > 0.0)) return r;
  const double half_open = 0.5 * grasp.opening_width;
  const double reach = half_open + p.max_shift;
  const ClosingBins b = binBand(points, grasp, reach + p.finger_thickness + p.resolution, p);
  // The run through the centre: it starts at an occupied bin at most 1 cm from it.
  const int c0 = b.bin(0.0);
  int seed = -1;
  for (int k = 0; k * b.res < 0.01 && seed < 0; ++k)
    for (int j : {c0 - k - 1, c0 + k})
      if (seed < 0 && b.at(j)) seed = j;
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

}  // namespace haf_grasp
