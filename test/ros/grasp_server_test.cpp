// Node tests of grasp_server (run by rostest, see test/ros/*.test): the server against the
// haf_detect CLI on bags recorded here from PCDs, tf into a rotated camera frame, every bad
// input, preemption, max_time, the second-goal policy, parameter reload, the PCD topic,
// markers, and resident memory over 200 goals. No timing assertions except hang guards.
#include "../unit/test_util.hpp"
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/io/grasp_output.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/grasp_client.hpp"
#include "haf_grasp/ros/grasp_msg.hpp"

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpc.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace {

using haf_grasp::CalcGraspsAction;
using haf_grasp::CalcGraspsGoal;
using haf_grasp::CalcGraspsResult;
using haf_grasp::CalcGraspsResultConstPtr;
using State = actionlib::SimpleClientGoalState;
using Client = actionlib::SimpleActionClient<CalcGraspsAction>;
namespace conv = haf_grasp::ros_conversions;
using Clock = std::chrono::steady_clock;

const std::string kScene = std::string(HAF_SOURCE_DIR) + "/data/demo/synthetic_scene.pcd";
const std::string kBaseFrame = "base_link";  // the server's base_frame in the .test files

std::string tempDir() {
  static const std::string d = [] {
    auto p = std::filesystem::temp_directory_path() / ("haf_rostest_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d;
}

Client& client() {
  static Client c("calc_grasps", true);
  return c;
}

struct Outcome {
  State state{State::LOST};
  CalcGraspsResult result;
  double seconds = 0;
};

// Hang guard only: generous, never a timing assertion.
Outcome runGoal(Client& c, const CalcGraspsGoal& goal, double guard_s = 120.0) {
  Outcome o;
  const auto t0 = Clock::now();
  c.sendGoal(goal);
  if (!c.waitForResult(ros::Duration(guard_s))) {
    c.cancelGoal();
    ADD_FAILURE() << "goal not finished within the " << guard_s << " s hang guard";
    return o;
  }
  o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  o.state = c.getState();
  if (c.getResult()) o.result = *c.getResult();
  return o;
}
Outcome runGoal(const CalcGraspsGoal& goal) { return runGoal(client(), goal); }

sensor_msgs::PointCloud2 sceneMessage(const std::string& path = kScene,
                                      const std::string& frame = kBaseFrame) {
  std_msgs::Header h;
  h.frame_id = frame;
  return conv::cloudToMessage(haf_grasp::loadCloud(path), h);
}

CalcGraspsGoal goalFor(const sensor_msgs::PointCloud2& cloud) {
  CalcGraspsGoal g;
  g.cloud = cloud;
  g.max_time = ros::Duration(60.0);
  return g;
}

// ---- the CLI ----
std::vector<haf_grasp::Grasp> cliGrasps(const std::string& pcd, const std::string& extra) {
  const std::string cmd =
      std::string(HAF_DETECT_BIN) + " " + pcd + " --top 10 " + extra + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  std::size_t n;
  while (p && (n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  if (p) pclose(p);
  std::vector<haf_grasp::Grasp> gs;
  const nlohmann::json j = nlohmann::json::parse(out);
  for (const auto& g : j.at("grasps")) gs.push_back(haf_grasp::graspFromJson(g));
  return gs;
}

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol,
                const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": [" << a.transpose() << "] vs [" << b.transpose()
                                 << "]";
}

// The server's grasps (float32 messages) equal the reference (double) grasps.
void expectSameGrasps(const std::vector<haf_grasp::Grasp>& ref, const CalcGraspsResult& r,
                      double tol) {
  ASSERT_EQ(ref.size(), r.grasps.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const haf_grasp::Grasp g = conv::graspFromMessage(r.grasps[i]);
    const std::string k = "grasp " + std::to_string(i);
    EXPECT_NEAR(ref[i].score, g.score, 1e-4 * (1 + std::abs(ref[i].score))) << k;
    expectNear(ref[i].center, g.center, tol, k + " center");
    expectNear(ref[i].finger_points[0], g.finger_points[0], tol, k + " finger 0");
    expectNear(ref[i].finger_points[1], g.finger_points[1], tol, k + " finger 1");
    expectNear(ref[i].approach, g.approach, 1e-5, k + " approach");
    expectNear(ref[i].closing, g.closing, 1e-5, k + " closing");
    EXPECT_NEAR(ref[i].roll, g.roll, 1e-5) << k;
    EXPECT_NEAR(ref[i].tilt, g.tilt, 1e-5) << k;
    EXPECT_NEAR(ref[i].opening_width, g.opening_width, 1e-6) << k;
    // The pose agrees with center / closing / approach.
    const auto& q = r.grasps[i].pose.pose.orientation;
    const Eigen::Matrix3d m = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
    expectNear(m.col(0), g.closing, 1e-5, k + " pose x = closing");
    expectNear(m.col(2), -g.approach, 1e-5, k + " pose z = -approach");
  }
}

// Records `cloud` into a bag under test/ tmp, reads it back through grasp_client's reader.
sensor_msgs::PointCloud2 throughBag(const sensor_msgs::PointCloud2& cloud,
                                    const std::string& name) {
  const std::string path = tempDir() + "/" + name + ".bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/camera/depth/points", ros::Time::now(), cloud);
  }
  return haf_grasp::GraspClient::cloudFromBag(path, "/camera/depth/points", 0);
}

// ---- server == CLI ----
TEST(GraspServer, SameGraspsAsCliOnBagOfSyntheticScene) {
  const auto ref = cliGrasps(kScene, "");
  ASSERT_FALSE(ref.empty());
  const Outcome o = runGoal(goalFor(throughBag(sceneMessage(), "synthetic_scene")));
  ASSERT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  EXPECT_EQ(CalcGraspsResult::OK, o.result.status) << o.result.message;
  expectSameGrasps(ref, o.result, 1e-5);
  EXPECT_EQ(kBaseFrame, o.result.grasps.front().pose.header.frame_id);
}

TEST(GraspServer, SameGraspsAsCliOnBagsOfSharedRealClouds) {
  const std::string dir = std::string(HAF_SHARED_DIR) + "/data/real_clouds";
  int compared = 0;
  for (const std::string name : {"table1_kinect", "pcd1"}) {
    const std::string pcd = dir + "/" + name + ".pcd";
    ASSERT_TRUE(std::filesystem::exists(pcd))
        << "missing " << pcd << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
    // The shared clouds are already in a table frame (z up, table at z = 0): sent in the base
    // frame, without a table fit. Both sides must find grasps, so the comparison is not vacuous.
    const auto ref = cliGrasps(pcd, "");
    ASSERT_FALSE(ref.empty()) << name;
    const Outcome o = runGoal(goalFor(throughBag(sceneMessage(pcd, kBaseFrame), name)));
    ASSERT_EQ(State::SUCCEEDED, o.state.state_) << name << ": " << o.result.message;
    SCOPED_TRACE(name);
    ASSERT_FALSE(o.result.grasps.empty());
    expectSameGrasps(ref, o.result, 1e-5);
    EXPECT_EQ(kBaseFrame, o.result.grasps.front().pose.header.frame_id);
    ++compared;
  }
  EXPECT_EQ(2, compared);
}

// ---- tf ----
// A camera frame "haf_test_camera" looking straight down, rotated about the vertical, published
// on tf: 90-degree rotations keep every float coordinate exact, so grasps computed through it
// must be identical, not merely close.
Eigen::Isometry3d cameraFrame() {
  static tf2_ros::StaticTransformBroadcaster broadcaster;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = (Eigen::AngleAxisd(haf_grasp::kPi / 2, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(haf_grasp::kPi, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(world_from_camera);
  t.header.frame_id = kBaseFrame;
  t.header.stamp = ros::Time::now();
  t.child_frame_id = "haf_test_camera";
  broadcaster.sendTransform(t);
  return world_from_camera;
}

std::vector<haf_grasp::Grasp> worldSceneGrasps() {
  const Outcome world = runGoal(goalFor(sceneMessage()));
  EXPECT_EQ(State::SUCCEEDED, world.state.state_) << world.result.message;
  std::vector<haf_grasp::Grasp> ref;
  for (const auto& m : world.result.grasps) ref.push_back(conv::graspFromMessage(m));
  return ref;
}

TEST(GraspServer, RotatedCameraFrameGivesSameWorldGrasps) {
  const Eigen::Isometry3d world_from_camera = cameraFrame();
  auto cloud = haf_grasp::loadCloud(kScene);
  conv::transformCloud(cloud, world_from_camera.inverse());
  std_msgs::Header h;
  h.frame_id = "haf_test_camera";
  CalcGraspsGoal g = goalFor(conv::cloudToMessage(cloud, h));
  g.grasp_frame = kBaseFrame;
  const Outcome cam = runGoal(g);
  ASSERT_EQ(State::SUCCEEDED, cam.state.state_) << cam.result.message;
  const auto ref = worldSceneGrasps();
  ASSERT_FALSE(ref.empty());
  expectSameGrasps(ref, cam.result, 1e-5);
  EXPECT_EQ(kBaseFrame, cam.result.grasps.front().pose.header.frame_id);
  // ... and the same grasps in the camera frame.
  std::vector<haf_grasp::Grasp> in_camera;
  for (const auto& g : ref)
    in_camera.push_back(haf_grasp::transformed(g, world_from_camera.inverse()));
  CalcGraspsResult as_camera = cam.result;
  as_camera.grasps = cam.result.cloud_frame_grasps;
  expectSameGrasps(in_camera, as_camera, 1e-5);
  EXPECT_EQ("haf_test_camera", cam.result.cloud_frame_grasps.front().pose.header.frame_id);
}

TEST(GraspServer, ObjectModelIsMergedThroughTf) {
  // Half of the scene as the cloud (base_link), the other half as object_model in the camera
  // frame: the merged scene must give the full scene's grasps.
  const Eigen::Isometry3d world_from_camera = cameraFrame();
  const auto full = haf_grasp::loadCloud(kScene);
  pcl::PointCloud<pcl::PointXYZ> a, b;
  for (std::size_t i = 0; i < full.size(); ++i) (i % 2 ? b : a).push_back(full[i]);
  conv::transformCloud(b, world_from_camera.inverse());
  std_msgs::Header ha, hb;
  ha.frame_id = kBaseFrame;
  hb.frame_id = "haf_test_camera";
  CalcGraspsGoal g = goalFor(conv::cloudToMessage(a, ha));
  g.object_model = conv::cloudToMessage(b, hb);
  const Outcome o = runGoal(g);
  ASSERT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  const auto ref = worldSceneGrasps();
  ASSERT_FALSE(ref.empty());
  expectSameGrasps(ref, o.result, 1e-5);
}

TEST(GraspServer, CloudTopicInput) {
  // The .test file sets ~cloud_topic to /haf_test/points.
  ros::NodeHandle nh;
  CalcGraspsResultConstPtr got;
  haf_grasp::GraspConstPtr best;
  ros::Subscriber rs = nh.subscribe<CalcGraspsResult>(
      "/grasp_server/result", 1, [&](const CalcGraspsResultConstPtr& r) { got = r; });
  ros::Subscriber bs = nh.subscribe<haf_grasp::GraspMsg>(
      "/grasp_server/best_grasp", 1, [&](const haf_grasp::GraspConstPtr& g) { best = g; });
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/haf_test/points", 1, true);
  ros::WallDuration(0.5).sleep();  // latched results of earlier requests arrive first
  got.reset();
  best.reset();
  sensor_msgs::PointCloud2 cloud;  // the scene in the camera frame: detected through tf
  {
    auto c = haf_grasp::loadCloud(kScene);
    conv::transformCloud(c, cameraFrame().inverse());
    std_msgs::Header h;
    h.frame_id = "haf_test_camera";
    cloud = conv::cloudToMessage(c, h);
  }
  pub.publish(cloud);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(60.0);
  while ((!got || !best) && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
  ASSERT_TRUE(got && best) << "no result for the cloud topic (hang guard)";
  EXPECT_EQ(CalcGraspsResult::OK, got->status) << got->message;
  const auto ref = worldSceneGrasps();
  ASSERT_FALSE(ref.empty());
  expectSameGrasps(ref, *got, 1e-5);
  EXPECT_NEAR(ref.front().score, best->score, 1e-4 * (1 + ref.front().score));
}

// ---- bad input: aborted with a message, and the next good goal succeeds ----
void expectAbortThenRecover(const CalcGraspsGoal& bad, uint8_t status, const std::string& needle) {
  const Outcome o = runGoal(bad);
  EXPECT_EQ(State::ABORTED, o.state.state_) << o.result.message;
  EXPECT_EQ(status, o.result.status) << o.result.message;
  EXPECT_NE(std::string::npos, o.result.message.find(needle))
      << "message '" << o.result.message << "' should mention '" << needle << "'";
  EXPECT_TRUE(o.result.grasps.empty());
  std::cout << "[ aborted  ] " << o.result.message << "\n";
  const Outcome good = runGoal(goalFor(sceneMessage()));
  EXPECT_EQ(State::SUCCEEDED, good.state.state_) << good.result.message;
  EXPECT_FALSE(good.result.grasps.empty());
}

TEST(GraspServerBadInput, NoXyzFields) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.cloud.fields[2].name = "intensity";
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "no 'z' field");
}

TEST(GraspServerBadInput, FieldOutsidePointStep) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.cloud.point_step = 8;
  g.cloud.row_step = 8 * g.cloud.width;
  g.cloud.data.resize(g.cloud.row_step);
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "does not fit in point_step");
}

TEST(GraspServerBadInput, RowStepTooSmall) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.cloud.row_step -= 1;
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "row_step");
}

