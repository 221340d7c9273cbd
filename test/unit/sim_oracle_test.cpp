// Calibration suite (haf_sim oracle): the narrowest-direction geometry on hand-computed
// footprints, the oracle grasp of known boxes, the suite on shared YCB objects, the negative
// oracles, the JSON fields, determinism over threads, and the CLI's bad-input handling.
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/oracle.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace haf_grasp;
using namespace haf_grasp::sim;

namespace {

GripperParameters generic() {
  return loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml");
}

std::vector<Eigen::Vector2d> rotated(std::vector<Eigen::Vector2d> pts, double angle,
                                     const Eigen::Vector2d& shift) {
  const Eigen::Rotation2Dd r(angle);
  for (auto& p : pts) p = r * p + shift;
  return pts;
}

/// Angle between two directions modulo pi [rad].
double axisAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

SceneObject boxAt(const Eigen::Vector3d& half, double yaw, const Eigen::Vector2d& xy) {
  SceneObject o;
  o.id = 0;
  o.model = std::make_shared<const ObjectModel>(makeBoxModel("test_box", half, 0.2));
  o.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  o.pose.translation() = Eigen::Vector3d(xy.x(), xy.y(), half.z());
  return o;
}

std::vector<std::shared_ptr<const ObjectModel>> ycb(const std::vector<std::string>& names) {
  const std::string dir = std::string(HAF_SHARED_DIR) + "/data/objects/ycb";
  std::vector<std::shared_ptr<const ObjectModel>> out;
  for (const auto& m : loadObjectFolder(dir))
    if (std::find(names.begin(), names.end(), m.name) != names.end())
      out.push_back(std::make_shared<const ObjectModel>(m));
  return out;
}

struct CliRun {
  int status = 0;
  std::string output;
};

CliRun run(const std::string& args) {
  const test::CommandResult r = test::runCommandMerged(std::string(HAF_SIM_BIN) + " " + args);
  return {r.code, r.out};
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(OracleGeometry, RotatedRectangleGivesItsShortAxis) {
  // 10 x 4 cm rectangle, long axis at 30 deg, with interior and repeated points.
  std::vector<Eigen::Vector2d> pts = {{-0.05, -0.02}, {0.05, -0.02}, {0.05, 0.02}, {-0.05, 0.02},
                                      {0.0, 0.0},     {0.01, 0.01},  {0.05, 0.02}, {0.0, -0.02}};
  const auto nd = narrowestDirection(rotated(pts, kPi / 6, Eigen::Vector2d(0.3, -0.1)));
  EXPECT_NEAR(nd.width, 0.04, 1e-12);
  // The short axis is the rectangle's y axis rotated by 30 deg: 120 deg, (-1/2, sqrt(3)/2).
  EXPECT_NEAR(nd.direction.x(), -0.5, 1e-9);
  EXPECT_NEAR(nd.direction.y(), std::sqrt(3.0) / 2, 1e-9);
}

TEST(OracleGeometry, SquareGivesASideNotTheDiagonal) {
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}, {0.025, 0.025}};
  const double yaw = 20.0 * kPi / 180.0;
  const auto nd = narrowestDirection(rotated(pts, yaw, Eigen::Vector2d::Zero()));
  EXPECT_NEAR(nd.width, 0.05, 1e-12);  // the diagonal would be 0.0707
  const double to_side =
      std::min(axisAngle(nd.direction, Eigen::Vector2d(std::cos(yaw), std::sin(yaw))),
               axisAngle(nd.direction, Eigen::Vector2d(-std::sin(yaw), std::cos(yaw))));
  EXPECT_LT(to_side, 1e-9);
  EXPECT_GE(nd.direction.y(), 0.0);  // canonical sign: angle in [0, pi)
}

TEST(OracleGeometry, TriangleIsNarrowestAcrossItsHypotenuse) {
  // Right triangle with legs 6 and 3 cm: heights 3 cm (over the 6 cm leg), 6 cm (over the
  // 3 cm leg) and 6*3/sqrt(45) = 2.683 cm over the hypotenuse, whose normal is (1, 2)/sqrt(5).
  const auto nd = narrowestDirection({{0, 0}, {0.06, 0}, {0, 0.03}, {0.01, 0.01}});
  EXPECT_NEAR(nd.width, 0.06 * 0.03 / std::sqrt(0.06 * 0.06 + 0.03 * 0.03), 1e-12);
  EXPECT_NEAR(nd.direction.x(), 1 / std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(nd.direction.y(), 2 / std::sqrt(5.0), 1e-9);
}

TEST(OracleGeometry, DegenerateAndBadFootprints) {
  const auto line = narrowestDirection({{0, 0}, {0.1, 0}, {0.05, 0}});
  EXPECT_NEAR(line.width, 0.0, 1e-15);
  EXPECT_LT(axisAngle(line.direction, Eigen::Vector2d::UnitY()), 1e-12);
  EXPECT_THROW(narrowestDirection({}), SimError);
  EXPECT_THROW(narrowestDirection({{0, 0}, {NAN, 0}}), SimError);
  EXPECT_EQ(convexHull2d({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}}).size(), 4u);
}

