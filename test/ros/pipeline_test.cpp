// Node tests of the pipeline (run by rostest, see test/ros/pipeline_*.test): grasp_server ->
// approach_planner -> robot_driver (sim) on bags recorded here from PCDs, for the robot named by
// the test's ~robot parameter; pick_client end to end; bad inputs of the planner and of the
// driver (named statuses, nodes keep serving); preemption of the driver. No timing
// assertions, only hang guards.
#include "../unit/test_util.hpp"
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/planning/robot_model.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/grasp_client.hpp"
#include "haf_grasp/ros/grasp_msg.hpp"
#include "haf_grasp/ros/pick_client.hpp"

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <haf_grasp/ExecuteTrajectoryAction.h>
#include <haf_grasp/GripperCommand.h>
#include <haf_grasp/PlanGraspAction.h>
#include <pcl/io/pcd_io.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

namespace {

using haf_grasp::CalcGraspsAction;
using haf_grasp::CalcGraspsGoal;
using haf_grasp::CalcGraspsResult;
using haf_grasp::ExecuteTrajectoryAction;
using haf_grasp::ExecuteTrajectoryGoal;
using haf_grasp::ExecuteTrajectoryResult;
using haf_grasp::PlanGraspAction;
using haf_grasp::PlanGraspGoal;
using haf_grasp::PlanGraspResult;
using State = actionlib::SimpleClientGoalState;
namespace conv = haf_grasp::ros_conversions;

const std::string kScene = std::string(HAF_SOURCE_DIR) + "/data/demo/synthetic_scene.pcd";
const std::string kTable1 = std::string(HAF_SHARED_DIR) + "/data/real_clouds/table1_kinect.pcd";
const std::string kTableFrame = "table";  // pipeline.launch's default
const std::string kCameraFrame = "kinect_rgb_optical_frame";

std::string robotName() {
  static const std::string r = [] {
    std::string name;
    ros::NodeHandle("~").param<std::string>("robot", name, "pr2");
    return name;
  }();
  return r;
}

const haf_grasp::planning::RobotModel& robot() {
  static const haf_grasp::planning::RobotModel m = haf_grasp::planning::loadRobotModel(
      std::string(HAF_SOURCE_DIR) + "/config/robots", robotName());
  return m;
}

std::string tempDir() {
  static const std::string d = haf_grasp::test::scratchDir("haf_pipeline_rostest");
  return d;
}

template <typename Action>
actionlib::SimpleActionClient<Action>& client(const std::string& name) {
  static actionlib::SimpleActionClient<Action> c(name, true);
  return c;
}
auto& detector() { return client<CalcGraspsAction>("calc_grasps"); }
auto& planner() { return client<PlanGraspAction>("plan_grasp"); }
auto& executor() { return client<ExecuteTrajectoryAction>("execute_trajectory"); }

// Hang guard only (never a timing assertion).
template <typename Action, typename Goal>
std::pair<State, typename Action::_action_result_type::_result_type> run(
    actionlib::SimpleActionClient<Action>& c, const Goal& goal, double guard_s = 120.0) {
  c.sendGoal(goal);
  if (!c.waitForResult(ros::Duration(guard_s))) {
    c.cancelGoal();
    ADD_FAILURE() << "goal not finished within the " << guard_s << " s hang guard";
    return {State(State::LOST), {}};
  }
  return {c.getState(),
          c.getResult() ? *c.getResult() : typename Action::_action_result_type::_result_type()};
}

// ---- joint_states ----
struct JointStates {
  std::mutex m;
  sensor_msgs::JointState last;
  int count = 0;
  ros::Subscriber sub;
  JointStates() {
    sub = ros::NodeHandle().subscribe<sensor_msgs::JointState>(
        "joint_states", 10, [this](const sensor_msgs::JointStateConstPtr& js) {
          std::lock_guard<std::mutex> l(m);
          last = *js;
          ++count;
        });
  }
  /// The first message published after this call (hang guard 10 s).
  sensor_msgs::JointState next() {
    int c0;
    {
      std::lock_guard<std::mutex> l(m);
      c0 = count;
    }
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
    while (ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> l(m);
        if (count > c0 + 1) return last;  // +1: skip one that may have been in flight
      }
      ros::WallDuration(0.002).sleep();
    }
    ADD_FAILURE() << "no joint_states within 10 s";
    return {};
  }
};
JointStates& jointStates() {
  static JointStates js;
  return js;
}