TEST(GraspServerBadInput, DataSizeMismatch) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.cloud.data.resize(g.cloud.data.size() - 5);
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "data size");
}

TEST(GraspServerBadInput, EmptyCloud) {
  pcl::PointCloud<pcl::PointXYZ> empty;
  std_msgs::Header h;
  h.frame_id = kBaseFrame;
  expectAbortThenRecover(goalFor(conv::cloudToMessage(empty, h)), CalcGraspsResult::BAD_INPUT,
                         "empty");
}

TEST(GraspServerBadInput, DefaultConstructedCloud) {
  sensor_msgs::PointCloud2 none;  // no fields, no points: what a first client sends as "empty"
  none.header.frame_id = kBaseFrame;
  expectAbortThenRecover(goalFor(none), CalcGraspsResult::BAD_INPUT,
                         "the cloud is empty (no points)");
}

TEST(GraspServerBadInput, AllNanCloud) {
  auto cloud = haf_grasp::loadCloud(kScene);
  for (auto& p : cloud.points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  std_msgs::Header h;
  h.frame_id = kBaseFrame;
  expectAbortThenRecover(goalFor(conv::cloudToMessage(cloud, h)), CalcGraspsResult::BAD_INPUT,
                         "NaN");
}

TEST(GraspServerBadInput, UnknownFrame) {
  CalcGraspsGoal g = goalFor(sceneMessage(kScene, "no_such_frame"));
  expectAbortThenRecover(g, CalcGraspsResult::TF_ERROR, "no_such_frame");
}

TEST(GraspServerBadInput, SearchAreaMissesCloud) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.use_search_center = true;
  g.search_center.x = 10.0;
  g.search_center.y = 10.0;
  g.search_size_x = g.search_size_y = 0.2f;
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "search area");
}

