// Node tests of CalcGrasps' additional_clouds (issue 15 point 4), run by test/ros/multi_view.test:
// two half views of a lying cylinder (multi_view_scene.hpp) in two camera frames on tf, fused
// by the server, give exactly the grasps of the one cloud fused by hand in the grasp frame, and
// other grasps than one view alone; every bad additional cloud aborts naming its index; a goal
// without the field is served as before (= the haf_detect CLI); both clients pass extra views.
// The object_model tests (object_model_test.cpp) share this executable.
#include "multi_view_scene.hpp"

#include "../unit/test_util.hpp"
#include "haf_grasp/io/cloud_fusion.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/io/grasp_output.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace multi_view {
namespace {

std::string scratch() {
  static const std::string d = haf_grasp::test::scratchDir("haf_multi_view_test");
  return d;
}

/// Both views in base_link, fused by hand (the reference for the server's fusion).
Cloud fusedByHand() {
  Cloud c = viewInBase(0);
  c += viewInBase(1);
  return c;
}

CalcGraspsGoal twoViewGoal() {
  CalcGraspsGoal g = goalFor(message(viewCloud(0), viewFrame(0)));
  g.additional_clouds.push_back(message(viewCloud(1), viewFrame(1)));
  return g;
}

const Outcome& fusedOutcome() {
  static const Outcome o = run(twoViewGoal());
  return o;
}

/// haf_detect's JSON on @p cloud (saved in base_link as @p name.pcd) with --top 10 and @p args.
nlohmann::json detectOnPcd(const Cloud& cloud, const std::string& name, const std::string& args) {
  const std::string pcd = scratch() + "/" + name + ".pcd";
  haf_grasp::saveCloud(pcd, cloud);
  const haf_grasp::test::CommandResult cli = haf_grasp::test::runCommand(
      std::string(HAF_DETECT_BIN) + " " + pcd + " --top 10" + args, scratch());
  EXPECT_EQ(0, cli.code) << cli.err;
  return nlohmann::json::parse(cli.out);
}

/// The server's grasps are haf_detect's (@p j), in order.
void expectCliGrasps(const nlohmann::json& j, const Outcome& o) {
  ASSERT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  ASSERT_EQ(j.at("grasps").size(), o.result.grasps.size()) << o.result.message;
  ASSERT_FALSE(o.result.grasps.empty());
  for (std::size_t i = 0; i < o.result.grasps.size(); ++i) {
    const haf_grasp::Grasp ref = haf_grasp::graspFromJson(j.at("grasps")[i]);
    const haf_grasp::Grasp g = conv::graspFromMessage(o.result.grasps[i]);
    EXPECT_NEAR(ref.score, g.score, 1e-4 * (1 + ref.score)) << i;
    EXPECT_LT((ref.center - g.center).norm(), 1e-5) << i;
    EXPECT_NEAR(ref.roll, g.roll, 1e-6) << i;
  }
}

TEST(MultiView, TwoViewsThroughTfGiveTheGraspsOfTheCloudFusedInTheGraspFrame) {
  const Outcome& server = fusedOutcome();
  ASSERT_EQ(State::SUCCEEDED, server.state.state_) << server.result.message;
  ASSERT_EQ(CalcGraspsResult::OK, server.result.status) << server.result.message;
  EXPECT_NE(std::string::npos, server.result.message.find("2 clouds fused"))
      << server.result.message;
  const Outcome by_hand = run(goalFor(message(fusedByHand(), kBaseFrame)));
  ASSERT_EQ(State::SUCCEEDED, by_hand.state.state_) << by_hand.result.message;
  expectSameGrasps(by_hand.result, server.result);
  EXPECT_EQ(kBaseFrame, server.result.grasps.front().pose.header.frame_id);
  // cloud_frame_grasps stay in the main cloud's frame.
  EXPECT_EQ(viewFrame(0), server.result.cloud_frame_grasps.front().pose.header.frame_id);
}

TEST(MultiView, FusedViewsCentreTheGraspsThatOneViewShiftsTowardItsCamera) {
  // One view sees the cylinder's top only up to R sin(e) ~ 0.23 R past its axis (e ~ 13 deg,
  // the elevation of the rays to the top), so its seen top spans [-R, 0.23 R] across the axis,
  // centred (1 - 0.23) R / 2 ~ 1.2 cm toward the camera; both views see the whole top, centred
  // on the axis. Checked on the best three grasps: one view's are more than 5 mm toward the
  // camera (how far, up to the 1.2 cm, is the classifier's pick among the seen top's windows).
  const Outcome one = run(goalFor(message(viewCloud(0), viewFrame(0))));
  ASSERT_EQ(State::SUCCEEDED, one.state.state_) << one.result.message;
  const Outcome& both = fusedOutcome();
  ASSERT_EQ(State::SUCCEEDED, both.state.state_) << both.result.message;
  const std::vector<double> dy1 = axisOffsets(one), dy2 = axisOffsets(both);
  for (std::size_t i = 0; i < dy1.size() && i < dy2.size(); ++i) {
    std::cout << "[ offsets  ] grasp " << i << " across the axis: one view " << dy1[i]
              << " m, two views " << dy2[i] << " m\n";
    EXPECT_LT(dy1[i], -0.005) << "grasp " << i << ", one view (camera at -y): toward -y";
    EXPECT_LT(std::abs(dy2[i]), kOnAxis) << "grasp " << i << ", two views: on the axis";
  }
  // The best grasps differ by at least that (8.7 mm with the shipped trees, 10.2 mm before).
  EXPECT_GT((best(one).center - best(both).center).norm(), 0.005);
}

TEST(MultiView, OldStyleGoalGivesTheCliGrasps) {
  // A goal that leaves additional_clouds empty: the grasps of haf_detect on the same cloud.
  const nlohmann::json j = detectOnPcd(viewInBase(0), "view0_base", "");
  const Outcome o = run(goalFor(message(viewCloud(0), viewFrame(0))));
  EXPECT_EQ(std::string::npos, o.result.message.find("fused")) << o.result.message;
  expectCliGrasps(j, o);
}

TEST(MultiView, AdditionalCloudInAnUnknownFrameAbortsNamingItsIndex) {
  CalcGraspsGoal g = twoViewGoal();
  g.additional_clouds.push_back(message(viewCloud(1), "haf_no_such_frame"));
  expectAborted(run(g), CalcGraspsResult::TF_ERROR,
                {"additional_clouds[1]", "haf_no_such_frame", kBaseFrame});
}

TEST(MultiView, MalformedEmptyOrFramelessAdditionalCloudAbortsNamingItsIndex) {
  CalcGraspsGoal truncated = twoViewGoal();
  truncated.additional_clouds.front().data.resize(truncated.additional_clouds.front().data.size() /
                                                  2);
  expectAborted(run(truncated), CalcGraspsResult::BAD_INPUT, {"additional_clouds[0]", "data"});

  CalcGraspsGoal empty = twoViewGoal();
  empty.additional_clouds.push_back(message(Cloud(), viewFrame(1)));
  expectAborted(run(empty), CalcGraspsResult::BAD_INPUT, {"additional_clouds[1] is empty"});

  CalcGraspsGoal frameless = twoViewGoal();
  frameless.additional_clouds.front().header.frame_id.clear();
  expectAborted(run(frameless), CalcGraspsResult::BAD_INPUT,
                {"additional_clouds[0] has no header.frame_id"});
  // ... and the server still serves.
  EXPECT_EQ(State::SUCCEEDED, run(twoViewGoal()).state.state_);
}

TEST(MultiView, MoreThanTheCloudLimitTogetherAborts) {
  // 640 x 480 points in the main cloud plus kMaxCloudPoints - 640 x 480 + 1 (zeros) in an
  // additional one: each within the single-cloud limit, together one point over it.
  CalcGraspsGoal g = goalFor(message(viewCloud(0), viewFrame(0)));
  const std::uint64_t rest = haf_grasp::kMaxCloudPoints - 640u * 480u + 1u;
  sensor_msgs::PointCloud2 big = message(Cloud(), kBaseFrame);
  big.width = static_cast<uint32_t>(rest);
  big.height = 1;
  big.row_step = big.point_step * big.width;
  big.data.assign(static_cast<std::size_t>(big.row_step), 0);
  g.additional_clouds.push_back(std::move(big));
  expectAborted(run(g), CalcGraspsResult::BAD_INPUT,
                {"additional_clouds[0]", std::to_string(haf_grasp::kMaxCloudPoints),
                 std::to_string(haf_grasp::kMaxCloudPoints + 1)});
}

// ---- clients ----
struct ClientFiles {
  std::string view0_base, view1_camera;
};
const ClientFiles& clientFiles() {
  static const ClientFiles f = [] {
    ClientFiles files{scratch() + "/view0_base.pcd", scratch() + "/view1_camera.pcd"};
    haf_grasp::saveCloud(files.view0_base, viewInBase(0));
    haf_grasp::saveCloud(files.view1_camera, viewCloud(1));
    return files;
  }();
  return f;
}

TEST(MultiView, GraspClientSendsAdditionalPcds) {
  const ClientFiles& f = clientFiles();
  const haf_grasp::test::CommandResult r = haf_grasp::test::runCommand(
      std::string(GRASP_CLIENT_BIN) + " __name:=client_views _pcd:=" + f.view0_base +
          " _additional_pcds:=[" + f.view1_camera + "] _additional_frame_ids:=[" + viewFrame(1) +
          "] _max_time:=60",
      scratch());
  ASSERT_EQ(0, r.code) << r.out << "\nstderr:\n" << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Outcome& ref = fusedOutcome();
  ASSERT_EQ(ref.result.grasps.size(), j.at("grasps").size());
  for (std::size_t i = 0; i < ref.result.grasps.size(); ++i) {
    const haf_grasp::Grasp a = conv::graspFromMessage(ref.result.grasps[i]);
    const haf_grasp::Grasp b = haf_grasp::graspFromJson(j.at("grasps")[i]);
    EXPECT_NEAR(a.score, b.score, 1e-4 * (1 + a.score)) << i;
    EXPECT_LT((a.center - b.center).norm(), 1e-5) << i;
  }
  const haf_grasp::test::CommandResult bad = haf_grasp::test::runCommand(
      std::string(GRASP_CLIENT_BIN) + " __name:=client_views_bad _pcd:=" + f.view0_base +
          " _additional_pcds:=[/nonexistent_view.pcd]",
      scratch());
  EXPECT_EQ(1, bad.code);
  EXPECT_NE(std::string::npos, bad.err.find("/nonexistent_view.pcd")) << bad.err;
}

TEST(MultiView, PythonClientSendsAdditionalPcds) {
  const ClientFiles& f = clientFiles();
  // rostest does not put the devel space's Python packages (haf_grasp.msg) on the path.
  const haf_grasp::test::CommandResult r = haf_grasp::test::runCommand(
      "PYTHONPATH=" + std::string(HAF_DEVEL_PYTHON_DIR) + ":$PYTHONPATH /usr/bin/python3 " +
          std::string(HAF_SOURCE_DIR) + "/scripts/grasp_client.py --pcd " + f.view0_base +
          " --frame " + kBaseFrame + " --additional-pcd " + f.view1_camera +
          " --additional-frame " + viewFrame(1) + " --max-grasps 1 --max-time 60",
      scratch());
  ASSERT_EQ(0, r.code) << r.out << "\nstderr:\n" << r.err;
  std::istringstream lines(r.out);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line)) << r.out;
  EXPECT_EQ(0u, line.rfind("state SUCCEEDED, status 0: 1 grasps", 0)) << line;
  EXPECT_NE(std::string::npos, line.find("2 clouds fused")) << line;
  ASSERT_TRUE(std::getline(lines, line)) << r.out;
  const haf_grasp::Grasp ref = best(fusedOutcome());
  char expected[160];
  std::snprintf(expected, sizeof(expected), "0: score %.2f  center (%.3f, %.3f, %.3f) m in %s",
                static_cast<double>(static_cast<float>(ref.score)), ref.center.x(), ref.center.y(),
                ref.center.z(), kBaseFrame.c_str());
  EXPECT_EQ(0u, line.rfind(expected, 0))
      << "expected '" << expected << "...', got '" << line << "'";
}

