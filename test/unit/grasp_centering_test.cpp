#include "haf_grasp/core/grasp_centering.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

using namespace haf_grasp;

namespace {

struct Block {
  float x0, x1, z;  // |y| < 1.5 cm, x in [x0, x1), top at z
};

// A table (z = 0) sampled every 2.5 mm over [-0.15, 0.15]^2 (never on a 5 mm bin edge), with
// blocks standing on it: only their tops are seen, as by a camera above.
std::vector<Eigen::Vector3f> blocksOnTable(const std::vector<Block>& blocks) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -60; i < 60; ++i)
    for (int j = -60; j < 60; ++j) {
      const float x = 0.00125f + 0.0025f * i, y = 0.00125f + 0.0025f * j;
      float z = 0.0f;
      for (const Block& b : blocks)
        if (x >= b.x0 && x < b.x1 && std::abs(y) < 0.015f) z = b.z;
      pts.emplace_back(x, y, z);
    }
  return pts;
}

// A vertical grasp at (x, 0) on top of height z, closing along table x, 8 cm open.
Grasp graspAt(double x, double z, double opening = 0.08) {
  Grasp g;
  g.center = Vec3(x, 0.0, z);
  g.approach = Vec3(0, 0, -1);
  g.closing = Vec3(1, 0, 0);
  g.opening_width = opening;
  g.finger_points = {g.center - Vec3(0.5 * opening, 0, 0), g.center + Vec3(0.5 * opening, 0, 0)};
  return g;
}

CenteringResult centre(const std::vector<Block>& blocks, Grasp& g,
                       CenteringParameters p = CenteringParameters()) {
  return centerGrasp(blocksOnTable(blocks), g, p);
}

}  // namespace