TEST(GraspServerBadInput, NegativeMaxTime) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.max_time = ros::Duration(-1.0);
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "max_time must be >= 0 s");
}

TEST(GraspServer, ZeroFieldsUseTheParameters) {
  CalcGraspsGoal g;
  g.cloud = sceneMessage();
  g.grasp_frame =
      kBaseFrame;  // max_time 0 = ~max_time, max_grasps 0 = ~max_grasps (10), profile "" = top
  const Outcome o = runGoal(g);
  EXPECT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  EXPECT_EQ(CalcGraspsResult::OK, o.result.status) << o.result.message;
  EXPECT_EQ(10u, o.result.grasps.size());
  EXPECT_EQ(12u, o.result.hypotheses_total);
}

TEST(GraspServerBadInput, UnknownProfile) {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.profile = "sideways";
  expectAbortThenRecover(g, CalcGraspsResult::BAD_INPUT, "profile");
}

// ---- time limits, preemption, second goal ----
// ~3000 hypotheses (1-degree rolls x 3 tilts x 3 widths): seconds of work, so that the goal is
// certainly still running when it is cancelled.
CalcGraspsGoal longGoal() {
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.profile = "full";
  for (int d = 0; d < 360; ++d) g.rolls.push_back(static_cast<float>(d * haf_grasp::kPi / 180.0));
  return g;
}

