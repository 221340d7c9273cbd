// haf_plan exit codes and JSON output.
#include "../unit/test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

using haf_grasp::test::runCommand;
using haf_grasp::test::scratchDir;
using haf_grasp::test::writeFile;

namespace {
const std::string kBin = HAF_PLAN_BIN;
const std::string kCloud = std::string(HAF_SHARED_DIR) + "/data/real_clouds/table1_kinect.pcd";
}  // namespace

TEST(HafPlanCli, UsageAndBadRobot) {
  const std::string dir = scratchDir("haf_plan_cli_test");
  EXPECT_EQ(runCommand(kBin, dir).code, 2);
  EXPECT_EQ(runCommand(kBin + " x.pcd", dir).code, 2);  // --robot missing
  const auto r = runCommand(kBin + " x.pcd --robot baxter", dir);
  EXPECT_EQ(r.code, 6);
  EXPECT_NE(r.err.find("unknown robot 'baxter'"), std::string::npos) << r.err;
  EXPECT_EQ(runCommand(kBin + " " + dir + "/missing.pcd --robot pr2", dir).code, 3);
  writeFile(dir, "garbage.pcd", "not a pcd");
  EXPECT_EQ(runCommand(kBin + " " + dir + "/garbage.pcd --robot pr2", dir).code, 4);
  writeFile(dir, "empty.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT "
            "1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  EXPECT_EQ(runCommand(kBin + " " + dir + "/empty.pcd --robot pr2", dir).code, 5);
}

TEST(HafPlanCli, PlansOnTable1Kinect) {
  ASSERT_TRUE(std::filesystem::exists(kCloud))
      << "missing " << kCloud << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  const std::string dir = scratchDir("haf_plan_cli_test");
  const auto r = runCommand(kBin + " " + kCloud + " --robot pr2", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("trajectories").at("approach").at("joint_names").size(), 7u);
  EXPECT_EQ(j.at("trajectories").at("grasp").at("joint_names").size(), 9u);  // + 2 finger joints
  EXPECT_GE(j.at("standoff").get<double>(), 0.001);
  // A grasps file that is not one.
  writeFile(dir, "bad.json", "{\"nope\": 1}");
  EXPECT_EQ(
      runCommand(kBin + " " + kCloud + " --robot pr2 --grasps " + dir + "/bad.json", dir).code, 10);
}

TEST(HafPlanCli, CenterSceneBringsAnOffCentreSceneIntoReach) {
  const std::string cloud =
      std::string(HAF_SHARED_DIR) + "/data/real_clouds/pcd8.pcd";  // objects near (0.33, 0.52) m
  ASSERT_TRUE(std::filesystem::exists(cloud))
      << "missing " << cloud << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  const std::string dir = scratchDir("haf_plan_cli_test");
  // --top 10: which of the best grasps have a collision-free gripper pose depends on the model
  // (the MuJoCo-label model's best two on pcd8 put a finger on the neighbouring bar); what this
  // test checks is the reach, before and after --center-scene.
  const auto far = runCommand(kBin + " " + cloud + " --robot kuka_lwr --top 10", dir);
  EXPECT_EQ(far.code, 11) << far.err;  // no_ik: out of reach
  EXPECT_EQ(nlohmann::json::parse(far.out).at("status"), "no_ik");
  const auto centred =
      runCommand(kBin + " " + cloud + " --robot kuka_lwr --top 10 --center-scene", dir);
  ASSERT_EQ(centred.code, 0) << centred.err;
  const auto t = nlohmann::json::parse(centred.out).at("table_from_input");
  EXPECT_NEAR(t.at(3).get<double>(), -0.33, 0.05);  // x shift
  EXPECT_NEAR(t.at(7).get<double>(), -0.52, 0.05);  // y shift
}

// Two fixed grasps on table1_kinect for the KUKA: the first (on the object at (0.27, 0.07) m) has
// IK but no collision-free joint path; the second is plannable. After
// max_path_failures_per_grasp (2) variations without an OMPL path, the planner moves on: the
// second grasp is planned within the 10 s budget. Trying all 18 variations of the first at
// planning_time 1 s each ran out of the budget (timeout, exit 4) before the fix.
TEST(HafPlanCli, AnUnreachableFirstGraspGivesWayToTheNext) {
  ASSERT_TRUE(std::filesystem::exists(kCloud))
      << "missing " << kCloud << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  const std::string dir = scratchDir("haf_plan_cli_test");
  auto grasp = [](double x, double y, double z) {
    return "{\"score\": 1, \"center\": [" + std::to_string(x) + ", " + std::to_string(y) + ", " +
           std::to_string(z) + "], \"finger_points\": [[" + std::to_string(x - 0.05) + ", " +
           std::to_string(y) + ", " + std::to_string(z) + "], [" + std::to_string(x + 0.05) + ", " +
           std::to_string(y) + ", " + std::to_string(z) +
           "]], \"approach\": [0, 0, -1], \"closing\": [1, 0, 0], \"opening_width\": 0.1}";
  };
  writeFile(dir, "two.json",
            "{\"grasps\": [" + grasp(0.2731, 0.0661, 0.0707) + ", " +
                grasp(0.1431, 0.2261, 0.1280) + "]}");
  const auto r =
      runCommand(kBin + " " + kCloud + " --robot kuka_lwr --grasps " + dir + "/two.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("grasp_index"), 1);
  int path_failures = 0;
  for (const auto& a : j.at("attempts"))
    path_failures += a.at("grasp") == 0 && a.at("status") == "no_path";
  EXPECT_EQ(path_failures, 2) << r.out;
}