// A 4 cm block (x in [-2, 2) cm, 5 cm high) under an 8 cm opening: a grasp 1 cm right of its
// middle moves 1 cm left, with its fingers; the height stays. (The block's ends fall on bin
// edges here; elsewhere each end is found to within one 5 mm bin.)
TEST(GraspCentering, MovesTheGraspToTheMiddleOfTheObject) {
  const Block block{-0.02f, 0.02f, 0.05f};
  Grasp g = graspAt(0.01, 0.05);
  const CenteringResult r = centre({block}, g);
  EXPECT_EQ(r.outcome, CenteringOutcome::kShifted);
  EXPECT_NEAR(r.shift, -0.01, 1e-9);
  EXPECT_NEAR(g.center.x(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(g.center.y(), 0.0);
  EXPECT_DOUBLE_EQ(g.center.z(), 0.05);
  EXPECT_NEAR(g.finger_points[0].x(), -0.04, 1e-9);
  EXPECT_NEAR(g.finger_points[1].x(), 0.04, 1e-9);
  // From the other side, and along a closing axis pointing the other way.
  Grasp h = graspAt(-0.005, 0.05);
  h.closing = Vec3(-1, 0, 0);
  EXPECT_EQ(centre({block}, h).outcome, CenteringOutcome::kShifted);
  EXPECT_NEAR(h.center.x(), 0.0, 1e-9);
  // Centred already (within half a bin).
  Grasp c = graspAt(0.002, 0.05);
  EXPECT_EQ(centre({block}, c).outcome, CenteringOutcome::kCentred);
  EXPECT_DOUBLE_EQ(c.center.x(), 0.002);
  // 1.2 cm off: the block's ends fall inside bins, each end is rounded out to its bin.
  Grasp q = graspAt(0.012, 0.05);
  centre({block}, q);
  EXPECT_NEAR(q.center.x(), -0.0005, 1e-9);  // run [-3.5, 1.0] cm around 1.2 cm: 1.25 cm back
}

// The run's ends are 5 mm bins: a block from -2 to 3 cm is centred at 0.5 cm. The object is
// what lies within `drop` below the grasp's height: with 2 cm, a 1.5 cm lower step beside the
// block belongs to it and a 3 cm one does not; with the default 5 mm, neither does.
TEST(GraspCentering, TheObjectIsTheRunOfRaisedBinsThroughTheCentre) {
  Grasp g = graspAt(0.02, 0.05);
  EXPECT_EQ(centre({Block{-0.02f, 0.03f, 0.05f}}, g).outcome, CenteringOutcome::kShifted);
  EXPECT_NEAR(g.center.x(), 0.005, 1e-9);
  CenteringParameters deep;
  deep.drop = 0.02;
  const Block block{-0.02f, 0.02f, 0.05f};
  Grasp step = graspAt(0.01, 0.05);
  centre({block, Block{0.02f, 0.03f, 0.035f}}, step, deep);
  EXPECT_NEAR(step.center.x(), 0.005, 1e-9);
  Grasp low = graspAt(0.01, 0.05);
  centre({block, Block{0.02f, 0.03f, 0.02f}}, low, deep);
  EXPECT_NEAR(low.center.x(), 0.0, 1e-9);
  Grasp top_face = graspAt(0.01, 0.05);
  centre({block, Block{0.02f, 0.03f, 0.04f}}, top_face);  // 1 cm lower: not within 5 mm
  EXPECT_NEAR(top_face.center.x(), 0.0, 1e-9);
  Grasp near_top = graspAt(0.01, 0.05);
  centre({block, Block{0.02f, 0.03f, 0.047f}}, near_top);  // 3 mm lower: part of the top
  EXPECT_NEAR(near_top.center.x(), 0.005, 1e-9);
  // A 5 mm gap (one bin) is bridged: two 2 cm blocks 5 mm apart are one 4.5 cm object.
  Grasp gap = graspAt(0.01, 0.05);
  centre({Block{-0.025f, -0.005f, 0.05f}, Block{0.0f, 0.02f, 0.05f}}, gap);
  EXPECT_NEAR(gap.center.x(), -0.0025, 1e-9);
}

// The shift is clamped to max_shift; nothing moves when it is 0.
TEST(GraspCentering, ShiftIsBoundedAndCanBeSwitchedOff) {
  Grasp g = graspAt(0.02, 0.05);  // on the right end of a 6 cm block: 3 cm off
  const CenteringResult r = centre({Block{-0.04f, 0.02f, 0.05f}}, g);
  EXPECT_EQ(r.outcome, CenteringOutcome::kShifted);
  EXPECT_NEAR(g.center.x(), 0.0, 1e-9);  // 2 cm (max_shift) left
  CenteringParameters off;
  off.max_shift = 0.0;
  Grasp o = graspAt(0.012, 0.05);
  EXPECT_EQ(centre({Block{-0.02f, 0.02f, 0.05f}}, o, off).outcome, CenteringOutcome::kOff);
  EXPECT_DOUBLE_EQ(o.center.x(), 0.012);
}

// Left where they are: a grasp on the table (the table has no end), an object wider than the
// opening, one that fits without the clearance, a point-less centre, and a neighbour under
// a shifted finger.
TEST(GraspCentering, LeavesGraspsItCannotCentre) {
  const Block block{-0.02f, 0.02f, 0.05f};
  Grasp table = graspAt(0.09, 0.0);
  EXPECT_EQ(centre({block}, table).outcome, CenteringOutcome::kTooWide);
  Grasp wide = graspAt(0.01, 0.05);
  EXPECT_EQ(centre({Block{-0.05f, 0.05f, 0.05f}}, wide).outcome, CenteringOutcome::kTooWide);
  Grasp tight = graspAt(0.01, 0.05);  // 8 cm in an 8 cm opening
  EXPECT_EQ(centre({Block{-0.04f, 0.04f, 0.05f}}, tight).outcome, CenteringOutcome::kTooWide);
  Grasp narrow = graspAt(0.01, 0.05, 0.04);  // the 4 cm block in a 4 cm opening
  EXPECT_EQ(centre({block}, narrow).outcome, CenteringOutcome::kTooWide);
  Grasp air = graspAt(0.01, 0.06);  // 1 cm above everything: no point within `drop`
  EXPECT_EQ(centre({block}, air).outcome, CenteringOutcome::kNoObject);
  EXPECT_DOUBLE_EQ(air.center.x(), 0.01);
  // A neighbour from 4.5 to 6 cm: the shifted right finger (inner face 4 cm, outer 5 cm)
  // would land on it. From 5.5 cm it is clear.
  Grasp blocked = graspAt(0.01, 0.05);
  EXPECT_EQ(centre({block, Block{0.045f, 0.06f, 0.05f}}, blocked).outcome,
            CenteringOutcome::kFingerBlocked);
  EXPECT_DOUBLE_EQ(blocked.center.x(), 0.01);
  Grasp clear = graspAt(0.01, 0.05);
  EXPECT_EQ(centre({block, Block{0.055f, 0.07f, 0.05f}}, clear).outcome,
            CenteringOutcome::kShifted);
  EXPECT_NEAR(clear.center.x(), 0.0, 1e-9);
}

// Only the band of the fingers' width counts: a block beside the closing line (y from 2 to
// 4 cm) is not in the way.
TEST(GraspCentering, OnlyPointsBetweenTheFingersCount) {
  std::vector<Eigen::Vector3f> pts = blocksOnTable({Block{-0.02f, 0.02f, 0.05f}});
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 8; ++j)
      pts.emplace_back(0.03f + 0.00125f * i, 0.02125f + 0.0025f * j, 0.06f);
  Grasp g = graspAt(0.01, 0.05);
  EXPECT_EQ(centerGrasp(pts, g, CenteringParameters()).outcome, CenteringOutcome::kShifted);
  EXPECT_NEAR(g.center.x(), 0.0, 1e-9);
}

// A tilted grasp works in its own frame: the same block, approached 30 deg from vertical about
// the closing axis, closing along x; the height band is measured along the approach.
TEST(GraspCentering, TiltedGraspsUseTheirOwnFrame) {
  Grasp g = graspAt(0.01, 0.05);
  const double t = 30.0 * 3.14159265358979 / 180.0;
  g.approach = Vec3(0.0, std::sin(t), -std::cos(t));
  EXPECT_EQ(centre({Block{-0.02f, 0.02f, 0.05f}}, g).outcome, CenteringOutcome::kShifted);
  EXPECT_NEAR(g.center.x(), 0.0, 1e-9);
}

namespace {

FingerCheck fingers(const std::vector<Block>& blocks, const Grasp& g,
                    CenteringParameters p = CenteringParameters()) {
  return checkFingers(blocksOnTable(blocks), g, g.center.z(), p);
}

}  // namespace

// A 4 cm block, 5 cm high, under an 8 cm opening: the fingers' zones (|x| in [4, 5) cm) hold
// only table, 5 cm below the centre; the default 3 cm is required (the table is nearer than
// min_reach only for objects under 3.5 cm).
TEST(FingerReach, FingersBesideAnIsolatedObjectReachTheTable) {
  const FingerCheck r = fingers({{-0.02f, 0.02f, 0.05f}}, graspAt(0.0, 0.05));
  EXPECT_EQ(r.outcome, FingerOutcome::kClear);
  EXPECT_NEAR(r.reach, 0.05, 1e-6);
  EXPECT_NEAR(r.required, 0.03, 1e-12);
  // min_reach = 0: not checked.
  CenteringParameters off;
  off.min_reach = 0.0;
  EXPECT_EQ(fingers({{-0.02f, 0.02f, 0.05f}}, graspAt(0.0, 0.05), off).outcome,
            FingerOutcome::kOff);
}

// A flat object, 1 cm high: the fingers need only get to table_margin (5 mm) above the table,
// so 5 mm below the centre; they reach 1 cm (the table).
TEST(FingerReach, FlatObjectsNeedOnlyTheTable) {
  const FingerCheck r = fingers({{-0.02f, 0.02f, 0.01f}}, graspAt(0.0, 0.01));
  EXPECT_EQ(r.outcome, FingerOutcome::kClear);
  EXPECT_NEAR(r.required, 0.005, 1e-12);
  EXPECT_NEAR(r.reach, 0.01, 1e-6);
  // Without the margin the table itself is required: the sampled table is exactly there.
  CenteringParameters p;
  p.table_margin = 0.0;
  EXPECT_NEAR(fingers({{-0.02f, 0.02f, 0.01f}}, graspAt(0.0, 0.01), p).required, 0.01, 1e-12);
}

// A cap wider than the opening: a 12 cm plate 4 cm high with a 6 cm top 1 cm higher (a coarse
// ball). The fingers land on the plate 1 cm below the centre: blocked, unless 1 cm is enough.
TEST(FingerReach, AnObjectWiderThanTheOpeningBlocksTheFingers) {
  const std::vector<Block> dome{{-0.06f, 0.06f, 0.04f}, {-0.03f, 0.03f, 0.05f}};
  const FingerCheck r = fingers(dome, graspAt(0.0, 0.05));
  EXPECT_EQ(r.outcome, FingerOutcome::kBlocked);
  EXPECT_NEAR(r.reach, 0.01, 1e-6);
  CenteringParameters shallow;
  shallow.min_reach = 0.01;
  EXPECT_EQ(fingers(dome, graspAt(0.0, 0.05), shallow).outcome, FingerOutcome::kClear);
}

// A neighbour 4 cm high whose edge (x = 4.5 cm) is inside the right finger's zone blocks it
// (reach 1 cm); one 1.5 cm high does not (reach 3.5 cm); one starting at the finger's outer
// face (x = 5 cm) is outside the zone, however high.
TEST(FingerReach, OnlyNeighboursUnderTheFingersCount) {
  const Block target{-0.02f, 0.02f, 0.05f};
  const FingerCheck high = fingers({target, {0.045f, 0.08f, 0.04f}}, graspAt(0.0, 0.05));
  EXPECT_EQ(high.outcome, FingerOutcome::kBlocked);
  EXPECT_NEAR(high.reach, 0.01, 1e-6);
  const FingerCheck low = fingers({target, {0.045f, 0.08f, 0.015f}}, graspAt(0.0, 0.05));
  EXPECT_EQ(low.outcome, FingerOutcome::kClear);
  EXPECT_NEAR(low.reach, 0.035, 1e-6);
  EXPECT_EQ(fingers({target, {0.05f, 0.08f, 0.08f}}, graspAt(0.0, 0.05)).outcome,
            FingerOutcome::kClear);
  // The same neighbour on the left, mirrored, blocks the left finger.
  EXPECT_EQ(fingers({target, {-0.08f, -0.045f, 0.04f}}, graspAt(0.0, 0.05)).outcome,
            FingerOutcome::kBlocked);
  // A narrower opening (6 cm) moves the zones to |x| in [3, 4) cm: the neighbour at 4.5 cm is
  // outside them.
  EXPECT_EQ(fingers({target, {0.045f, 0.08f, 0.04f}}, graspAt(0.0, 0.05, 0.06)).outcome,
            FingerOutcome::kClear);
}

// The detector's one-pass centerAndCheck() gives what centerGrasp() then checkFingers() give:
// a grasp 1 cm off a 4 cm block moves to its middle; a neighbour at 4.5-8 cm, 4 cm high, is
// under the right finger only after that move (before it, the zone is [3, 4) cm: clear).
TEST(FingerReach, OnePassEqualsCentringThenChecking) {
  const std::vector<Block> scene{{-0.02f, 0.02f, 0.05f}, {0.045f, 0.08f, 0.04f}};
  const auto pts = blocksOnTable(scene);
  Grasp a = graspAt(-0.01, 0.05), b = a;
  const CenteringParameters p;
  EXPECT_EQ(checkFingers(pts, a, 0.05, p).outcome, FingerOutcome::kClear);
  const CenteringResult c = centerGrasp(pts, a, p);
  const FingerCheck f = checkFingers(pts, a, 0.05, p);
  const GraspFit fit = centerAndCheck(pts, b, 0.05, p);
  EXPECT_EQ(c.outcome, CenteringOutcome::kShifted);
  EXPECT_EQ(fit.centering.outcome, c.outcome);
  EXPECT_NEAR(fit.centering.shift, 0.01, 1e-9);
  EXPECT_NEAR(b.center.x(), a.center.x(), 1e-12);
  EXPECT_EQ(f.outcome, FingerOutcome::kBlocked);
  EXPECT_EQ(fit.fingers.outcome, FingerOutcome::kBlocked);
  EXPECT_NEAR(fit.fingers.reach, f.reach, 1e-6);
  EXPECT_NEAR(fit.fingers.reach, 0.01, 1e-6);
  // Both off: nothing moves, nothing is checked.
  CenteringParameters off;
  off.max_shift = 0.0;
  off.min_reach = 0.0;
  Grasp o = graspAt(-0.01, 0.05);
  const GraspFit none = centerAndCheck(pts, o, 0.05, off);
  EXPECT_EQ(none.centering.outcome, CenteringOutcome::kOff);
  EXPECT_EQ(none.fingers.outcome, FingerOutcome::kOff);
  EXPECT_DOUBLE_EQ(o.center.x(), -0.01);
}

namespace {

// A 4 cm block (x in [-2, 2) cm, |y| < 1.5 cm, 5 cm high) on a table sampled every 2.5 mm over
// x in [-0.3, 0.4], |y| < 0.1, seen from a sensor at (sx, 0, sz): only the table points whose
// line of sight clears the block are kept (a pinhole shadow), and the block's top.
std::vector<Eigen::Vector3f> blockSeenFrom(float sx, float sz) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -120; i < 160; ++i)
    for (int j = -40; j < 40; ++j) {
      const float x = 0.00125f + 0.0025f * i, y = 0.00125f + 0.0025f * j;
      if (x >= -0.02f && x < 0.02f && std::abs(y) < 0.015f) {
        pts.emplace_back(x, y, 0.05f);
        continue;
      }
      // The ray from the sensor to (x, y, 0) over the block's far edge x = 0.02: its height
      // there is sz (x - 0.02) / (x - sx); it is hidden if that is under the top and it
      // crosses the block's y extent there.
      const float t = (0.02f - sx) / (x - sx);  // ray parameter at x = 0.02
      const bool behind = x > 0.02f && std::abs(t * y) < 0.015f && sz * (1.0f - t) < 0.05f;
      if (!behind) pts.emplace_back(x, y, 0.0f);
    }
  return pts;
}

}  // namespace