double position(const sensor_msgs::JointState& js, const std::string& joint) {
  for (std::size_t i = 0; i < js.name.size(); ++i)
    if (js.name[i] == joint && i < js.position.size()) return js.position[i];
  ADD_FAILURE() << "joint '" << joint << "' not in joint_states";
  return std::numeric_limits<double>::quiet_NaN();
}

/// joint_states (a fresh message) equals the trajectory's last point on every named joint.
void expectStateAtEnd(const trajectory_msgs::JointTrajectory& t, const std::string& what) {
  ASSERT_FALSE(t.points.empty()) << what;
  const sensor_msgs::JointState js = jointStates().next();
  for (std::size_t j = 0; j < t.joint_names.size(); ++j)
    EXPECT_NEAR(t.points.back().positions[j], position(js, t.joint_names[j]), 1e-9)
        << what << ": " << t.joint_names[j];
}

std::vector<double> armPositions(const sensor_msgs::JointState& js) {
  std::vector<double> q;
  for (const auto& j : robot().arm_joint_names) q.push_back(position(js, j));
  return q;
}

// ---- clouds ----
sensor_msgs::PointCloud2 cloudMessage(const std::string& pcd, const std::string& frame) {
  std_msgs::Header h;
  h.frame_id = frame;
  return conv::cloudToMessage(haf_grasp::loadCloud(pcd), h);
}

sensor_msgs::PointCloud2 throughBag(const sensor_msgs::PointCloud2& cloud,
                                    const std::string& name) {
  const std::string path = tempDir() + "/" + name + ".bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/camera/depth/points", ros::Time::now(), cloud);
  }
  return haf_grasp::GraspClient::cloudFromBag(path, "/camera/depth/points", 0);
}

/// A camera-frame cloud: publish the fitted table as tf table -> camera.
void publishFittedTable(const sensor_msgs::PointCloud2& cloud) {
  static tf2_ros::StaticTransformBroadcaster b;
  geometry_msgs::TransformStamped t =
      tf2::eigenToTransform(haf_grasp::PickClient::fitTableFrame(conv::cloudFromMessage(cloud)));
  t.header.frame_id = kTableFrame;
  t.header.stamp = ros::Time::now();
  t.child_frame_id = cloud.header.frame_id;
  b.sendTransform(t);
}

CalcGraspsResult detect(const sensor_msgs::PointCloud2& cloud) {
  CalcGraspsGoal g;
  g.cloud = cloud;
  g.grasp_frame = kTableFrame;
  g.max_grasps = 10;
  g.max_time = ros::Duration(60.0);
  const auto [state, r] = run(detector(), g);
  EXPECT_EQ(State::SUCCEEDED, state.state_) << r.message;
  EXPECT_FALSE(r.grasps.empty()) << r.message;
  return r;
}

PlanGraspGoal planGoal(const sensor_msgs::PointCloud2& cloud, const CalcGraspsResult& d) {
  PlanGraspGoal g;
  g.grasps = d.grasps;
  g.cloud = cloud;
  g.robot = robotName();
  g.start_state = jointStates().next();  // plan from where the arm is
  g.max_time = ros::Duration(60.0);
  return g;
}

// ---- the pipeline on a bag ----
void expectTrajectoryNames(const trajectory_msgs::JointTrajectory& t, bool with_gripper,
                           const std::string& what) {
  std::vector<std::string> arm(
      t.joint_names.begin(),
      t.joint_names.begin() + std::min(t.joint_names.size(), robot().arm_joint_names.size()));
  EXPECT_EQ(robot().arm_joint_names, arm) << what << ": arm joints";
  if (with_gripper) {
    std::vector<std::string> rest(t.joint_names.begin() + arm.size(), t.joint_names.end());
    EXPECT_EQ(robot().gripper_joint_names, rest) << what << ": gripper joints";
  }
  EXPECT_FALSE(t.points.empty()) << what;
}