// Run by test/ros/sensor_origin.test (sensor_at_cloud_origin: true). One view in its camera's
// optical frame: the server takes that frame's origin, the camera, as the sensor and returns
// the grasps of haf_detect --sensor-origin with the camera's position on the same cloud in
// base_link. Those differ from haf_detect's without a sensor (the lying cylinder's far side is
// hidden: grasps with a finger there are left out), so the parameter is seen to act. Two fused
// views have no one sensor: they give haf_detect's grasps without one on the cloud fused by hand.
TEST(SensorOrigin, ACameraFrameCloudsOriginIsTheSensor) {
  const Eigen::Vector3d eye = world().camera[0].translation();
  std::ostringstream origin;
  origin.precision(17);
  origin << " --sensor-origin " << eye.x() << " " << eye.y() << " " << eye.z();
  const nlohmann::json seen = detectOnPcd(viewInBase(0), "view0_seen", origin.str());
  const nlohmann::json free = detectOnPcd(viewInBase(0), "view0_free", "");
  ASSERT_GT(seen.at("grasps_unreachable").get<int>(), free.at("grasps_unreachable").get<int>());
  const Outcome one = run(goalFor(message(viewCloud(0), viewFrame(0))));
  EXPECT_NE(std::string::npos, one.result.message.find("not seen")) << one.result.message;
  expectCliGrasps(seen, one);
  expectCliGrasps(detectOnPcd(fusedByHand(), "fused_free", ""), fusedOutcome());
}

}  // namespace
}  // namespace multi_view

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "multi_view_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  if (!multi_view::client().waitForServer(ros::Duration(60.0))) {
    std::cerr << "no calc_grasps server\n";
    return 1;
  }
  multi_view::publishFrames();
  const int rc = RUN_ALL_TESTS();
  std::filesystem::remove_all(multi_view::scratch());
  return rc;
}