// The right finger's zone (x in [4, 5) cm) lies in the block's shadow: it holds no point, so
// without a sensor it is free. A sensor at (-1, 0, 0.25) m (14 deg up) sees the table again
// only from x = 0.275 m (0.25 (x - 0.02) / (x + 1) >= 0.05); the line of sight to there
// crosses the zone's far face (x = 5 cm) at 0.25 (0.275 - 0.05) / 1.275 = 4.41 cm, 5.9 mm
// below the grasp centre (5.7 mm to the first sample, x = 0.27625): less than min_seen
// (1.5 cm), so the zone is unseen. From (-0.3, 0, 0.3) m (45 deg) the table shows from
// x = 0.084 m: that line of sight crosses the far face at 0.3 (0.084 - 0.05) / 0.384 =
// 2.66 cm, 2.34 cm below the centre (2.2 cm to the first sample): clear.
TEST(SeenFingerZones, AZoneInTheObjectsShadowMustBeSeenIntoFromTheSensor) {
  const CenteringParameters p;
  const Grasp g = graspAt(0.0, 0.05);
  const auto low = blockSeenFrom(-1.0f, 0.25f);
  const FingerCheck free = checkFingers(low, g, 0.05, p);
  EXPECT_EQ(free.outcome, FingerOutcome::kClear);
  EXPECT_EQ(free.seen, std::numeric_limits<double>::infinity());
  const FingerCheck hidden = checkFingers(low, g, 0.05, p, Eigen::Vector3f(-1.0f, 0.0f, 0.25f));
  EXPECT_EQ(hidden.outcome, FingerOutcome::kUnseen);
  EXPECT_NEAR(hidden.seen, 0.0059, 0.0006);  // the first table sample beyond x = 0.275 m
  const auto high = blockSeenFrom(-0.3f, 0.3f);
  const FingerCheck seen = checkFingers(high, g, 0.05, p, Eigen::Vector3f(-0.3f, 0.0f, 0.3f));
  EXPECT_EQ(seen.outcome, FingerOutcome::kClear);
  EXPECT_GE(seen.seen, p.min_seen);  // the search stops once both zones are seen that deep
  // Requiring less than the 5.9 mm that is seen makes the low view clear too.
  CenteringParameters shallow = p;
  shallow.min_seen = 0.005;
  EXPECT_EQ(checkFingers(low, g, 0.05, shallow, Eigen::Vector3f(-1.0f, 0.0f, 0.25f)).outcome,
            FingerOutcome::kClear);
  // A blocked grasp stays blocked (the depth is checked first) and is not looked into.
  const FingerCheck dome = checkFingers(blocksOnTable({{-0.06f, 0.06f, 0.04f}}), graspAt(0.0, 0.05),
                                        0.05, p, Eigen::Vector3f(-1.0f, 0.0f, 0.25f));
  EXPECT_EQ(dome.outcome, FingerOutcome::kBlocked);
  EXPECT_EQ(dome.seen, std::numeric_limits<double>::infinity());
}