TEST(OracleGrasp, KnownBoxCentreDepthAndClosing) {
  // 10 x 4 x 8 cm box at (0.1, -0.05), yawed 30 deg: centre over its middle 3 cm below the top,
  // closing across the 4 cm side.
  const SceneObject box =
      boxAt(Eigen::Vector3d(0.05, 0.02, 0.04), kPi / 6, Eigen::Vector2d(0.1, -0.05));
  const OracleGrasp g = oracleTopGrasp(box, generic());
  EXPECT_TRUE(g.graspable);
  EXPECT_NEAR(g.narrowest_width, 0.04, 1e-9);
  EXPECT_NEAR(g.height, 0.08, 1e-9);
  EXPECT_NEAR(g.depth, 0.03, 1e-12);
  EXPECT_TRUE(g.grasp.center.isApprox(Eigen::Vector3d(0.1, -0.05, 0.05), 1e-9))
      << g.grasp.center.transpose();
  EXPECT_TRUE(g.grasp.approach.isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_NEAR(g.grasp.closing.x(), -0.5, 1e-9);
  EXPECT_NEAR(g.grasp.closing.y(), std::sqrt(3.0) / 2, 1e-9);
  EXPECT_NEAR(g.grasp.opening_width, 0.08, 1e-12);
  EXPECT_NEAR(g.extent_plus, 0.02, 1e-9);
  EXPECT_NEAR(g.side_extent, 0.05, 1e-9);
  // A 2.5 cm high box: depth = height - 1 cm.
  const OracleGrasp low = oracleTopGrasp(
      boxAt(Eigen::Vector3d(0.03, 0.02, 0.0125), 0, Eigen::Vector2d::Zero()), generic());
  EXPECT_NEAR(low.depth, 0.015, 1e-9);
  EXPECT_NEAR(low.grasp.center.z(), 0.01, 1e-9);
  EXPECT_LT(axisAngle(low.grasp.closing.head<2>(), Eigen::Vector2d::UnitY()), 1e-9);
}

TEST(OracleGrasp, OffCentreCentroidMovesToTheMiddleOfTheStrip) {
  // A prism 4 cm high over the right triangle (0, 0), (0.2, 0), (0, 0.075): narrowest across
  // the hypotenuse, h = 0.2 * 0.075 / sqrt(0.2^2 + 0.075^2) = 7.02 cm. The centroid lies h/3
  // from the hypotenuse and 2h/3 = 4.68 cm > 4 cm from the far corner, so a finger would land
  // on the object; the centre moves h/6 towards the corner, leaving h/2 = 3.51 cm on each side.
  std::vector<Eigen::Vector3d> corners;
  for (double z : {0.0, 0.04})
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.2, 0), Eigen::Vector2d(0, 0.075)})
      corners.emplace_back(p.x(), p.y(), z);
  SceneObject prism;
  prism.model =
      std::make_shared<const ObjectModel>(makeMeshModel("prism", "test", convexHull(corners), 0.1));
  // Source-mesh point p lands at p + (0.1, 0.2, 0): the pose undoes the model's recentring.
  prism.pose.translation() = Eigen::Vector3d(0.1, 0.2, 0.0) - prism.model->mesh_offset;
  const double h = 0.2 * 0.075 / std::hypot(0.2, 0.075);
  const OracleGrasp g = oracleTopGrasp(prism, generic());
  EXPECT_TRUE(g.graspable);
  EXPECT_NEAR(g.narrowest_width, h, 1e-9);
  EXPECT_NEAR(std::abs(g.centre_shift), h / 6, 1e-6);
  EXPECT_NEAR(g.extent_minus, h / 2, 1e-6);
  EXPECT_NEAR(g.extent_plus, h / 2, 1e-6);
  // The centre is on the line from the right-angle corner to the hypotenuse, h/2 from it.
  const Eigen::Vector2d n(0.075, 0.2);
  const Eigen::Vector2d corner(0.1, 0.2);
  EXPECT_NEAR(std::abs((g.grasp.center.head<2>() - corner).dot(n.normalized())), h / 2, 1e-6);
  EXPECT_NEAR(g.grasp.center.z(), 0.04 - 0.03, 1e-9);
}