/// ~markers of the last plan: pre-grasp, grasp, approach line, contacts and the TCP paths; the
/// final approach's TCP path ends at the grasp pose.
void expectPlanMarkers(const PlanGraspResult& p) {
  visualization_msgs::MarkerArrayConstPtr m =
      ros::topic::waitForMessage<visualization_msgs::MarkerArray>("/approach_planner/markers",
                                                                  ros::Duration(10.0));
  ASSERT_TRUE(m) << "no markers";
  std::set<std::string> ns;
  const visualization_msgs::Marker* final_path = nullptr;
  for (const auto& k : m->markers) {
    ns.insert(k.ns);
    if (k.ns == "tcp_path" && k.id == 1) final_path = &k;
  }
  for (const char* n : {"pre_grasp", "grasp_pose", "approach_line", "contacts", "tcp_path"})
    EXPECT_TRUE(ns.count(n)) << n;
  ASSERT_TRUE(final_path);
  const auto& e = final_path->points.back();
  const auto& g = p.grasp_pose.pose.position;
  EXPECT_LT(std::hypot(e.x - g.x, e.y - g.y, e.z - g.z), 1e-3)
      << "final approach TCP path ends away from the grasp pose";
}

void pickOnBag(const sensor_msgs::PointCloud2& cloud) {
  const CalcGraspsResult d = detect(cloud);
  ASSERT_FALSE(d.grasps.empty());
  const auto [pstate, p] = run(planner(), planGoal(cloud, d));
  ASSERT_EQ(State::SUCCEEDED, pstate.state_) << p.message;
  ASSERT_EQ(PlanGraspResult::OK, p.status) << p.message;
  std::cout << "[ planned  ] " << robotName() << ": " << p.message << "\n";
  EXPECT_LT(p.grasp_index, d.grasps.size());
  expectTrajectoryNames(p.approach, false, "approach");
  expectTrajectoryNames(p.final_approach, true, "final_approach");
  expectTrajectoryNames(p.lift, true, "lift");
  EXPECT_EQ(kTableFrame, p.grasp.pose.header.frame_id);
  EXPECT_EQ(2u, p.contacts.size());
  EXPECT_GT(p.open_width, p.close_width);
  expectPlanMarkers(p);

  haf_grasp::GripperCommand open;
  open.request.width = p.open_width;
  ASSERT_TRUE(ros::service::call("gripper_command", open));
  EXPECT_TRUE(open.response.success) << open.response.message;
  EXPECT_NEAR(p.open_width, open.response.width, 1e-6);

  for (const auto* t : {&p.approach, &p.final_approach, &p.lift}) {
    ExecuteTrajectoryGoal g;
    g.trajectory = *t;
    const auto [state, r] = run(executor(), g, t->points.back().time_from_start.toSec() + 60.0);
    ASSERT_EQ(State::SUCCEEDED, state.state_) << r.message;
    EXPECT_EQ(ExecuteTrajectoryResult::OK, r.status) << r.message;
    expectStateAtEnd(*t, r.message);
    for (std::size_t j = 0; j < t->joint_names.size(); ++j)
      EXPECT_NEAR(t->points.back().positions[j], position(r.final_state, t->joint_names[j]), 1e-9)
          << t->joint_names[j];
  }
}

TEST(Pipeline, SyntheticSceneOnBag) {
  pickOnBag(throughBag(cloudMessage(kScene, kTableFrame), "synthetic_scene"));
}

// table1_kinect's points are in a table frame already (z up, table top at z = 0), as
// haf_detect reads them.
TEST(Pipeline, Table1KinectOnBag) {
  ASSERT_TRUE(std::filesystem::exists(kTable1))
      << "missing " << kTable1 << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  pickOnBag(throughBag(cloudMessage(kTable1, kTableFrame), "table1_kinect"));
}

