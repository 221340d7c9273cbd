// Physics grasp judge: each outcome on a scene built by hand, gripper files, determinism.
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/grasp_judge.hpp"
#include "haf_grasp/sim/physics.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cmath>
#include <fstream>

using namespace haf_grasp;
using namespace haf_grasp::sim;

namespace {

GripperParameters generic() {
  return loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml");
}

SceneObject box(int id, const Eigen::Vector3d& half, const Eigen::Vector3d& xy, double mass = 0.1) {
  SceneObject o;
  o.id = id;
  o.model =
      std::make_shared<const ObjectModel>(makeBoxModel("box" + std::to_string(id), half, mass));
  o.pose.translation() = Eigen::Vector3d(xy.x(), xy.y(), half.z());
  return o;
}

Scene sceneWith(std::vector<SceneObject> objects) {
  Scene s;
  s.objects = std::move(objects);
  return s;
}

Grasp topGrasp(const Eigen::Vector3d& centre,
               const Eigen::Vector3d& closing = Eigen::Vector3d::UnitX()) {
  Grasp g;
  g.center = centre;
  g.approach = Eigen::Vector3d(0, 0, -1);
  g.closing = closing;
  g.opening_width = 0.08;
  return g;
}

std::string sharedYcb() { return std::string(HAF_SHARED_DIR) + "/data/objects/ycb"; }

/// @p model alone on the table, dropped from @p orientation and settled.
Scene settledAlone(const ObjectModel& model,
                   const Eigen::Matrix3d& orientation = Eigen::Matrix3d::Identity()) {
  Scene s;
  SceneObject o;
  o.model = std::make_shared<const ObjectModel>(model);
  o.pose.linear() = orientation;
  Eigen::Vector3d lowest = Eigen::Vector3d::Constant(1.0);
  for (const auto& part : model.convex_parts)
    for (const auto& v : part) lowest = lowest.cwiseMin(orientation * v);
  o.pose.translation() = Eigen::Vector3d(0, 0, -lowest.z() + 0.002);
  s.objects.push_back(o);
  settleScene(s, SceneParameters{});
  return s;
}

/// The oracle top grasp of a lone settled object: centre over the horizontal centroid of its
/// collision vertices, closing along the narrowest horizontal direction (1 degree steps),
/// depth min(3 cm, height - 1 cm) below the top. @p width receives the narrowest extent.
Grasp oracleTopGrasp(const Scene& s, double* width) {
  std::vector<Eigen::Vector3d> points;
  for (const auto& part : s.objects[0].model->convex_parts)
    for (const auto& v : part) points.push_back(s.objects[0].pose * v);
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double top = 0.0;
  for (const auto& p : points) {
    centroid += p.head<2>() / static_cast<double>(points.size());
    top = std::max(top, p.z());
  }
  double best = 1e9, best_angle = 0.0;
  for (int a = 0; a < 180; ++a) {
    const Eigen::Vector2d u(std::cos(a * kPi / 180), std::sin(a * kPi / 180));
    double lo = 1e9, hi = -1e9;
    for (const auto& p : points) {
      lo = std::min(lo, u.dot(p.head<2>()));
      hi = std::max(hi, u.dot(p.head<2>()));
    }
    if (hi - lo < best) {
      best = hi - lo;
      best_angle = a * kPi / 180;
    }
  }
  *width = best;
  Grasp g = topGrasp(Eigen::Vector3d(centroid.x(), centroid.y(), top - std::min(0.03, top - 0.01)),
                     Eigen::Vector3d(std::cos(best_angle), std::sin(best_angle), 0));
  g.opening_width = 0.0;  // fully open
  return g;
}

// A 5 cm cube resting on the table at the origin, faces along the world axes.
Scene cubeScene() {
  Scene s = sceneWith({box(0, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero())});
  s.type = SceneType::kSingle;
  return s;
}

}  // namespace