bool waitActive(Client& c, double guard_s = 30.0) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(guard_s);
  while (ros::WallTime::now() < end) {
    if (c.getState() == State::ACTIVE) return true;
    if (c.getState().isDone()) return false;
    ros::WallDuration(0.005).sleep();
  }
  return false;
}

TEST(GraspServerTime, CancelPreemptsWithBestSoFar) {
  Client& c = client();
  c.sendGoal(longGoal());
  ASSERT_TRUE(waitActive(c));
  ros::WallDuration(0.3).sleep();
  const auto t0 = Clock::now();
  c.cancelGoal();
  ASSERT_TRUE(c.waitForResult(ros::Duration(60.0))) << "hang guard";
  const double latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_EQ(State::PREEMPTED, c.getState().state_);
  const auto r = c.getResult();
  ASSERT_TRUE(r);
  EXPECT_EQ(CalcGraspsResult::PREEMPTED, r->status) << r->message;
  EXPECT_LT(r->hypotheses_done, r->hypotheses_total);
  std::cout << "[ measured ] cancel -> PREEMPTED result: " << latency_ms << " ms ("
            << r->hypotheses_done << "/" << r->hypotheses_total << " hypotheses done)\n";
}

TEST(GraspServerTime, MaxTimeReturnsBestSoFar) {
  CalcGraspsGoal g = longGoal();
  g.max_time = ros::Duration(0.3);
  const Outcome o = runGoal(g);
  EXPECT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  EXPECT_EQ(CalcGraspsResult::TIMEOUT, o.result.status) << o.result.message;
  EXPECT_LT(o.result.hypotheses_done, o.result.hypotheses_total);
  EXPECT_FALSE(o.result.grasps.empty());
  std::cout << "[ measured ] max_time 0.3 s: goal took " << o.seconds << " s, detection "
            << o.result.detection_time << " s\n";
}

