#include "haf_grasp/core/grasp_balance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace haf_grasp;

namespace {

// One point per 1 cm cell centre (integer cm) over x in [x0, x1], y in [y0, y1] cm, at height z.
void slab(std::vector<Eigen::Vector3f>& pts, int x0, int x1, int y0, int y1, float z) {
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y <= y1; ++y) pts.emplace_back(0.01f * x, 0.01f * y, z);
}

Grasp topGrasp(const Eigen::Vector3d& closing, double z = 0.04) {
  Grasp g;
  g.center = Vec3(0, 0, z);
  g.approach = Vec3(0, 0, -1);
  g.closing = closing;
  g.opening_width = 0.08;
  return g;
}

}  // namespace

// A slab 4 cm high, 4 cm wide (y -2..2 cm), from x = -5 to 11 cm: 17 x 5 cells of 1 cm^2.
// Volume 85 * 1e-4 * 0.04 = 3.4e-4 m^3; its centre is at x = 3 cm, so closing across it (y)
// at x = 0 holds it with a moment of 3.4e-4 * 0.03 = 1.02e-5 m^4 (lever 3 cm).
TEST(GraspBalance, MomentIsTheColumnsVolumeTimesTheirLeverAboutTheClosingLine) {
  std::vector<Eigen::Vector3f> pts;
  slab(pts, -5, 11, -2, 2, 0.04f);
  slab(pts, -15, 15, -12, -4, 0.0f);  // the table, below min_height
  BalanceParameters p;
  p.max_moment = 1.0e-5;
  const BalanceCheck b = checkBalance(pts, topGrasp(Vec3(0, 1, 0)), p);
  EXPECT_NEAR(3.4e-4, b.volume, 1e-9);
  EXPECT_NEAR(1.02e-5, b.moment, 1e-10);
  EXPECT_NEAR(0.03, b.lever(), 1e-6);
  EXPECT_EQ(BalanceOutcome::kUnbalanced, b.outcome);
  p.max_moment = 1.1e-5;
  EXPECT_EQ(BalanceOutcome::kBalanced, checkBalance(pts, topGrasp(Vec3(0, 1, 0)), p).outcome);
  // Closing the other way round: the lever's sign flips, not its size.
  EXPECT_NEAR(-1.02e-5, checkBalance(pts, topGrasp(Vec3(0, -1, 0)), p).moment, 1e-10);
  // Closing along the slab: the slab is symmetric about the closing line (y = 0).
  EXPECT_NEAR(0.0, checkBalance(pts, topGrasp(Vec3(1, 0, 0)), p).moment, 1e-12);
  // Off (both checks).
  p.max_moment = 0.0;
  p.max_tilt_fraction = 0.0;
  EXPECT_EQ(BalanceOutcome::kOff, checkBalance(pts, topGrasp(Vec3(0, 1, 0)), p).outcome);
}

// Only the surface connected to the grasp, without a step, within the radius (and the
// half-width along the closing axis), is the object.
TEST(GraspBalance, ANeighbourBeyondAStepOrOutsideTheRadiusIsNotTheObject) {
  std::vector<Eigen::Vector3f> pts;
  slab(pts, -5, 11, -2, 2, 0.04f);
  BalanceParameters p;  // a disc of 12 cm
  p.radius = 0.12;
  p.half_width = 0.0;
  const double alone = checkBalance(pts, topGrasp(Vec3(0, 1, 0)), p).moment;
  // A 10 cm box touching the slab's end (x = 12..15 cm): a 6 cm step.
  std::vector<Eigen::Vector3f> tall = pts;
  slab(tall, 12, 15, -2, 2, 0.10f);
  EXPECT_NEAR(alone, checkBalance(tall, topGrasp(Vec3(0, 1, 0)), p).moment, 1e-12);
  // The same box 4.5 cm high is one surface with the slab, but the 12 cm disc holds only its
  // cell (12, 0) cm (12^2 + 1^2 > 12^2): the moment grows by 0.045 * 1e-4 * 0.12.
  std::vector<Eigen::Vector3f> low = pts;
  slab(low, 12, 15, -2, 2, 0.045f);
  EXPECT_NEAR(alone + 0.045 * 1e-4 * 0.12, checkBalance(low, topGrasp(Vec3(0, 1, 0)), p).moment,
              1e-12);
  // Within 1 cm along the closing axis (y) only the slab's rows y = -1..1 cm count:
  // 17 x 3 cells, 2.04e-4 m^3 at the same 3 cm lever.
  BalanceParameters strip = p;
  strip.half_width = 0.01;
  EXPECT_NEAR(2.04e-4 * 0.03, checkBalance(pts, topGrasp(Vec3(0, 1, 0)), strip).moment, 1e-12);
  // Closing along x, the strip is x = -1..1 cm: 3 x 5 cells, symmetric about y = 0.
  const BalanceCheck across = checkBalance(pts, topGrasp(Vec3(1, 0, 0)), strip);
  EXPECT_NEAR(15 * 1e-4 * 0.04, across.volume, 1e-10);
  EXPECT_NEAR(0.0, across.moment, 1e-12);
  // A gap of an empty cell separates surfaces even at the same height.
  std::vector<Eigen::Vector3f> apart = pts;
  slab(apart, -20, -7, -2, 2, 0.04f);
  EXPECT_NEAR(alone, checkBalance(apart, topGrasp(Vec3(0, 1, 0)), p).moment, 1e-12);
}