// A cloud in a camera frame: pcd1 rotated into a frame looking down at the table, with the
// table found by fitting (tf table -> camera).
/// pcd1 (table frame) seen from a camera 0.8 m above the table looking down.
pcl::PointCloud<pcl::PointXYZ> pcd1InCameraFrame() {
  pcl::PointCloud<pcl::PointXYZ> c =
      haf_grasp::loadCloud(std::string(HAF_SHARED_DIR) + "/data/real_clouds/pcd1.pcd");
  Eigen::Isometry3d table_from_camera = Eigen::Isometry3d::Identity();
  table_from_camera.linear() =
      Eigen::AngleAxisd(haf_grasp::kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  table_from_camera.translation() = Eigen::Vector3d(0.0, 0.0, 0.8);
  conv::transformCloud(c, table_from_camera.inverse());
  return c;
}

TEST(Pipeline, CameraFrameCloudWithFittedTable) {
  ASSERT_TRUE(std::filesystem::exists(std::string(HAF_SHARED_DIR) + "/data/real_clouds/pcd1.pcd"))
      << "missing " << HAF_SHARED_DIR << "/data/real_clouds/pcd1.pcd"
      << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  std_msgs::Header h;
  h.frame_id = kCameraFrame;
  const sensor_msgs::PointCloud2 cloud =
      throughBag(conv::cloudToMessage(pcd1InCameraFrame(), h), "pcd1_camera");
  publishFittedTable(cloud);
  pickOnBag(cloud);
}

// pick_client, as pipeline.launch runs it, on the PCD files.
void expectPickClient(const std::string& args, const std::string& name) {
  const std::string cmd =
      std::string(PICK_CLIENT_BIN) + " __name:=" + name + " _robot:=" + robotName() + " " + args;
  const auto r = haf_grasp::test::runCommand(cmd, tempDir());
  EXPECT_EQ(0, r.code) << cmd << "\n" << r.out << "\nstderr:\n" << r.err;
  std::cout << r.out;
  // The summary is the last line starting with '{' (ROS_INFO also writes to stdout).
  std::string summary;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') summary = line;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(summary);
  } catch (const std::exception& e) {
    FAIL() << "no JSON summary in pick_client's output: " << r.out;
  }
  EXPECT_EQ(0, j.value("exit_code", -1));
  for (const char* stage :
       {"detect", "plan", "open_gripper", "approach", "final_approach_and_close", "lift"})
    EXPECT_TRUE(j["stages"].contains(stage)) << stage;
}

TEST(PickClient, SyntheticScene) { expectPickClient("_cloud:=" + kScene, "pick_synthetic"); }

TEST(PickClient, Table1Kinect) {
  ASSERT_TRUE(std::filesystem::exists(kTable1))
      << "missing " << kTable1 << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  expectPickClient("_cloud:=" + kTable1, "pick_table1");
}

TEST(PickClient, FittedTableOfACameraFrameCloud) {
  ASSERT_TRUE(std::filesystem::exists(std::string(HAF_SHARED_DIR) + "/data/real_clouds/pcd1.pcd"))
      << "missing " << HAF_SHARED_DIR << "/data/real_clouds/pcd1.pcd"
      << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  const std::string pcd = tempDir() + "/pcd1_camera.pcd";
  pcl::io::savePCDFileBinary(pcd, pcd1InCameraFrame());
  expectPickClient("_cloud:=" + pcd + " _cloud_frame:=pick_test_camera _fit_table:=true",
                   "pick_pcd1_fit");
}

TEST(PickClient, CloudTopic) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/pick_test/points", 1, true);
  pub.publish(cloudMessage(kScene, kTableFrame));
  expectPickClient("_cloud:=/pick_test/points", "pick_topic");
}

TEST(PickClient, MissingCloudFails) {
  const auto r = haf_grasp::test::runCommand(
      std::string(PICK_CLIENT_BIN) + " __name:=pick_missing _cloud:=/nonexistent.pcd", tempDir());
  EXPECT_EQ(haf_grasp::PickClient::kUnavailable, r.code) << r.out << r.err;
}

// ---- planner: bad input -> named status, and the node keeps serving ----
const sensor_msgs::PointCloud2& scene() {
  static const sensor_msgs::PointCloud2 c = cloudMessage(kScene, kTableFrame);
  return c;
}
const CalcGraspsResult& sceneGrasps() {
  static const CalcGraspsResult r = detect(scene());
  return r;
}

void expectPlanAbort(const PlanGraspGoal& bad, uint8_t status, const std::string& needle) {
  const auto [state, r] = run(planner(), bad);
  EXPECT_EQ(State::ABORTED, state.state_) << r.message;
  EXPECT_EQ(status, r.status) << r.message;
  EXPECT_NE(std::string::npos, r.message.find(needle))
      << "message '" << r.message << "' should mention '" << needle << "'";
  EXPECT_TRUE(r.approach.points.empty());
  std::cout << "[ aborted  ] " << r.message << "\n";
  const auto [good_state, good] = run(planner(), planGoal(scene(), sceneGrasps()));
  EXPECT_EQ(State::SUCCEEDED, good_state.state_) << "after a bad goal: " << good.message;
}