TEST(SimJudge, OracleTopGraspsOnFiveYcbShapesSucceedAndBesideIsEmpty) {
  struct stat st;
  ASSERT_EQ(::stat((sharedYcb() + "/masses.tsv").c_str(), &st), 0)
      << "shared YCB objects needed: " << sharedYcb();
  const auto models = loadObjectFolder(sharedYcb());
  auto find = [&](const std::string& name) {
    for (const auto& m : models)
      if (m.name == name) return m;
    throw std::runtime_error("no " + name);
  };
  const Eigen::Matrix3d on_side =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const std::pair<std::string, Eigen::Matrix3d> cases[] = {
      {"009_gelatin_box", Eigen::Matrix3d::Identity()},        // box
      {"007_tuna_fish_can", on_side},                          // cylinder, lying on its side
      {"056_tennis_ball", Eigen::Matrix3d::Identity()},        // sphere-like
      {"065-a_cups", Eigen::Matrix3d::Identity()},             // a cup (the set has no handled mug)
      {"044_flat_screwdriver", Eigen::Matrix3d::Identity()}};  // flat tool
  const GraspJudge judge(generic());
  for (const auto& [name, orientation] : cases) {
    const Scene s = settledAlone(find(name), orientation);
    double width = 0.0;
    const Grasp g = oracleTopGrasp(s, &width);
    ASSERT_LT(width, generic().max_opening) << name << " is not graspable in this pose";
    const JudgeResult r = judge.judge(s, g);
    EXPECT_EQ(toString(r.outcome), "success") << name;
    EXPECT_EQ(r.held_ids, std::vector<int>{0}) << name;
    EXPECT_NEAR(r.final_opening, width, 0.006) << name << ": the pads stopped on the object";
    // 10 cm beside the object along the closing direction (its narrowest, < 8 cm): the near
    // finger passes 1 cm or more outside it and closes away from it.
    Grasp beside = g;
    beside.center += 0.10 * g.closing.normalized();
    EXPECT_EQ(toString(judge.judge(s, beside).outcome), "empty") << name;
  }
}

TEST(SimJudge, CentredTopGraspOnCubeSucceeds) {
  const Scene s = sceneWith({box(3, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero())});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "success");
  EXPECT_EQ(r.held_ids, std::vector<int>{3});
  EXPECT_NEAR(r.final_opening, 0.05, 0.004);  // the fingers stopped on the cube faces
  EXPECT_GT(r.insertion, 0.02);               // the fingers reached down the sides
}

TEST(SimJudge, GraspAwayFromObjectsIsEmpty) {
  const Scene s = sceneWith({box(0, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero())});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0.0, 0.15, 0.05)));
  EXPECT_EQ(toString(r.outcome), "empty");
  EXPECT_TRUE(r.held_ids.empty());
  EXPECT_LT(r.final_opening, 0.004);
}

TEST(SimJudge, FingerHittingTallNeighbourIsApproachCollision) {
  const Scene s =
      sceneWith({box(0, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero()),
                 box(1, Eigen::Vector3d(0.02, 0.04, 0.1), Eigen::Vector3d(0.066, 0, 0))});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "approach_collision");
  EXPECT_EQ(r.collision_with, "object 1");
  // Closing across the other axis clears the neighbour.
  EXPECT_EQ(toString(GraspJudge(generic())
                         .judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::UnitY()))
                         .outcome),
            "success");
}

TEST(SimJudge, AcrossBoxWiderThanOpeningIsApproachCollision) {
  const Scene s = sceneWith({box(0, Eigen::Vector3d(0.06, 0.06, 0.03), Eigen::Vector3d::Zero())});
  // Centre 3 cm below the top: the open fingers land on the 12 cm wide top face.
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.03)));
  EXPECT_EQ(toString(r.outcome), "approach_collision");
  EXPECT_EQ(r.collision_with, "object 0");
  // The same box is graspable by a gripper that opens wide enough.
  GripperParameters wide = generic();
  wide.max_opening = 0.14;
  wide.palm_width = 0.18;
  Grasp g = topGrasp(Eigen::Vector3d(0, 0, 0.03));
  g.opening_width = 0.14;
  EXPECT_EQ(toString(GraspJudge(wide).judge(s, g).outcome), "success");
}