TEST(OracleGrasp, BoxWiderThanTheOpeningIsUngraspable) {
  const OracleGrasp g = oracleTopGrasp(
      boxAt(Eigen::Vector3d(0.05, 0.045, 0.03), 0.4, Eigen::Vector2d::Zero()), generic());
  EXPECT_NEAR(g.narrowest_width, 0.09, 1e-9);
  EXPECT_FALSE(g.graspable);
  const OracleGrasp fits = oracleTopGrasp(
      boxAt(Eigen::Vector3d(0.05, 0.039, 0.03), 0.4, Eigen::Vector2d::Zero()), generic());
  EXPECT_TRUE(fits.graspable);
}

// Written for the MuJoCo judge (issue 13).
TEST(OracleGrasp, MarginalWhenAPerturbedFingerCanReachTheObject) {
  // A 5 x 8 x 6 cm box across its 5 cm side, unrotated: hull corners at (+-25, +-40) mm from
  // the centre, depth 30 mm, perturbations 3 deg / 2 mm:
  // reach = 25 cos 3deg + 40 sin 3deg + 30 sin 3deg + sqrt(2) 2 = 24.966 + 2.093 + 1.570 + 2.828
  // mm.
  const OracleGrasp g = oracleTopGrasp(
      boxAt(Eigen::Vector3d(0.025, 0.04, 0.03), 0, Eigen::Vector2d::Zero()), generic());
  EXPECT_NEAR(g.perturbed_reach, 0.031457, 2e-5);
  EXPECT_FALSE(g.marginal);  // 31.5 mm < 40 mm: no perturbation puts a finger on it
  // 77 x 80 mm (1.5 mm clearance per side): reach 38.45 + 2.09 + 1.57 + 2.83 > 40 mm.
  const OracleGrasp tight = oracleTopGrasp(
      boxAt(Eigen::Vector3d(0.0385, 0.04, 0.03), 0, Eigen::Vector2d::Zero()), generic());
  EXPECT_TRUE(tight.graspable);
  EXPECT_TRUE(tight.marginal);
  // Ungraspable is never marginal.
  EXPECT_FALSE(oracleTopGrasp(boxAt(Eigen::Vector3d(0.05, 0.045, 0.03), 0, Eigen::Vector2d::Zero()),
                              generic())
                   .marginal);
}

TEST(OracleSuite, FiveSharedYcbShapesAreGrasped) {
  // Box, cylinder-like cup, sphere-like ball, a wide cup standing in for a mug (the shared set
  // has no 025_mug), flat tool.
  const std::vector<std::string> names = {"009_gelatin_box", "065-b_cups", "057_racquetball",
                                          "065-e_cups", "042_adjustable_wrench"};
  const auto objects = ycb(names);
  ASSERT_EQ(objects.size(), names.size()) << "shared YCB objects missing under " << HAF_SHARED_DIR;
  OracleParameters p;
  p.poses = 2;
  p.seed = 3;
  p.perturbations = 0;
  p.wide_boxes = 0;
  const OracleReport r = runOracle(objects, generic(), p);
  ASSERT_EQ(r.cases.size(), 10u);
  for (const auto& c : r.cases) {
    ASSERT_TRUE(c.error.empty()) << c.object << ": " << c.error;
    EXPECT_TRUE(c.oracle.graspable)
        << c.object << " pose " << c.pose_index << " width " << c.oracle.narrowest_width;
    EXPECT_TRUE(c.success()) << c.object << " pose " << c.pose_index << ": "
                             << toString(c.real.result.outcome);
  }
  EXPECT_EQ(r.summary.successes, r.summary.graspable);
}

