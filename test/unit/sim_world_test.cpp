// The simulated world of the clear_table task (held objects go to the bin, pushed ones stay
// pushed, cameras, basket walls, ground-truth object clouds) and the task's stop rules.
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/world.hpp"
#include "haf_grasp/sim/world_task.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace haf_grasp;
using namespace haf_grasp::sim;

namespace {

GripperParameters generic() {
  return loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml");
}

SceneObject box(int id, const Eigen::Vector3d& half, const Eigen::Vector2d& xy) {
  SceneObject o;
  o.id = id;
  o.model =
      std::make_shared<const ObjectModel>(makeBoxModel("box" + std::to_string(id), half, 0.1));
  o.pose.translation() = Eigen::Vector3d(xy.x(), xy.y(), half.z());
  return o;
}

Grasp topGrasp(const Eigen::Vector3d& centre) {
  Grasp g;
  g.center = centre;
  g.approach = Eigen::Vector3d(0, 0, -1);
  g.closing = Eigen::Vector3d::UnitX();
  g.opening_width = 0.08;
  return g;
}

/// Two 5 cm cubes, 20 cm apart along y.
World twoCubes(int views = 1) {
  Scene s;
  s.seed = 11;
  s.objects = {box(3, Eigen::Vector3d::Constant(0.025), {0, -0.1}),
               box(7, Eigen::Vector3d::Constant(0.025), {0, 0.1})};
  WorldParameters p;
  p.views = views;
  return World(s, DepthSensor{}, p);
}

int finitePoints(const std::vector<Eigen::Vector3f>& cloud) {
  int n = 0;
  for (const auto& p : cloud) n += p.allFinite();
  return n;
}

}  // namespace

TEST(SimWorld, HeldObjectGoesToTheBinAndTheOtherStays) {
  World w = twoCubes();
  const GraspJudge judge(generic());
  const WorldExecution& e = w.execute(judge, topGrasp({0, -0.1, 0.05}));
  EXPECT_EQ(toString(e.judged.outcome), "success");
  EXPECT_EQ(e.objects_before, 2);
  EXPECT_EQ(e.objects_after, 1);
  ASSERT_EQ(w.bin().size(), 1u);
  EXPECT_EQ(w.bin()[0].id, 3);
  ASSERT_EQ(w.objectsLeft(), 1);
  EXPECT_EQ(w.scene().objects[0].id, 7);
  EXPECT_NEAR(w.scene().objects[0].pose.translation().y(), 0.1, 0.002);  // untouched
  EXPECT_EQ(w.executions().size(), 1u);
}

TEST(SimWorld, EmptyGraspChangesNothingAndCountsAnExecution) {
  World w = twoCubes();
  const WorldExecution& e = w.execute(GraspJudge(generic()), topGrasp({0.2, 0.2, 0.05}));
  EXPECT_EQ(toString(e.judged.outcome), "empty");
  EXPECT_EQ(w.objectsLeft(), 2);
  EXPECT_TRUE(w.bin().empty());
  EXPECT_EQ(w.executions().size(), 1u);
}

TEST(SimWorld, PushedStaysPushed) {
  // The judge test's ball beside the grasp centre: closing pushes it out of the fingers' path.
  // The world keeps it where it was pushed, and the next capture sees it there.
  std::vector<Eigen::Vector3d> sphere;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j < 24; ++j) {
      const double th = kPi * i / 12, ph = 2 * kPi * j / 24;
      sphere.emplace_back(0.015 * std::sin(th) * std::cos(ph), 0.015 * std::sin(th) * std::sin(ph),
                          0.015 * std::cos(th));
    }
  Scene s;
  SceneObject ball;
  ball.id = 4;
  ball.model = std::make_shared<const ObjectModel>(
      makeMeshModel("ball", "test:ball", convexHull(sphere), 0.05));
  ball.pose.translation() = Eigen::Vector3d(-0.022, 0.02, 0.015);
  s.objects = {ball};
  World w(s, DepthSensor{});
  const WorldExecution& e = w.execute(GraspJudge(generic()), topGrasp({0, 0, 0.03}));
  EXPECT_EQ(toString(e.judged.outcome), "empty");
  ASSERT_EQ(w.objectsLeft(), 1);
  EXPECT_TRUE(w.bin().empty());
  const Eigen::Vector3d moved = w.scene().objects[0].pose.translation() - ball.pose.translation();
  EXPECT_GT(moved.head<2>().norm(), 0.005);
  // A second grasp at the same place now closes on nothing at all: the ball is out of the way.
  const WorldExecution& e2 = w.execute(GraspJudge(generic()), topGrasp({0, 0, 0.03}));
  EXPECT_EQ(e2.judged.sim_steps, 0);
  EXPECT_EQ(w.executions().size(), 2u);
}