TEST(SimJudge, WeakGripOnHeavyBoxSlips) {
  GripperParameters weak = generic();
  weak.closing_force = 0.5;
  const Scene s =
      sceneWith({box(0, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero(), 1.0)});
  const JudgeResult r = GraspJudge(weak).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "slipped");
  EXPECT_EQ(r.touched_ids, std::vector<int>{0});
}

TEST(SimJudge, TwoObjectsAtOnceCountAsSuccess) {
  const Scene s =
      sceneWith({box(0, Eigen::Vector3d(0.015, 0.02, 0.025), Eigen::Vector3d(-0.0152, 0, 0)),
                 box(1, Eigen::Vector3d(0.015, 0.02, 0.025), Eigen::Vector3d(0.0152, 0, 0))});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "success");
  EXPECT_EQ(r.held_ids, (std::vector<int>{0, 1}));
}

TEST(SimJudge, SameInputsSameResult) {
  const Scene s =
      sceneWith({box(0, Eigen::Vector3d(0.02, 0.03, 0.04), Eigen::Vector3d(0.01, 0, 0)),
                 box(1, Eigen::Vector3d::Constant(0.02), Eigen::Vector3d(-0.1, 0.05, 0))});
  Grasp g = topGrasp(Eigen::Vector3d(0.012, 0.004, 0.08), Eigen::Vector3d(1, 0.2, 0));
  const JudgeResult a = GraspJudge(generic()).judge(s, g);
  const JudgeResult b = GraspJudge(generic()).judge(s, g);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.held_ids, b.held_ids);
  EXPECT_EQ(a.sim_steps, b.sim_steps);
  EXPECT_EQ(a.final_opening, b.final_opening);  // bit-identical
  EXPECT_EQ(a.insertion, b.insertion);
}

TEST(SimJudge, SameSeedSameSceneSameOutcomes) {
  SceneParameters p;
  p.type = SceneType::kPile;
  p.num_objects = 4;
  const Scene a = generateScene(ObjectSet::fromSpec("procedural:box,cylinder,sphere"), p, 3);
  const Scene b = generateScene(ObjectSet::fromSpec("procedural:box,cylinder,sphere"), p, 3);
  ASSERT_EQ(sceneToJson(a), sceneToJson(b));
  const GraspJudge judge(generic());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Grasp g = topGrasp(a.objects[i].pose.translation());
    Scene after_a, after_b;
    const JudgeResult ra = judge.judge(a, g, &after_a);
    const JudgeResult rb = judge.judge(b, g, &after_b);
    EXPECT_EQ(ra.outcome, rb.outcome);
    EXPECT_EQ(ra.held_ids, rb.held_ids);
    EXPECT_EQ(ra.sim_steps, rb.sim_steps);
    EXPECT_EQ(ra.final_opening, rb.final_opening);  // bit-identical
    EXPECT_EQ(sceneToJson(after_a), sceneToJson(after_b));
  }
}

TEST(SimJudge, PushedStaysPushed) {
  // A 3 cm ball beside the grasp centre, overlapping only the edge of finger 0's pad: closing
  // pushes it out of the fingers' path (+x, +y), both fingers reach their stops, nothing is held.
  std::vector<Eigen::Vector3d> sphere;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j < 24; ++j) {
      const double th = kPi * i / 12, ph = 2 * kPi * j / 24;
      sphere.emplace_back(0.015 * std::sin(th) * std::cos(ph), 0.015 * std::sin(th) * std::sin(ph),
                          0.015 * std::cos(th));
    }
  SceneObject ball;
  ball.model = std::make_shared<const ObjectModel>(
      makeMeshModel("ball", "test:ball", convexHull(sphere), 0.05));
  ball.pose.translation() = Eigen::Vector3d(-0.022, 0.02, 0.015);
  const Scene s = sceneWith({ball});
  Scene after;
  const JudgeResult r =
      GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.03)), &after);
  EXPECT_EQ(toString(r.outcome), "empty");
  EXPECT_TRUE(r.touched_ids.empty());  // pushed clear of the pads
  ASSERT_EQ(after.objects.size(), 1u);
  const Eigen::Vector3d moved =
      after.objects[0].pose.translation() - s.objects[0].pose.translation();
  EXPECT_GT(moved.head<2>().norm(), 0.005) << "the ball should be where the finger pushed it";
  EXPECT_GT(after.objects[0].pose.translation().y(), 0.009 + 0.015 - 0.001)
      << "clear of the pads (|y| < 9 mm)";
  EXPECT_NEAR(after.objects[0].pose.translation().z(), 0.015, 0.002);  // on the table
  EXPECT_DOUBLE_EQ(s.objects[0].pose.translation().y(), 0.02);         // the input is untouched
  // A held object leaves the scene.
  const Scene cube = sceneWith({box(3, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero())});
  Scene cleared;
  ASSERT_EQ(toString(GraspJudge(generic())
                         .judge(cube, topGrasp(Eigen::Vector3d(0, 0, 0.05)), &cleared)
                         .outcome),
            "success");
  EXPECT_TRUE(cleared.objects.empty());
}

