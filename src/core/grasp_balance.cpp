#include "haf_grasp/core/grasp_balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
  }
  return "unknown";
}

namespace {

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

}  // namespace

BalanceCheck checkBalance(const std::vector<Eigen::Vector3f>& points, const Grasp& grasp,
                          const BalanceParameters& p) {
  BalanceCheck out;
  if (p.max_moment <= 0.0) return out;
  const int n = std::max(1, static_cast<int>(std::ceil(p.radius / p.cell_size)));
  const int side = 2 * n + 1;
  const double cx = grasp.center.x(), cy = grasp.center.y();
  const std::vector<float> h = surfaceGrid(points, cx, cy, n, p);
  const auto at = [&](int r, int c) { return static_cast<std::size_t>(r) * side + c; };
  const double r2 = (p.radius / p.cell_size) * (p.radius / p.cell_size);
  const double cx_u = grasp.closing.x(), cy_u = grasp.closing.y();
  const double w = p.half_width > 0.0 ? p.half_width / p.cell_size + 1e-9
                                      : std::numeric_limits<double>::infinity();
  const auto inRegion = [&](int r, int c) {
    const double x = c - n, y = r - n;
    return x * x + y * y <= r2 && std::abs(x * cx_u + y * cy_u) <= w;
  };

  std::vector<unsigned char> seen(h.size(), 0);
  std::vector<int> stack;
  const float top = static_cast<float>(grasp.center.z());
  for (int r = n - 1; r <= n + 1; ++r)
    for (int c = n - 1; c <= n + 1; ++c)
      if (h[at(r, c)] != kEmpty && h[at(r, c)] >= top - p.max_step) {
        seen[at(r, c)] = 1;
        stack.push_back(static_cast<int>(at(r, c)));
      }
  if (stack.empty()) {
    out.outcome = BalanceOutcome::kNoSurface;
    return out;
  }
  // The lever of gravity about the closing line: (r x -z) . closing = r_x c_y - r_y c_x.
  const double ux = grasp.closing.y(), uy = -grasp.closing.x();
  const double area = p.cell_size * p.cell_size;
  constexpr int kStep[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int r = i / side, c = i % side;
    const double dx = (c - n) * p.cell_size, dy = (r - n) * p.cell_size;
    const double v = h[i] * area;
    out.volume += v;
    out.moment += v * (dx * ux + dy * uy);
    for (const auto& s : kStep) {
      const int rr = r + s[0], cc = c + s[1];
      if (rr < 0 || cc < 0 || rr >= side || cc >= side || !inRegion(rr, cc)) continue;
      const std::size_t j = at(rr, cc);
      if (seen[j] || h[j] == kEmpty || std::abs(h[j] - h[i]) > p.max_step) continue;
      seen[j] = 1;
      stack.push_back(static_cast<int>(j));
    }
  }
  out.outcome =
      std::abs(out.moment) > p.max_moment ? BalanceOutcome::kUnbalanced : BalanceOutcome::kBalanced;
  return out;
}

}  // namespace haf_grasp