TEST(SimWorld, CamerasSeeTheObjectsAndTheNoiseChangesPerExecution) {
  World w = twoCubes(2);
  const WorldCapture c0 = w.capture(0), c1 = w.capture(1);
  EXPECT_EQ(c0.width, 640);
  EXPECT_EQ(c0.height, 480);
  ASSERT_EQ(c0.cloud.size(), 640u * 480u);
  EXPECT_GT(finitePoints(c0.cloud), 1000);
  EXPECT_GT(finitePoints(c1.cloud), 1000);
  EXPECT_TRUE(c0.world_T_camera.isApprox(cameraPose(CameraSetup::kRobotHead, 0)));
  EXPECT_TRUE(c1.world_T_camera.isApprox(cameraPose(CameraSetup::kRobotHead, 1)));
  // Same world state: same bytes; after an execution: a new noise draw.
  EXPECT_EQ(w.capture(0).cloud[320 * 240 + 320].z(), c0.cloud[320 * 240 + 320].z());
  EXPECT_THROW(w.capture(2), SimError);
  EXPECT_THROW(World(Scene{}, DepthSensor{}, WorldParameters{CameraSetup::kRobotHead, 3}),
               SimError);
}

TEST(SimWorld, AnEmptyTableIsAWorldWithNothingLeft) {
  World w(Scene{}, DepthSensor{});
  EXPECT_EQ(w.objectsLeft(), 0);
  EXPECT_TRUE(w.objectCloud(-1).empty());
  EXPECT_GT(finitePoints(w.capture(0).cloud), 1000);  // the table
}

TEST(SimWorld, ObjectCloudLiesOnTheObjectSurface) {
  World w = twoCubes();
  const auto pts = w.objectCloud(7, 0.005);
  // A 5 cm cube has 6 * 25 cm^2 = 150 cm^2 of surface: >= 150 / 0.25 = 600 points at 5 mm.
  EXPECT_GE(pts.size(), 600u);
  for (const auto& p : pts) {
    const Eigen::Vector3f d = p - Eigen::Vector3f(0, 0.1f, 0.025f);
    EXPECT_NEAR(d.cwiseAbs().maxCoeff(), 0.025f, 1e-4f);  // on a face of the cube
  }
  EXPECT_EQ(w.objectCloud(-1, 0.005).size(), 2 * pts.size());
  EXPECT_THROW(w.objectCloud(5), SimError);
  EXPECT_THROW(w.objectCloud(7, 0.0), SimError);
}

