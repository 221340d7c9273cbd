#include "haf_grasp/training/label_rule.hpp"

#include <algorithm>
#include <cmath>

namespace haf_grasp {
namespace training {

bool GeometricRule::graspable(const SyntheticScene& scene, const Eigen::Vector2d& center,
                              const Eigen::Vector2d& closing) const {
  const Parameters& p = params;
  const Eigen::Vector2d u = closing.normalized();
  const Eigen::Vector2d v(-u.y(), u.x());
  auto at = [&](double s, double t, int* id = nullptr) {
    const Eigen::Vector2d q = center + s * u + t * v;
    return scene.heightAt(q.x(), q.y(), id);
  };
  int center_id = 0;
  const double top = at(0.0, 0.0, &center_id);
  if (center_id == 0) return false;

  // Descent: the fingertips stop on whatever lies under the fingers, the palm (finger_length
  // above the tips) on whatever lies between them.
  const double half = 0.5 * p.opening, hw = 0.5 * p.finger_width, step = 0.004;
  double under_fingers = 0.0, under_palm = 0.0;
  for (double t = -hw; t <= hw + 1e-9; t += step) {
    for (double s = half; s <= half + p.finger_thickness + 1e-9; s += step)
      under_fingers = std::max({under_fingers, at(s, t), at(-s, t)});
    for (double s = -half; s <= half + 1e-9; s += step) under_palm = std::max(under_palm, at(s, t));
  }
  const double tip = std::max(under_fingers, under_palm - p.finger_length) + p.standoff;
  if (top - tip < p.min_grip_depth) return false;

  // Closing: each finger sweeps inward until something stands above its tips.
  const double level = tip + p.min_contact_height;
  auto contact = [&](double t, double dir, double& s_out, int& id) {
    for (double s = half; s >= 0.0; s -= 0.0005) {
      if (at(dir * s, t, &id) > level) {
        s_out = dir * s;
        return true;
      }
    }
    return false;
  };
  double sl = 0, sr = 0;
  int idl = 0, idr = 0;
  if (!contact(0.0, -1.0, sl, idl) || !contact(0.0, 1.0, sr, idr)) return false;
  if (idl != center_id || idr != center_id) return false;
  if (sr - sl < p.min_width) return false;
  if (std::abs(0.5 * (sl + sr)) > p.max_offset) return false;

  // Parallel contact faces: the contact line across the finger must be nearly perpendicular
  // to the closing axis (a box 15 deg off is not squeezed flat by the finger pads).
  const double dt = 0.6 * hw;
  const double max_shift = 2.0 * dt * std::tan(p.max_misalignment);
  for (double dir : {-1.0, 1.0}) {
    double a = 0, b = 0;
    int ia = 0, ib = 0;
    if (!contact(-dt, dir, a, ia) || !contact(dt, dir, b, ib)) return false;
    if (std::abs(a - b) > max_shift) return false;
  }
  return true;
}

}  // namespace training
}  // namespace haf_grasp