TEST(PipelineBadInput, EmptyCloud) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.cloud = conv::cloudToMessage(pcl::PointCloud<pcl::PointXYZ>(), scene().header);
  expectPlanAbort(g, PlanGraspResult::EMPTY_CLOUD, "empty");
}

TEST(PipelineBadInput, AllNanCloud) {
  pcl::PointCloud<pcl::PointXYZ> c;
  for (int i = 0; i < 100; ++i) c.push_back(pcl::PointXYZ(NAN, NAN, NAN));
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.cloud = conv::cloudToMessage(c, scene().header);
  expectPlanAbort(g, PlanGraspResult::EMPTY_CLOUD, "NaN");
}

TEST(PipelineBadInput, UnknownRobot) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.robot = "no_such_robot";
  expectPlanAbort(g, PlanGraspResult::UNKNOWN_ROBOT, "no_such_robot");
}

TEST(PipelineBadInput, MalformedUrdf) {
  // A robot folder with the real YAML and a truncated URDF.
  const std::string dir = tempDir() + "/broken_robot";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(robot().yaml_path, dir + "/robot.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "/robot.urdf") << robot().urdf_xml.substr(0, robot().urdf_xml.size() / 2);
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.robot = dir;
  expectPlanAbort(g, PlanGraspResult::ROBOT_MODEL_ERROR, "robot.urdf");
}

TEST(PipelineBadInput, NoGrasps) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.grasps.clear();
  expectPlanAbort(g, PlanGraspResult::INVALID_INPUT, "no grasps");
}

TEST(PipelineBadInput, UnreachableGrasp) {
  // The scene and its best grasp moved together 1.4 m (horizontally) from the arm's base: the
  // hand finds the object, but no IK reaches it.
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  const haf_grasp::Grasp best = conv::graspFromMessage(g.grasps.front());
  const Eigen::Vector3d base = robot().table_from_base.translation();
  const Eigen::Vector3d away =
      Eigen::Vector3d(best.center.x() - base.x(), best.center.y() - base.y(), 0.0).normalized();
  const Eigen::Vector3d target = Eigen::Vector3d(base.x(), base.y(), 0.0) + 1.4 * away;
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() =
      Eigen::Vector3d(target.x() - best.center.x(), target.y() - best.center.y(), 0.0);
  g.grasps = {
      conv::graspToMessage(haf_grasp::transformed(best, shift), g.grasps.front().pose.header)};
  pcl::PointCloud<pcl::PointXYZ> c = conv::cloudFromMessage(scene());
  conv::transformCloud(c, shift);
  g.cloud = conv::cloudToMessage(c, scene().header);
  expectPlanAbort(g, PlanGraspResult::NO_IK, "");
}

// Issue 16: a NaN pose orientation and a centre at 1e30 m are invalid input, not planned or
// called a collision.
TEST(PipelineBadInput, NanGraspOrientation) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.grasps.front().pose.pose.orientation.x = std::numeric_limits<double>::quiet_NaN();
  expectPlanAbort(g, PlanGraspResult::INVALID_INPUT, "grasp 0: pose is not finite");
}

TEST(PipelineBadInput, GraspCentreFarAway) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.grasps.front().center.x = 1e30;
  expectPlanAbort(g, PlanGraspResult::INVALID_INPUT,
                  "grasp 0: center is 1e+30 m from the table origin");
}

TEST(PipelineBadInput, NegativeMaxTime) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.max_time = ros::Duration(-1.0);
  expectPlanAbort(g, PlanGraspResult::INVALID_INPUT, "max_time must be >= 0 s (got -1 s)");
}

TEST(PipelineBadInput, MaxTimeRunsOut) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.max_time = ros::Duration(1e-9);
  expectPlanAbort(g, PlanGraspResult::TIMEOUT, "max_time 1e-09 s exceeded");
}

TEST(PipelineBadInput, UnknownCloudFrame) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.cloud.header.frame_id = "no_such_frame";
  expectPlanAbort(g, PlanGraspResult::TF_ERROR, "no_such_frame");
}

TEST(PipelineBadInput, StartStateWithoutTheArmJoints) {
  PlanGraspGoal g = planGoal(scene(), sceneGrasps());
  g.start_state.name = {"elbow"};
  g.start_state.position = {0.0};
  expectPlanAbort(g, PlanGraspResult::INVALID_INPUT, robot().arm_joint_names.front());
}