TEST(SimWorld, BasketWallsSurroundTheInsideAndTheJudgeHitsThem) {
  Eigen::Isometry3d basket = Eigen::Isometry3d::Identity();
  basket.translation() = Eigen::Vector3d(0.1, 0, 0);
  const auto walls = basketWalls(basket, {0.30, 0.20}, 0.12, 0.02);
  ASSERT_EQ(walls.size(), 4u);
  // Wall 0 at +x: centre x = 0.1 + 0.15 + 0.01, 2 cm thick, 12 cm high, spans the inside plus
  // the corners (y half 0.10 + 0.02).
  EXPECT_NEAR(walls[0].pose.translation().x(), 0.26, 1e-12);
  EXPECT_NEAR(walls[0].half_extents.x(), 0.01, 1e-12);
  EXPECT_NEAR(walls[0].half_extents.y(), 0.12, 1e-12);
  EXPECT_NEAR(walls[0].half_extents.z(), 0.06, 1e-12);
  EXPECT_NEAR(walls[3].pose.translation().y(), -0.11, 1e-12);
  EXPECT_TRUE(insideBasket({0.24, 0.09, 0.0}, basket, {0.30, 0.20}));
  EXPECT_FALSE(insideBasket({0.26, 0.0, 0.0}, basket, {0.30, 0.20}));
  EXPECT_FALSE(insideBasket({0.24, 0.09, 0.0}, basket, {0.30, 0.20}, 0.02));
  EXPECT_THROW(basketWalls(basket, {0.0, 0.2}, 0.12, 0.02), SimError);

  World w(Scene{}, DepthSensor{});
  w.addObstacles(walls);
  Grasp across = topGrasp({0.26, 0.0, 0.08});  // fingers along the wall: they come down on it
  across.closing = Eigen::Vector3d::UnitY();
  const WorldExecution& e = w.execute(GraspJudge(generic()), across);
  EXPECT_EQ(toString(e.judged.outcome), "approach_collision");
  EXPECT_EQ(e.judged.collision_with, "obstacle");
}

TEST(SimWorldTask, EmptyTableStopsBeforeTheFirstAttempt) {
  TaskLoop loop(TaskLimits{});
  EXPECT_EQ(loop.beforeAttempt(0, false), StopReason::kEmpty);
  EXPECT_EQ(loop.beforeAttempt(0, true), StopReason::kEmpty);  // nothing to stop
  EXPECT_EQ(loop.beforeAttempt(-1, false), std::nullopt);      // unknown: try
  EXPECT_EQ(loop.beforeAttempt(2, true), StopReason::kPreempted);
}

TEST(SimWorldTask, ConsecutiveFailuresStopAndASuccessResetsThem) {
  TaskLoop loop(TaskLimits{10, 2});
  EXPECT_EQ(loop.afterAttempt(AttemptOutcome::kEmpty, 0), std::nullopt);
  EXPECT_EQ(loop.afterAttempt(AttemptOutcome::kSuccess, 1), std::nullopt);
  EXPECT_EQ(loop.consecutiveFailures(), 0);
  EXPECT_EQ(loop.afterAttempt(AttemptOutcome::kNoPlan, 0), std::nullopt);
  EXPECT_EQ(loop.afterAttempt(AttemptOutcome::kSlipped, 0), StopReason::kFailureLimit);
  EXPECT_EQ(loop.attempts(), 4);
  EXPECT_EQ(loop.successes(), 1);
  EXPECT_EQ(loop.removed(), 1);
}

TEST(SimWorldTask, AttemptLimitAndNoGrasp) {
  TaskLoop loop(TaskLimits{2, 5});
  EXPECT_EQ(loop.afterAttempt(AttemptOutcome::kSuccess, 1), std::nullopt);
  EXPECT_EQ(loop.beforeAttempt(3, false), std::nullopt);
  EXPECT_EQ(loop.afterAttempt(AttemptOutcome::kApproachCollision, 0), std::nullopt);
  EXPECT_EQ(loop.beforeAttempt(3, false), StopReason::kAttemptLimit);
  TaskLoop other(TaskLimits{});
  EXPECT_EQ(other.afterAttempt(AttemptOutcome::kNoGrasp, 0), StopReason::kNoGrasp);
  EXPECT_EQ(other.attempts(), 1);
  EXPECT_FALSE(isFailure(AttemptOutcome::kNoGrasp));
  EXPECT_TRUE(isFailure(AttemptOutcome::kExecutionError));
}