TEST(GraspServerTime, SecondGoalPreemptsTheFirst) {
  Client& first = client();
  static Client second("calc_grasps", true);
  ASSERT_TRUE(second.waitForServer(ros::Duration(30.0)));
  first.sendGoal(longGoal());
  ASSERT_TRUE(waitActive(first));
  const Outcome o = runGoal(second, goalFor(sceneMessage()));
  ASSERT_TRUE(first.waitForResult(ros::Duration(60.0))) << "hang guard";
  EXPECT_EQ(State::PREEMPTED, first.getState().state_);
  EXPECT_EQ(CalcGraspsResult::PREEMPTED, first.getResult()->status);
  EXPECT_EQ(State::SUCCEEDED, o.state.state_) << o.result.message;
  EXPECT_EQ(CalcGraspsResult::OK, o.result.status) << o.result.message;
}

TEST(GraspServer, FeedbackDuringTheSearch) {
  std::vector<haf_grasp::CalcGraspsFeedback> fbs;
  std::mutex m;
  CalcGraspsGoal g = goalFor(sceneMessage());
  g.profile = "full";  // 180 hypotheses: feedback at every tenth
  client().sendGoal(g, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                    [&](const haf_grasp::CalcGraspsFeedbackConstPtr& f) {
                      std::lock_guard<std::mutex> lock(m);
                      fbs.push_back(*f);
                    });
  ASSERT_TRUE(client().waitForResult(ros::Duration(60.0)));
  ASSERT_EQ(State::SUCCEEDED, client().getState().state_) << client().getResult()->message;
  ros::WallDuration(0.2).sleep();
  std::lock_guard<std::mutex> lock(m);
  int intermediate = 0;
  for (std::size_t i = 0; i < fbs.size(); ++i) {
    const auto& f = fbs[i];
    intermediate += f.progress > 0.0f && f.progress < 1.0f;
    if (f.hypotheses_total > 0) {
      EXPECT_EQ(180u, f.hypotheses_total);
      EXPECT_FLOAT_EQ(static_cast<float>(f.hypotheses_done) / f.hypotheses_total, f.progress);
    }
    if (i > 0) {
      EXPECT_GT(f.progress, fbs[i - 1].progress) << "feedback " << i;
      // The search's best eq. 5 value only grows; the last message is the returned best grasp's,
      // which the final ranking (search_score_offset) and checks may have put below it.
      if (i + 1 < fbs.size()) EXPECT_GE(f.best_score, fbs[i - 1].best_score) << "feedback " << i;
    }
  }
  EXPECT_GE(intermediate, 5) << fbs.size() << " feedback messages";
  ASSERT_FALSE(fbs.empty());
  EXPECT_FLOAT_EQ(1.0f, fbs.back().progress);
  EXPECT_FLOAT_EQ(client().getResult()->grasps.front().score, fbs.back().best_score);
}

