// Physics grasp judge: each outcome on a scene built by hand, gripper files, determinism.
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/grasp_judge.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace haf_grasp;
using namespace haf_grasp::sim;

namespace {

GripperParameters generic() { return loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml"); }

SceneObject box(int id, const Eigen::Vector3d& half, const Eigen::Vector3d& xy, double mass = 0.1) {
  SceneObject o;
  o.id = id;
  o.model = std::make_shared<const ObjectModel>(makeBoxModel("box" + std::to_string(id), half, mass));
  o.pose.translation() = Eigen::Vector3d(xy.x(), xy.y(), half.z());
  return o;
}

Scene sceneWith(std::vector<SceneObject> objects) {
  Scene s;
  s.objects = std::move(objects);
  return s;
}

Grasp topGrasp(const Eigen::Vector3d& centre, const Eigen::Vector3d& closing = Eigen::Vector3d::UnitX()) {
  Grasp g;
  g.center = centre;
  g.approach = Eigen::Vector3d(0, 0, -1);
  g.closing = closing;
  g.opening_width = 0.08;
  return g;
}

}  // namespace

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
  EXPECT_LT(r.final_opening, 0.002);
}

TEST(SimJudge, FingerHittingTallNeighbourIsApproachCollision) {
  const Scene s = sceneWith({box(0, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero()),
                             box(1, Eigen::Vector3d(0.02, 0.04, 0.1), Eigen::Vector3d(0.066, 0, 0))});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "approach_collision");
  EXPECT_EQ(r.collision_with, "object 1");
  // Closing across the other axis clears the neighbour.
  EXPECT_EQ(toString(GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d::UnitY())).outcome),
            "success");
}

TEST(SimJudge, BoxWiderThanOpeningFails) {
  const Scene s = sceneWith({box(0, Eigen::Vector3d(0.06, 0.06, 0.03), Eigen::Vector3d::Zero())});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.06)));
  EXPECT_NE(r.outcome, GraspOutcome::kSuccess) << toString(r.outcome);
  // The same box is graspable by a gripper that opens wide enough.
  GripperParameters wide = generic();
  wide.max_opening = 0.14;
  wide.palm_width = 0.18;
  Grasp g = topGrasp(Eigen::Vector3d(0, 0, 0.06));
  g.opening_width = 0.14;
  EXPECT_EQ(toString(GraspJudge(wide).judge(s, g).outcome), "success");
}

TEST(SimJudge, WeakGripOnHeavyBoxSlips) {
  GripperParameters weak = generic();
  weak.closing_force = 0.5;
  const Scene s = sceneWith({box(0, Eigen::Vector3d::Constant(0.025), Eigen::Vector3d::Zero(), 1.0)});
  const JudgeResult r = GraspJudge(weak).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "slipped");
  EXPECT_EQ(r.touched_ids, std::vector<int>{0});
}

TEST(SimJudge, TwoObjectsAtOnceCountAsSuccess) {
  const Scene s = sceneWith({box(0, Eigen::Vector3d(0.015, 0.02, 0.025), Eigen::Vector3d(-0.0152, 0, 0)),
                             box(1, Eigen::Vector3d(0.015, 0.02, 0.025), Eigen::Vector3d(0.0152, 0, 0))});
  const JudgeResult r = GraspJudge(generic()).judge(s, topGrasp(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(toString(r.outcome), "success");
  EXPECT_EQ(r.held_ids, (std::vector<int>{0, 1}));
}

TEST(SimJudge, SameInputsSameResult) {
  const Scene s = sceneWith({box(0, Eigen::Vector3d(0.02, 0.03, 0.04), Eigen::Vector3d(0.01, 0, 0)),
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

TEST(SimJudge, ShippedGrippersLoadAndBadFilesAreNamed) {
  for (const char* name : {"generic_8cm", "pr2", "hand_prosthesis"}) {
    const GripperParameters g = loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/" + name + ".yaml");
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

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