// ---- driver start-up: a bad (or empty) robot or backend is a one-line error and exit code 1 ----
TEST(DriverStartup, UnknownRobotOrBackendExits) {
  const std::string bin = ROBOT_DRIVER_BIN;
  auto r =
      haf_grasp::test::runCommand(bin + " __name:=bad_driver_1 _robot:=no_such_robot", tempDir());
  EXPECT_EQ(1, r.code);
  EXPECT_NE(std::string::npos, (r.out + r.err).find("unknown robot 'no_such_robot'"))
      << r.out << r.err;
  r = haf_grasp::test::runCommand(
      bin + " __name:=bad_driver_2 _robot:=" + robotName() + " _backend:=fri", tempDir());
  EXPECT_EQ(1, r.code);
  EXPECT_NE(std::string::npos,
            (r.out + r.err).find("unknown backend 'fri' (available: sim, world)"))
      << r.out << r.err;
  r = haf_grasp::test::runCommand(bin + " __name:=bad_driver_3 _robot:=''", tempDir());
  EXPECT_EQ(1, r.code);
  EXPECT_NE(std::string::npos, (r.out + r.err).find("parameter robot must not be empty"))
      << r.out << r.err;
}

// ---- driver: refusals, preemption, gripper ----
trajectory_msgs::JointTrajectory fromHere(const std::vector<double>& offsets, double duration) {
  const std::vector<double> q = armPositions(jointStates().next());
  trajectory_msgs::JointTrajectory t;
  t.joint_names = robot().arm_joint_names;
  trajectory_msgs::JointTrajectoryPoint a, b;
  a.positions = q;
  a.time_from_start = ros::Duration(0.0);
  b.positions = q;
  for (std::size_t j = 0; j < q.size() && j < offsets.size(); ++j) b.positions[j] += offsets[j];
  b.time_from_start = ros::Duration(duration);
  t.points = {a, b};
  return t;
}

/// A small safe move towards the middle of joint 0's range.
double inward(int j, double d) {
  const double q = armPositions(jointStates().next())[j];
  return q < 0.5 * (robot().lower[j] + robot().upper[j]) ? d : -d;
}

void expectRefusedThenRecover(const trajectory_msgs::JointTrajectory& bad, uint8_t status,
                              const std::string& needle) {
  const sensor_msgs::JointState before = jointStates().next();
  ExecuteTrajectoryGoal g;
  g.trajectory = bad;
  const auto [state, r] = run(executor(), g);
  EXPECT_EQ(State::ABORTED, state.state_) << r.message;
  EXPECT_EQ(status, r.status) << r.message;
  EXPECT_NE(std::string::npos, r.message.find(needle))
      << "message '" << r.message << "' should mention '" << needle << "'";
  std::cout << "[ refused  ] " << r.message << "\n";
  EXPECT_EQ(armPositions(before), armPositions(jointStates().next()))
      << "a refused trajectory moved the arm";
  ExecuteTrajectoryGoal good;
  good.trajectory = fromHere({inward(0, 0.02)}, 0.3);
  const auto [gs, gr] = run(executor(), good);
  EXPECT_EQ(State::SUCCEEDED, gs.state_) << "after a refused goal: " << gr.message;
  expectStateAtEnd(good.trajectory, "after a refused goal");
}

TEST(DriverBadInput, WrongJointNames) {
  trajectory_msgs::JointTrajectory t = fromHere({}, 1.0);
  t.joint_names[0] = "no_such_joint";
  expectRefusedThenRecover(t, ExecuteTrajectoryResult::INVALID_JOINTS, "no_such_joint");
}

TEST(DriverBadInput, BeyondPositionLimits) {
  trajectory_msgs::JointTrajectory t = fromHere({}, 100.0);
  t.points.back().positions[1] = robot().upper[1] + 0.2;
  expectRefusedThenRecover(t, ExecuteTrajectoryResult::POSITION_LIMIT, "");
}

TEST(DriverBadInput, BeyondVelocityLimits) {
  // 10 x the velocity limit.
  const double d = inward(0, 0.5);
  trajectory_msgs::JointTrajectory t =
      fromHere({d}, std::abs(d) / (10.0 * robot().max_velocity[0]));
  expectRefusedThenRecover(t, ExecuteTrajectoryResult::VELOCITY_LIMIT, "");
}