TEST(GraspServer, FeedbackAndApproachVector) {
  int feedbacks = 0;
  float last_progress = -1;
  CalcGraspsGoal g = goalFor(sceneMessage());
  // A tilted approach: one hypothesis, every grasp approaches along it.
  const Eigen::Vector3d a = Eigen::Vector3d(0.3, 0.2, -1.0).normalized();
  g.approach_vector.x = a.x();
  g.approach_vector.y = a.y();
  g.approach_vector.z = a.z();
  client().sendGoal(g, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                    [&](const haf_grasp::CalcGraspsFeedbackConstPtr& f) {
                      ++feedbacks;
                      last_progress = f->progress;
                    });
  ASSERT_TRUE(client().waitForResult(ros::Duration(60.0)));
  ASSERT_EQ(State::SUCCEEDED, client().getState().state_) << client().getResult()->message;
  ros::WallDuration(0.2).sleep();  // feedback and result travel on different topics
  EXPECT_GE(feedbacks, 1);
  EXPECT_FLOAT_EQ(1.0f, last_progress);
  const auto r = client().getResult();
  EXPECT_EQ(1u, r->hypotheses_total);
  for (const auto& m : r->grasps)
    expectNear(a, conv::graspFromMessage(m).approach, 1e-4, "approach");
}

// ---- run-time parameters, PCD topic, markers ----
TEST(GraspServer, ReloadParameters) {
  ros::NodeHandle nh;
  ros::ServiceClient reload =
      nh.serviceClient<std_srvs::Trigger>("/grasp_server/reload_parameters");
  ASSERT_TRUE(reload.waitForExistence(ros::Duration(30.0)));
  nh.setParam("/grasp_server/max_grasps", 3);
  std_srvs::Trigger t;
  ASSERT_TRUE(reload.call(t));
  EXPECT_TRUE(t.response.success) << t.response.message;
  Outcome o = runGoal(goalFor(sceneMessage()));  // max_grasps 0 = the parameter
  EXPECT_EQ(3u, o.result.grasps.size());
  nh.setParam("/grasp_server/profile", "bogus");
  ASSERT_TRUE(reload.call(t));
  EXPECT_FALSE(t.response.success);
  EXPECT_NE(std::string::npos, t.response.message.find("profile")) << t.response.message;
  nh.setParam("/grasp_server/profile", "top");
  nh.setParam("/grasp_server/max_grasps", 10);
  ASSERT_TRUE(reload.call(t));
  EXPECT_TRUE(t.response.success) << t.response.message;
  o = runGoal(goalFor(sceneMessage()));
  EXPECT_EQ(10u, o.result.grasps.size());
}