TEST(SimJudge, FingersClosingOnNothingMoveNothing) {
  // A 4 cm cube 10 cm beside the grasp: the fingers close through empty space, which the judge
  // does kinematically: no simulated step, the scene after is the scene before.
  const Scene s = sceneWith({box(7, Eigen::Vector3d::Constant(0.02), Eigen::Vector3d(0.1, 0, 0))});
  Scene after;
  const JudgeResult r =
      GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.03)), &after);
  EXPECT_EQ(toString(r.outcome), "empty");
  EXPECT_EQ(r.sim_steps, 0);
  EXPECT_NEAR(r.final_opening, 0.003, 1e-9);  // the pads at their closing stops
  ASSERT_EQ(after.objects.size(), 1u);
  EXPECT_TRUE(after.objects[0].pose.isApprox(s.objects[0].pose, 0.0));
}

TEST(SimPhysics, SuspendedObjectsComeBackAsTheyWere) {
  // A cube 18 cm above the table, falling: suspended, it keeps its pose and velocity aside
  // while the world steps on; resumed, it goes on from there.
  Scene s = sceneWith({box(0, Eigen::Vector3d::Constant(0.02), Eigen::Vector3d::Zero())});
  s.objects[0].pose.translation().z() = 0.2;
  PhysicsParameters p;
  PhysicsWorld world(s, p);
  world.step(50);  // 0.1 s of free fall: 4.9 cm, at 0.98 m/s
  const Eigen::Vector3d at = world.objectPose(0).translation();
  EXPECT_NEAR(at.z(), 0.2 - 0.5 * 9.81 * 0.1 * 0.1, 2e-3);
  world.suspendObjects({true});
  EXPECT_TRUE(world.suspended(0));
  world.step(200);
  EXPECT_TRUE(world.objectPose(0).translation().isApprox(at, 0.0));
  world.resumeObjects();
  EXPECT_FALSE(world.suspended(0));
  world.step(1);  // one more 2 ms step from 0.98 m/s downwards
  EXPECT_NEAR(world.objectPose(0).translation().z(), at.z() - 0.002 * 0.98, 2e-4);
}

TEST(SimPhysics, OverflowingWorldsAreBuiltAgainWithLargerBuffers) {
  std::vector<int> scales;
  const int got = withGrowingBuffers(PhysicsParameters{}, [&](const PhysicsParameters& p) {
    scales.push_back(p.buffer_scale);
    if (p.buffer_scale < 16) throw PhysicsOverflow("too small");
    return 42;
  });
  EXPECT_EQ(got, 42);
  EXPECT_EQ(scales, (std::vector<int>{1, 4, 16}));
  try {
    withGrowingBuffers(PhysicsParameters{}, [](const PhysicsParameters&) -> int {
      throw PhysicsOverflow("never enough");
    });
    FAIL() << "expected SimError";
  } catch (const PhysicsOverflow&) {
    FAIL() << "the last overflow must become a plain SimError";
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kUnsettleable);
    EXPECT_NE(std::string(e.what()).find("never enough"), std::string::npos);
  }
}