// A roof over the 4 cm block: its top rises along y (across the closing line) as
// 0.05 + k y. The band's halves (|y| < 1 cm, sampled at |y| = 1.25 ... 8.75 mm) have their
// highest points at y = -1.25 and 8.75 mm, 1 cm apart: the measured slope is k (taken over the
// halves' 1 cm). k = 1.5 (56 deg) is steeper than
// max_cross_slope (1, 45 deg): a ball's flank; k = 0.5 is held. 0 = off.
TEST(SteepGraspSurface, ASurfaceSlopingAcrossTheClosingLineIsLeftOut) {
  auto roof = [](float k) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = -60; i < 60; ++i)
      for (int j = -60; j < 60; ++j) {
        const float x = 0.00125f + 0.0025f * i, y = 0.00125f + 0.0025f * j;
        const bool on = x >= -0.02f && x < 0.02f && std::abs(y) < 0.015f;
        pts.emplace_back(x, y, on ? 0.05f + k * y : 0.0f);
      }
    return pts;
  };
  const CenteringParameters p;
  const FingerCheck steep = checkFingers(roof(1.5f), graspAt(0.0, 0.05), 0.05, p);
  EXPECT_EQ(steep.outcome, FingerOutcome::kSteep);
  EXPECT_NEAR(steep.cross_slope, 1.5, 1e-4);
  const FingerCheck gentle = checkFingers(roof(0.5f), graspAt(0.0, 0.05), 0.05, p);
  EXPECT_EQ(gentle.outcome, FingerOutcome::kClear);
  EXPECT_NEAR(gentle.cross_slope, 0.5, 1e-4);
  // A flat top: 0; the table beside the block is not the grasped surface.
  EXPECT_NEAR(checkFingers(roof(0.0f), graspAt(0.0, 0.05), 0.05, p).cross_slope, 0.0, 1e-6);
  // Points seen lower in one half (a side wall under an edge, every 5 mm from 1 to 4.5 cm high
  // at y = 3.75 mm) leave its highest point, the flat top: 0 (a mean would say 1.5).
  std::vector<Eigen::Vector3f> wall = roof(0.0f);
  for (float x = -0.00875f; x < 0.01f; x += 0.0025f)
    for (float z = 0.01f; z < 0.046f; z += 0.005f) wall.emplace_back(x, 0.00375f, z);
  EXPECT_NEAR(checkFingers(wall, graspAt(0.0, 0.05), 0.05, p).cross_slope, 0.0, 1e-6);
  CenteringParameters off = p;
  off.max_cross_slope = 0.0;
  EXPECT_EQ(checkFingers(roof(1.5f), graspAt(0.0, 0.05), 0.05, off).outcome, FingerOutcome::kClear);
}