TEST(GraspServer, PcdPathTopicAndMarkers) {
  ros::NodeHandle nh;
  CalcGraspsResultConstPtr got;
  visualization_msgs::MarkerArrayConstPtr markers;
  ros::Subscriber rs = nh.subscribe<CalcGraspsResult>(
      "/grasp_server/result", 1, [&](const CalcGraspsResultConstPtr& r) { got = r; });
  ros::Publisher pub = nh.advertise<std_msgs::String>("/grasp_server/pcd_path", 1, true);
  ros::WallDuration(0.5).sleep();  // the latched result of an earlier goal arrives first
  got.reset();
  std_msgs::String s;
  s.data = kScene;
  pub.publish(s);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(60.0);
  while (!got && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
  ASSERT_TRUE(got) << "no result for the PCD path (hang guard)";
  EXPECT_EQ(CalcGraspsResult::OK, got->status) << got->message;
  EXPECT_FALSE(got->grasps.empty());

  ros::Subscriber ms = nh.subscribe<visualization_msgs::MarkerArray>(
      "/grasp_server/markers", 1,
      [&](const visualization_msgs::MarkerArrayConstPtr& m) { markers = m; });
  const ros::WallTime end2 = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!markers && ros::WallTime::now() < end2) ros::WallDuration(0.01).sleep();
  ASSERT_TRUE(markers);
  std::set<std::string> ns;
  for (const auto& m : markers->markers) ns.insert(m.ns);
  for (const char* n : {"search_area", "tested_positions", "evaluation_bars", "gripper",
                        "closing_line", "approach"})
    EXPECT_TRUE(ns.count(n)) << "no marker namespace " << n;
}

// ---- clients: grasp_client (C++ node/CLI) and scripts/grasp_client.py ----
using ShellRun = haf_grasp::test::CommandResult;
ShellRun shell(const std::string& cmd) {
  static const std::string dir = haf_grasp::test::scratchDir("haf_grasp_server_test");
  return haf_grasp::test::runCommand(cmd, dir);
}

void expectClientJson(const ShellRun& r, const std::vector<haf_grasp::Grasp>& ref) {
  ASSERT_EQ(0, r.code) << r.out << "\nstderr:\n" << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ("SUCCEEDED", j.at("state"));
  ASSERT_EQ(ref.size(), j.at("grasps").size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const haf_grasp::Grasp g = haf_grasp::graspFromJson(j.at("grasps")[i]);
    EXPECT_NEAR(ref[i].score, g.score, 1e-4 * (1 + ref[i].score));
    expectNear(ref[i].center, g.center, 1e-5, "center " + std::to_string(i));
  }
}

TEST(GraspClient, PcdAndBagGiveTheCliGrasps) {
  const auto ref = cliGrasps(kScene, "");
  const std::string bin = GRASP_CLIENT_BIN;
  expectClientJson(shell(bin + " __name:=client_pcd _pcd:=" + kScene), ref);
  const std::string bag = tempDir() + "/client.bag";
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write("/points", ros::Time::now(), sceneMessage());
  }
  expectClientJson(shell(bin + " __name:=client_bag _bag:=" + bag), ref);
  const ShellRun missing = shell(bin + " __name:=client_missing _pcd:=/nonexistent.pcd");
  EXPECT_EQ(1, missing.code);
}