TEST(SimJudge, NonPhysicalGripperValuesAreNamed) {
  const std::string good = std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml";
  std::ifstream in(good);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::pair<std::string, std::string> cases[] = {
      {"closing_force", "-70.0"}, {"max_opening", "0.0"}, {"max_opening", "-0.01"}};
  for (const auto& [key, value] : cases) {
    std::string edited = text;
    const auto at = edited.find("\n" + key + ":");
    ASSERT_NE(at, std::string::npos) << key;
    const auto end = edited.find('\n', at + 1);
    edited.replace(at, end - at, "\n" + key + ": " + value);
    const std::string path = ::testing::TempDir() + "/nonphysical_gripper.yaml";
    std::ofstream(path) << edited;
    try {
      loadGripper(path);
      FAIL() << key << " = " << value << " accepted";
    } catch (const SimError& e) {
      EXPECT_EQ(e.code(), SimErrorCode::kBadInput);
      EXPECT_NE(std::string(e.what()).find("nonphysical_gripper.yaml"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
}

TEST(SimJudge, ShippedGrippersLoadAndBadFilesAreNamed) {
  for (const char* name : {"generic_8cm", "pr2", "hand_prosthesis"}) {
    const GripperParameters g =
        loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/" + name + ".yaml");
    EXPECT_EQ(g.name, name);
    EXPECT_GT(g.max_opening, 0.07);
    EXPECT_LT(g.max_opening, 0.11);
  }
  const std::string path = ::testing::TempDir() + "/bad_gripper.yaml";
  std::ofstream(path) << "name: bad\nmax_opening: 0.08\n";
  try {
    loadGripper(path);
    FAIL();
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("missing 'finger_width'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad_gripper.yaml"), std::string::npos) << e.what();
  }
  Grasp bad = topGrasp(Eigen::Vector3d::Zero());
  bad.closing = bad.approach;
  EXPECT_THROW(GraspJudge(generic()).judge(Scene{}, bad), SimError);
}

TEST(SimJudge, NarrowedGraspsAreExecutedWithTheirOpening) {
  // Closing along x across the 5 cm cube, centre 1.5 cm below its top. Fully open (8 cm) the
  // fingers pass beside it and lift it; opened to 4.5 cm (narrower than the cube) they come
  // down on its top 1.5 cm before the centre: an approach collision with the cube.
  const GraspJudge judge(generic());
  Grasp g = topGrasp(Eigen::Vector3d(0, 0, 0.035));
  EXPECT_EQ(judge.judge(cubeScene(), g).outcome, GraspOutcome::kSuccess);
  g.width_fraction = 0.5625;
  g.opening_width = 0.045;
  const JudgeResult narrow = judge.judge(cubeScene(), g);
  EXPECT_EQ(narrow.outcome, GraspOutcome::kApproachCollision);
  EXPECT_EQ(narrow.collision_with, "object 0");
  EXPECT_NEAR(narrow.insertion, -0.015, 0.0025);  // stopped where the fingertips meet the top
}

TEST(SimJudge, TiltedGraspsAreExecutedAlongTheirApproach) {
  // 5 mm above an empty spot of the table. Vertical: the fingertips stop above the table and
  // close on nothing (empty). Tilted 85 deg (approach almost horizontal): the 18 mm wide
  // fingers (G's y axis, now almost vertical) reach 9 mm below the centre, into the table,
  // before the hand gets there: an approach collision with the table.
  const GraspJudge judge(generic());
  Grasp g = topGrasp(Eigen::Vector3d(0.2, 0.2, 0.005));
  EXPECT_EQ(judge.judge(cubeScene(), g).outcome, GraspOutcome::kEmpty);
  const double tilt = 85.0 * kPi / 180.0;
  g.tilt = tilt;
  g.approach = Eigen::Vector3d(0, std::sin(tilt), -std::cos(tilt));  // tilted about closing (x)
  const JudgeResult tilted = judge.judge(cubeScene(), g);
  EXPECT_EQ(tilted.outcome, GraspOutcome::kApproachCollision);
  EXPECT_EQ(tilted.collision_with, "table");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