// A wall 3 cm thick (x -1..1 cm), 2 cm high, from y = -1 to 15 cm: 3 x 17 cells. Taken at
// y = 0 with the fingers closing along it (y), its columns' centroid is 7 cm along the closing
// axis: it reaches around a finger, beyond the limit (half the 8 cm opening: 4 cm), and tips. The
// disc counts the whole wall; the 6 cm strip of the moment check would have stopped at y = 6 cm
// (centroid 2.5 cm).
TEST(GraspBalance, ASurfaceCentredBeyondTheFingersAlongTheClosingAxisTips) {
  std::vector<Eigen::Vector3f> pts;
  slab(pts, -1, 1, -1, 15, 0.02f);
  BalanceParameters p;
  p.max_tilt_fraction = 0.5;
  const BalanceCheck along = checkBalance(pts, topGrasp(Vec3(0, 1, 0), 0.02), p);
  EXPECT_NEAR(0.07, along.tilt_lever, 1e-6);
  EXPECT_NEAR(0.04, along.tilt_limit, 1e-12);
  EXPECT_EQ(BalanceOutcome::kTipping, along.outcome);
  EXPECT_NEAR(-0.07, checkBalance(pts, topGrasp(Vec3(0, -1, 0), 0.02), p).tilt_lever, 1e-6);
  // Closing across the wall: centred along the closing axis; its moment about the closing line
  // (3 x 17 x 1e-4 x 0.02 = 1.02e-4 m^3 at 7 cm, (r x -z) . x = -r_y: -7.14e-6 m^4) is below
  // max_moment.
  const BalanceCheck across = checkBalance(pts, topGrasp(Vec3(1, 0, 0), 0.02), p);
  EXPECT_NEAR(0.0, across.tilt_lever, 1e-9);
  EXPECT_NEAR(-7.14e-6, across.moment, 1e-10);
  EXPECT_EQ(BalanceOutcome::kBalanced, across.outcome);
  // The limit scales with the grasp's opening: 7 cm is within half a 16 cm opening; a grasp
  // narrowed to half the 8 cm opening (4 cm) has half the limit, 2 cm.
  Grasp wide = topGrasp(Vec3(0, 1, 0), 0.02);
  wide.opening_width = 0.16;
  EXPECT_EQ(BalanceOutcome::kBalanced, checkBalance(pts, wide, p).outcome);
  Grasp narrowed = topGrasp(Vec3(0, 1, 0), 0.02);
  narrowed.opening_width = 0.04;
  narrowed.width_fraction = 0.5;
  const BalanceCheck narrow = checkBalance(pts, narrowed, p);
  EXPECT_NEAR(0.02, narrow.tilt_limit, 1e-12);
  EXPECT_EQ(BalanceOutcome::kTipping, narrow.outcome);
  // A larger fraction, or the tilt check off (the moment check still runs).
  p.max_tilt_fraction = 1.0;
  EXPECT_EQ(BalanceOutcome::kBalanced, checkBalance(pts, topGrasp(Vec3(0, 1, 0), 0.02), p).outcome);
  p.max_tilt_fraction = 0.0;
  const BalanceCheck off = checkBalance(pts, topGrasp(Vec3(0, 1, 0), 0.02), p);
  EXPECT_EQ(BalanceOutcome::kBalanced, off.outcome);
  EXPECT_EQ(0.0, off.tilt_lever);
  // The moment check off, the tilt check on: still tips.
  p.max_tilt_fraction = 0.5;
  p.max_moment = 0.0;
  EXPECT_EQ(BalanceOutcome::kTipping, checkBalance(pts, topGrasp(Vec3(0, 1, 0), 0.02), p).outcome);
}

// The tilt limit is a fraction of the grasp's opening: a grasp without one is refused
// with a reason (not measured against a 0 m limit, which would tip everything).
TEST(GraspBalance, TheTiltCheckRefusesAGraspWithoutAnOpening) {
  std::vector<Eigen::Vector3f> pts;
  slab(pts, -2, 2, -2, 2, 0.04f);
  Grasp g = topGrasp(Vec3(0, 1, 0));
  g.opening_width = 0.0;
  EXPECT_THROW(checkBalance(pts, g, BalanceParameters()), std::invalid_argument);
  g.opening_width = NAN;
  EXPECT_THROW(checkBalance(pts, g, BalanceParameters()), std::invalid_argument);
  BalanceParameters moment_only;
  moment_only.max_tilt_fraction = 0.0;
  EXPECT_EQ(BalanceOutcome::kBalanced, checkBalance(pts, g, moment_only).outcome);
}

TEST(GraspBalance, NothingAsHighAsTheGraspNearItsCentreIsNoSurface) {
  std::vector<Eigen::Vector3f> pts;
  slab(pts, 3, 11, -2, 2, 0.04f);  // starts 3 cm from the centre
  EXPECT_EQ(BalanceOutcome::kNoSurface,
            checkBalance(pts, topGrasp(Vec3(0, 1, 0)), BalanceParameters()).outcome);
  // A centre cell far below the grasp's height is not its surface either (the table).
  slab(pts, -2, 2, -2, 2, 0.012f);
  EXPECT_EQ(BalanceOutcome::kNoSurface,
            checkBalance(pts, topGrasp(Vec3(0, 1, 0)), BalanceParameters()).outcome);
}