TEST(GraspClient, PythonExample) {
  // rostest does not put the devel space's Python packages (haf_grasp.msg) on the path.
  const ShellRun r =
      shell("PYTHONPATH=" + std::string(HAF_DEVEL_PYTHON_DIR) + ":$PYTHONPATH /usr/bin/python3 " +
            std::string(HAF_SOURCE_DIR) + "/scripts/grasp_client.py --pcd " + kScene + " --frame " +
            kBaseFrame + " --max-grasps 3");
  EXPECT_EQ(0, r.code) << r.out << "\nstderr:\n" << r.err;
  std::cout << r.out;
  // The status line, then exactly the CLI's three best grasps at the printed precision.
  std::istringstream lines(r.out);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line)) << r.out;
  EXPECT_EQ(0u, line.rfind("state SUCCEEDED, status 0: 3 grasps", 0)) << line;
  const auto ref = cliGrasps(kScene, "");
  ASSERT_GE(ref.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(std::getline(lines, line)) << "grasp " << i << " missing:\n" << r.out;
    char expected[160];
    std::snprintf(expected, sizeof(expected), "%zu: score %.2f  center (%.3f, %.3f, %.3f) m in %s",
                  i,
                  static_cast<double>(static_cast<float>(ref[i].score)),  // the message's float32
                  ref[i].center.x(), ref[i].center.y(), ref[i].center.z(), kBaseFrame.c_str());
    EXPECT_EQ(0u, line.rfind(expected, 0))
        << "expected '" << expected << "...', got '" << line << "'";
  }
  EXPECT_FALSE(std::getline(lines, line)) << "more than --max-grasps 3 grasps: " << line;
}

// ---- memory ----
long rssKb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, res, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, res, payload, true)) return -1;
  const std::string uri = static_cast<std::string>(payload);
  const auto hp = uri.substr(uri.find("//") + 2);
  const std::string host = hp.substr(0, hp.find(':'));
  const int port = std::stoi(hp.substr(hp.find(':') + 1));
  XmlRpc::XmlRpcClient c(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue a, r;
  a[0] = ros::this_node::getName();
  if (!c.execute("getPid", a, r) || r.size() < 3) return -1;
  return static_cast<int>(r[2]);
}

TEST(GraspServerMemory, TwoHundredGoalsWithoutGrowth) {
  const int pid = nodePid("/grasp_server");
  ASSERT_GT(pid, 0) << "cannot find the grasp_server's pid";
  const CalcGraspsGoal g = goalFor(sceneMessage());
  // actionlib keeps every finished goal (with its ~360 kB cloud) for status_list_timeout (1 s
  // in grasp_server_memory.test), so RSS depends on the goal rate: goals are paced at 10 Hz, and
  // the warm-up (4 s) reaches that steady state before the first measurement.
  const auto period = std::chrono::milliseconds(100);
  auto paced = [&]() {
    const auto t0 = Clock::now();
    const bool ok = runGoal(g).state == State::SUCCEEDED;
    std::this_thread::sleep_until(t0 + period);
    return ok;
  };
  const auto warm = Clock::now();
  int warm_goals = 0;
  while (warm_goals < 20 || std::chrono::duration<double>(Clock::now() - warm).count() < 4.0) {
    ASSERT_TRUE(paced());
    ++warm_goals;
  }
  const long before = rssKb(pid);
  std::cout << "[ measured ] RSS after " << warm_goals << " warm-up goals: " << before << " kB\n";
  int succeeded = 0;
  for (int i = 0; i < 200; ++i) {
    succeeded += paced();
    if (i % 50 == 49)
      std::cout << "[ measured ] RSS after " << i + 1 << " goals: " << rssKb(pid) << " kB\n";
  }
  const long after = rssKb(pid);
  EXPECT_EQ(200, succeeded);
  std::cout << "[ measured ] grasp_server RSS " << before << " kB -> " << after
            << " kB after 200 goals\n";
  ASSERT_GT(before, 0);
  EXPECT_LE(after, before * 1.10) << "resident memory grew by more than 10 %";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "grasp_server_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  if (!client().waitForServer(ros::Duration(60.0))) {
    std::cerr << "no calc_grasps server\n";
    return 1;
  }
  const int rc = RUN_ALL_TESTS();
  std::filesystem::remove_all(tempDir());
  return rc;
}