TEST(OracleSuite, NegativeOraclesFailTheRightWayAndThreadsDoNotMatter) {
  OracleParameters p;
  p.poses = 1;
  p.seed = 5;
  p.perturbations = 1;
  p.wide_boxes = 3;
  p.threads = 2;
  const auto objects = oracleObjects("procedural:box,cylinder,mug", 1, 11);
  ASSERT_EQ(objects.size(), 3u);
  const OracleReport r = runOracle(objects, generic(), p);
  int tall = 0;
  for (const auto& c : r.cases) {
    ASSERT_TRUE(c.error.empty()) << c.error;
    EXPECT_TRUE(c.beside.trial.attempted);
    EXPECT_EQ(c.beside.trial.result.outcome, GraspOutcome::kEmpty) << c.object;
    if (c.tall.trial.attempted) {
      ++tall;
      EXPECT_EQ(c.tall.trial.result.outcome, GraspOutcome::kApproachCollision) << c.object;
      EXPECT_EQ(c.tall.trial.result.collision_with, "object 1") << c.object;
    }
  }
  ASSERT_EQ(r.wide_boxes.size(), 3u);
  for (const auto& n : r.wide_boxes) {
    EXPECT_EQ(n.trial.result.outcome, GraspOutcome::kApproachCollision) << n.object;
    EXPECT_EQ(n.trial.result.collision_with, "object 0") << n.object;
  }
  EXPECT_EQ(r.summary.beside_right, 3);
  EXPECT_EQ(r.summary.wide_right, 3);
  EXPECT_EQ(r.summary.tall_right, tall);
  EXPECT_EQ(r.summary.negatives_right, r.summary.negatives);

  p.threads = 1;
  const OracleReport r1 = runOracle(objects, generic(), p);
  auto strip = [](const std::string& text) {
    nlohmann::json j = nlohmann::json::parse(text);
    j.erase("wall_time_s");
    j["parameters"].erase("threads");
    return j;
  };
  EXPECT_EQ(strip(oracleJson(r)), strip(oracleJson(r1)));
}

TEST(OracleSuite, JsonHasTheDocumentedFields) {
  OracleParameters p;
  p.poses = 2;
  p.perturbations = 5;
  p.wide_boxes = 1;
  const OracleReport r = runOracle(oracleObjects("procedural:box", 1, 2), generic(), p);
  const nlohmann::json j = nlohmann::json::parse(oracleJson(r));
  for (const char* k :
       {"poses", "seed", "gripper", "max_opening", "real_force", "strong_force", "perturbations",
        "perturb_translation", "perturb_rotation_deg", "ejection_distance"})
    EXPECT_TRUE(j["parameters"].contains(k)) << k;
  EXPECT_DOUBLE_EQ(j["parameters"]["strong_force"].get<double>(),
                   2 * j["parameters"]["real_force"].get<double>());
  const auto& s = j["summary"];
  for (const char* k :
       {"objects", "cases", "graspable", "ungraspable", "successes", "success_rate", "failures",
        "consistency", "strong_force", "ejections_real_force", "negative_oracles"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_TRUE(s["strong_force"].contains("ejections"));
  EXPECT_TRUE(s["strong_force"].contains("ejection_measured"));
  for (const char* k :
       {"beside_empty", "wide_box_approach_collision", "tall_neighbour_approach_collision"})
    EXPECT_TRUE(s["negative_oracles"].contains(k)) << k;
  ASSERT_EQ(j["cases"].size(), 2u);
  int successes = 0, graspable = 0;
  for (const auto& c : j["cases"]) {
    for (const char* k : {"object", "source", "pose_index", "scene_seed", "graspable",
                          "narrowest_width", "height", "depth", "grasp", "result", "perturbed",
                          "consistent", "strong", "negative_beside", "negative_tall_neighbour"})
      EXPECT_TRUE(c.contains(k)) << k;
    if (c["graspable"].get<bool>()) {
      ++graspable;
      EXPECT_EQ(c["perturbed"].size(), 5u);
    } else {
      EXPECT_EQ(c["result"], "not_attempted");
    }
    successes += c["result"] == "success";
  }
  EXPECT_EQ(s["graspable"].get<int>(), graspable);
  EXPECT_EQ(s["successes"].get<int>(), successes);
  EXPECT_EQ(j["negative_wide_boxes"].size(), 1u);
}

TEST(OracleCli, BadInputGivesOneLineAndDistinctExitCodes) {
  CliRun r = run("oracle --objects /nonexistent/objects_dir --poses 1");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kIo)) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/objects_dir"), std::string::npos) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  const int missing_dir = r.status;

  r = run("oracle --objects procedural --poses 0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--poses"), std::string::npos) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  const int zero_poses = r.status;

  r = run("oracle --objects procedural --gripper no_such_hand");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kBadInput)) << r.output;
  EXPECT_NE(r.output.find("unknown gripper 'no_such_hand'"), std::string::npos) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(missing_dir, zero_poses);
  EXPECT_NE(zero_poses, r.status);
  EXPECT_NE(missing_dir, r.status);

  r = run("oracle --objects procedural --poses two");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
}

TEST(OracleCli, WritesTheReport) {
  const std::string out = std::string(::testing::TempDir()) + "/oracle_cli.json";
  std::remove(out.c_str());
  const CliRun r = run(
      "oracle --objects procedural:sphere --per-kind 1 --poses 1 --gripper pr2 --seed 4 --out " +
      out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("negative oracles right"), std::string::npos) << r.output;
  std::ifstream in(out);
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["parameters"]["gripper"], "pr2");
  EXPECT_EQ(j["cases"].size(), 1u);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