TEST(DriverBadInput, FirstPointIsNotTheCurrentState) {
  trajectory_msgs::JointTrajectory t = fromHere({}, 2.0);
  t.points.front().positions[0] += inward(0, 0.2);
  expectRefusedThenRecover(t, ExecuteTrajectoryResult::START_MISMATCH, robot().arm_joint_names[0]);
}

TEST(DriverBadInput, TimeNotIncreasing) {
  trajectory_msgs::JointTrajectory t = fromHere({}, 2.0);
  t.points.back().time_from_start = ros::Duration(0.0);
  expectRefusedThenRecover(t, ExecuteTrajectoryResult::INVALID_TRAJECTORY, "");
}

TEST(DriverPreemption, CancelStopsTheArm) {
  const double d = inward(0, 0.3);
  ExecuteTrajectoryGoal g;
  g.trajectory = fromHere({d}, 10.0);
  const double q0 = g.trajectory.points.front().positions[0];
  auto& c = executor();
  c.sendGoal(g);
  ros::WallDuration(1.0).sleep();
  c.cancelGoal();
  ASSERT_TRUE(c.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(State::PREEMPTED, c.getState().state_);
  const auto r = *c.getResult();
  EXPECT_EQ(ExecuteTrajectoryResult::PREEMPTED, r.status) << r.message;
  const double stopped = r.final_state.position[0];
  EXPECT_GT(std::abs(stopped - q0), 0.0) << "the arm did not move before the cancel";
  EXPECT_LT(std::abs(stopped - q0), std::abs(d)) << "the arm reached the end despite the cancel";
  // It stays where it stopped.
  const double a = position(jointStates().next(), robot().arm_joint_names[0]);
  ros::WallDuration(0.3).sleep();
  const double b = position(jointStates().next(), robot().arm_joint_names[0]);
  EXPECT_DOUBLE_EQ(stopped, a);
  EXPECT_DOUBLE_EQ(a, b);
}

TEST(DriverPreemption, NewGoalReplacesTheRunningOne) {
  ExecuteTrajectoryGoal slow;
  slow.trajectory = fromHere({inward(0, 0.3)}, 10.0);
  auto& c = executor();
  c.sendGoal(slow);
  ros::WallDuration(0.5).sleep();
  // From wherever the arm is, back to the slow goal's start in 1 s (first point at t > 0).
  actionlib::SimpleActionClient<ExecuteTrajectoryAction> other("execute_trajectory", true);
  ASSERT_TRUE(other.waitForServer(ros::Duration(10.0)));
  ExecuteTrajectoryGoal back;
  back.trajectory.joint_names = slow.trajectory.joint_names;
  back.trajectory.points = {slow.trajectory.points.front()};
  back.trajectory.points[0].time_from_start = ros::Duration(1.0);
  other.sendGoal(back);
  ASSERT_TRUE(c.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(State::PREEMPTED, c.getState().state_);
  ASSERT_TRUE(other.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(State::SUCCEEDED, other.getState().state_) << other.getResult()->message;
  expectStateAtEnd(back.trajectory, "replacing goal");
}

TEST(DriverGripper, CloseAndOpen) {
  for (double w : {0.0, robot().max_opening_width, 0.5 * robot().max_opening_width}) {
    haf_grasp::GripperCommand cmd;
    cmd.request.width = w;
    ASSERT_TRUE(ros::service::call("gripper_command", cmd));
    EXPECT_TRUE(cmd.response.success) << cmd.response.message;
    EXPECT_NEAR(w, cmd.response.width, 1e-9);
    const std::vector<double> g = robot().gripperPositions(w);
    const sensor_msgs::JointState js = jointStates().next();
    for (std::size_t j = 0; j < g.size(); ++j)
      EXPECT_NEAR(g[j], position(js, robot().gripper_joint_names[j]), 1e-9)
          << robot().gripper_joint_names[j];
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pipeline_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  if (!detector().waitForServer(ros::Duration(60.0)) ||
      !planner().waitForServer(ros::Duration(60.0)) ||
      !executor().waitForServer(ros::Duration(60.0)) ||
      !ros::service::waitForService("gripper_command", 60000)) {
    std::cerr << "pipeline servers not available\n";
    return 1;
  }
  jointStates().next();
  const int rc = RUN_ALL_TESTS();
  std::filesystem::remove_all(tempDir());
  return rc;
}