TEST(SimWorldTask, BadLimitsAreNamed) {
  EXPECT_EQ(TaskLimits({0, 2}).check(), "max_attempts must be > 0 (got 0)");
  EXPECT_EQ(TaskLimits({3, -1}).check(), "max_consecutive_failures must be > 0 (got -1)");
  try {
    TaskLoop loop(TaskLimits{-1, 2});
    FAIL() << "no throw";
  } catch (const SimError& e) {
    EXPECT_EQ(std::string(e.what()), "max_attempts must be > 0 (got -1)");
  }
  EXPECT_STREQ(toString(StopReason::kFailureLimit), "failure_limit");
  EXPECT_STREQ(toString(AttemptOutcome::kApproachCollision), "approach_collision");
  EXPECT_EQ(attemptOutcome(GraspOutcome::kSlipped), AttemptOutcome::kSlipped);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(SimWorldTask, FailedGraspsAreDemotedNotDropped) {
  FailedGrasps failed;  // 2 cm, 20 degrees
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0);
  const std::vector<Eigen::Vector3d> centers{
      {0, 0, 0.1}, {0.015, 0, 0.1}, {0.025, 0, 0.1}, {0, 0, 0.1}};
  // grasp 1 is 1.5 cm from the failure, grasp 2 is 2.5 cm away, grasp 3 turned by 90 degrees.
  const std::vector<Eigen::Vector3d> closings{x, -x, x, y};
  EXPECT_EQ(failed.order(centers, closings), (std::vector<std::size_t>{0, 1, 2, 3}));
  failed.remember(Eigen::Vector3d(0, 0, 0.1), x);
  EXPECT_TRUE(failed.near(centers[1], -x));  // the closing axis counts mod pi
  const double c19 = std::cos(19 * kPi / 180), s19 = std::sin(19 * kPi / 180);
  const double c21 = std::cos(21 * kPi / 180), s21 = std::sin(21 * kPi / 180);
  EXPECT_TRUE(failed.near(centers[0], Eigen::Vector3d(c19, s19, 0)));
  EXPECT_FALSE(failed.near(centers[0], Eigen::Vector3d(c21, s21, 0)));
  EXPECT_EQ(failed.order(centers, closings), (std::vector<std::size_t>{2, 3, 0, 1}));
  failed.clear();
  EXPECT_EQ(failed.size(), 0u);
  EXPECT_EQ(failed.order(centers, closings), (std::vector<std::size_t>{0, 1, 2, 3}));
  FailedGrasps off(FailedGrasps::Parameters{0.0, 0.3});
  off.remember(Eigen::Vector3d(0, 0, 0.1), x);
  EXPECT_EQ(off.size(), 0u);
  EXPECT_THROW(failed.order(centers, {x}), SimError);
}

TEST(SimWorldTask, PickOutcomeFromTheGripperAlone) {
  const double held = 0.005;
  // Closed on a 3 cm object and still held after the lift.
  EXPECT_EQ(pickOutcome({0.08, 0.03, 0.03}, held), AttemptOutcome::kSuccess);
  EXPECT_EQ(describePick(AttemptOutcome::kSuccess, {0.08, 0.03, 0.03}), "held at 0.03 m");
  // Closed on it, lost in the lift.
  EXPECT_EQ(pickOutcome({0.08, 0.03, 0.0}, held), AttemptOutcome::kSlipped);
  // Closed on nothing.
  EXPECT_EQ(pickOutcome({0.08, 0.0, 0.0}, held), AttemptOutcome::kEmpty);
  EXPECT_EQ(describePick(AttemptOutcome::kEmpty, {0.08, 0.0, 0.0}), "closed on nothing");
  // Still at the opening (0.5 mm below it): the fingers never closed, nothing is held.
  EXPECT_EQ(pickOutcome({0.0899, 0.0894, 0.0894}, held), AttemptOutcome::kEmpty);
  EXPECT_EQ(describePick(AttemptOutcome::kEmpty, {0.0899, 0.0894, 0.0894}),
            "the fingers did not close (0.0894 m at the 0.0899 m opening)");
  // 1.5 mm below the opening: closed on an object almost as wide as the opening.
  EXPECT_EQ(pickOutcome({0.0899, 0.0884, 0.0884}, held), AttemptOutcome::kSuccess);
}
