#include "haf_grasp/core/grasp_balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace haf_grasp {

const char* toString(BalanceOutcome o) {
  switch (o) {
    case BalanceOutcome::kBalanced:
      return "balanced";
    case BalanceOutcome::kOff:
      return "off";
    case BalanceOutcome::kNoSurface:
      return "no_surface";
    case BalanceOutcome::kUnbalanced:
      return "unbalanced";
    case BalanceOutcome::kTipping:
      return "tipping";
  }
  return "unknown";
}

namespace {

// [m] a grasp's opening (narrowed grasps: theirs, not the gripper's full one)
double openingOf(const Grasp& g) {
  if (!(g.opening_width > 0.0 && std::isfinite(g.opening_width)))
    throw std::invalid_argument(
        "checkBalance: the tilt check needs the grasp's opening_width > 0 m");
  return g.opening_width;
}

constexpr float kEmpty = -std::numeric_limits<float>::infinity();

// Highest point above min_height per cell of a (2n + 1)^2 grid centred on (cx, cy).
std::vector<float> surfaceGrid(const std::vector<Eigen::Vector3f>& points, double cx, double cy,
                               int n, const BalanceParameters& p) {
  const int side = 2 * n + 1;
  std::vector<float> h(static_cast<std::size_t>(side) * side, kEmpty);
  const double half = (n + 0.5) * p.cell_size;
  for (const auto& q : points) {
    if (q.z() < p.min_height) continue;
    const double dx = q.x() - cx, dy = q.y() - cy;
    if (std::abs(dx) >= half || std::abs(dy) >= half) continue;
    const int c = std::min(side - 1, static_cast<int>(std::floor((dx + half) / p.cell_size)));
    const int r = std::min(side - 1, static_cast<int>(std::floor((dy + half) / p.cell_size)));
    float& v = h[static_cast<std::size_t>(r) * side + c];
    v = std::max(v, q.z());
  }
  return h;
}

// The cells connected to the seeds (neighbours differing by at most max_step) inside the
// region: their summed column volume and volume moments about the closing line (lever
// (r x -z) . closing) and along the closing axis (lever r . closing).
struct Fill {
  double volume = 0.0, moment = 0.0, along = 0.0;
};

template <typename Region>
Fill fillFrom(const std::vector<float>& h, int n, const std::vector<int>& seeds, const Grasp& grasp,
              const BalanceParameters& p, const Region& inRegion) {
  const int side = 2 * n + 1;
  std::vector<unsigned char> seen(h.size(), 0);
  std::vector<int> stack = seeds;
  for (int i : stack) seen[static_cast<std::size_t>(i)] = 1;
  const double ux = grasp.closing.y(), uy = -grasp.closing.x();
  const double area = p.cell_size * p.cell_size;
  constexpr int kStep[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  Fill f;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int r = i / side, c = i % side;
    const double dx = (c - n) * p.cell_size, dy = (r - n) * p.cell_size;
    const double v = h[static_cast<std::size_t>(i)] * area;
    f.volume += v;
    f.moment += v * (dx * ux + dy * uy);
    f.along += v * (dx * grasp.closing.x() + dy * grasp.closing.y());
    for (const auto& s : kStep) {
      const int rr = r + s[0], cc = c + s[1];
      if (rr < 0 || cc < 0 || rr >= side || cc >= side || !inRegion(rr, cc)) continue;
      const auto j = static_cast<std::size_t>(rr) * side + cc;
      if (seen[j] || h[j] == kEmpty || std::abs(h[j] - h[static_cast<std::size_t>(i)]) > p.max_step)
        continue;
      seen[j] = 1;
      stack.push_back(static_cast<int>(j));
    }
  }
  return f;
}

}  // namespace

BalanceCheck checkBalance(const std::vector<Eigen::Vector3f>& points, const Grasp& grasp,
                          const BalanceParameters& p) {
  BalanceCheck out;
  if (p.max_moment <= 0.0 && p.max_tilt_fraction <= 0.0) return out;
  // A grasp without an opening is refused before any work (the tilt check's limit needs it).
  const double tilt_limit =
      p.max_tilt_fraction > 0.0 ? p.max_tilt_fraction * openingOf(grasp) : 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil(p.radius / p.cell_size)));
  const int side = 2 * n + 1;
  const std::vector<float> h = surfaceGrid(points, grasp.center.x(), grasp.center.y(), n, p);
  const double r2 = (p.radius / p.cell_size) * (p.radius / p.cell_size);
  const double cx_u = grasp.closing.x(), cy_u = grasp.closing.y();
  const double w = p.half_width > 0.0 ? p.half_width / p.cell_size + 1e-9
                                      : std::numeric_limits<double>::infinity();
  const auto inDisc = [&](int r, int c) {
    const double x = c - n, y = r - n;
    return x * x + y * y <= r2;
  };
  const auto inStrip = [&](int r, int c) {
    return inDisc(r, c) && std::abs((c - n) * cx_u + (r - n) * cy_u) <= w;
  };

  std::vector<int> seeds;
  const float top = static_cast<float>(grasp.center.z());
  for (int r = n - 1; r <= n + 1; ++r)
    for (int c = n - 1; c <= n + 1; ++c) {
      const float v = h[static_cast<std::size_t>(r) * side + c];
      if (v != kEmpty && v >= top - p.max_step) seeds.push_back(r * side + c);
    }
  if (seeds.empty()) {
    out.outcome = BalanceOutcome::kNoSurface;
    return out;
  }
  if (p.max_moment > 0.0) {
    const Fill strip = fillFrom(h, n, seeds, grasp, p, inStrip);
    out.volume = strip.volume;
    out.moment = strip.moment;
    if (std::abs(out.moment) > p.max_moment) {
      out.outcome = BalanceOutcome::kUnbalanced;
      return out;
    }
  }
  out.outcome = BalanceOutcome::kBalanced;
  if (p.max_tilt_fraction > 0.0) {
    const Fill disc = fillFrom(h, n, seeds, grasp, p, inDisc);
    out.tilt_lever = disc.volume > 0.0 ? disc.along / disc.volume : 0.0;
    out.tilt_limit = tilt_limit;
    if (std::abs(out.tilt_lever) > out.tilt_limit) out.outcome = BalanceOutcome::kTipping;
  }
  return out;
}

}  // namespace haf_grasp
