// The world backend with explicit times: a closing trajectory sends the FK tool pose and the
// opening to the executor once, waits for its answer, and the gripper then reads what the world
// did (held: the object's width; empty / slipped: closed; collision: the trajectory errs).
#include "haf_grasp/driver/world_backend.hpp"
#include "haf_grasp/planning/kinematics.hpp"
#include "haf_grasp/planning/robot_model.hpp"
#include "haf_grasp/sim/gripper.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

namespace {

using namespace haf_grasp;
using driver::DriverState;
using driver::GraspCommand;
using driver::GraspReport;
using driver::Motion;
using driver::WorldBackend;
using driver::WorldBackendParameters;

planning::RobotModel schunk() {
  return planning::loadRobotModel(std::string(HAF_SOURCE_DIR) + "/config/robots", "schunk_lwa");
}

/// Home -> (arm still) the gripper closes from open to 0 in 1 s: arm + gripper joints.
planning::JointTrajectory closeAtHome(const planning::RobotModel& r, double t0 = 1.0) {
  planning::JointTrajectory t;
  t.joint_names = r.arm_joint_names;
  t.joint_names.insert(t.joint_names.end(), r.gripper_joint_names.begin(),
                       r.gripper_joint_names.end());
  for (double w : {r.max_opening_width, r.max_opening_width, 0.0}) {
    planning::TrajectoryPoint p;
    p.positions = r.home;
    const auto g = r.gripperPositions(w);
    p.positions.insert(p.positions.end(), g.begin(), g.end());
    t.points.push_back(p);
  }
  t.points[1].time_from_start = t0;
  t.points[2].time_from_start = t0 + 1.0;
  return t;
}

/// Home -> home, arm only (a "lift" that does not move).
planning::JointTrajectory stayArm(const planning::RobotModel& r) {
  planning::JointTrajectory t;
  t.joint_names = r.arm_joint_names;
  planning::TrajectoryPoint a, b;
  a.positions = b.positions = r.home;
  b.time_from_start = 1.0;
  t.points = {a, b};
  return t;
}

/// An executor that records its calls and answers `answer`, after `release` is set.
struct FakeWorld {
  GraspReport answer;
  std::atomic<bool> release{true};
  std::mutex m;
  std::vector<GraspCommand> calls;
  driver::GraspExecutor executor() {
    return [this](const GraspCommand& c) {
      {
        std::lock_guard<std::mutex> l(m);
        calls.push_back(c);
      }
      while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return answer;
    };
  }
};

/// Polls the backend at sim times t, t + 0.01, ... until the motion is not kMoving (max 20 s).
DriverState runUntilDone(WorldBackend& b, double t) {
  DriverState s;
  for (int i = 0; i < 2000; ++i) {
    s = b.state(t + 0.01 * i);
    if (s.motion != Motion::kMoving) return s;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return s;
}

}  // namespace

TEST(WorldBackend, ClosingSendsTheFkToolPoseOnceAndHoldsTheObjectWidth) {
  const auto r = schunk();
  FakeWorld world;
  world.answer.touched = world.answer.held = true;
  world.answer.width = 0.042;
  WorldBackend b(r, world.executor());
  ASSERT_EQ(b.start(closeAtHome(r), 0.0), "");
  EXPECT_TRUE(world.calls.empty());  // not before the closing starts (t = 1 s)
  b.state(0.5);
  EXPECT_TRUE(world.calls.empty());
  const DriverState s = runUntilDone(b, 1.0);
  EXPECT_EQ(s.motion, Motion::kSucceeded);
  ASSERT_EQ(world.calls.size(), 1u);
  const GraspCommand& c = world.calls[0];
  const planning::Kinematics kin(r);
  EXPECT_TRUE(c.tcp.isApprox(kin.tcpPose(r.home), 1e-9));
  EXPECT_TRUE(c.approach.isApprox(kin.tcpPose(r.home).linear() * r.approach_axis, 1e-9));
  EXPECT_NEAR(c.opening, r.max_opening_width, 1e-9);
  // Schunk: TCP 5 cm into the 7 cm fingers => the fingertips are 2 cm beyond the TCP.
  EXPECT_NEAR(c.tip_offset, 0.02, 0.002);
  EXPECT_NEAR(s.gripper_width, 0.042, 1e-9);  // stopped on the object, not at the commanded 0
  // The lift keeps it; opening drops it (width follows the command again).
  ASSERT_EQ(b.start(stayArm(r), 3.0), "");
  EXPECT_NEAR(runUntilDone(b, 3.0).gripper_width, 0.042, 1e-9);
  ASSERT_EQ(b.gripper(r.max_opening_width, 5.0), "");
  EXPECT_NEAR(b.state(100.0).gripper_width, r.max_opening_width, 1e-9);
  EXPECT_EQ(world.calls.size(), 1u);
}

TEST(WorldBackend, TheTrajectoryWaitsForTheWorld) {
  const auto r = schunk();
  FakeWorld world;
  world.release = false;
  WorldBackend b(r, world.executor());
  ASSERT_EQ(b.start(closeAtHome(r), 0.0), "");
  EXPECT_EQ(b.state(1.5).motion, Motion::kMoving);
  EXPECT_EQ(b.state(50.0).motion, Motion::kMoving);  // past the end: still waiting for physics
  EXPECT_NE(b.start(stayArm(r), 50.0), "");          // refused while the world works
  world.release = true;
  EXPECT_EQ(runUntilDone(b, 50.0).motion, Motion::kSucceeded);
  EXPECT_NEAR(b.state(51.0).gripper_width, 0.0, 1e-12);  // touched nothing: closed fully
}

TEST(WorldBackend, SlippedObjectIsGoneAfterTheLift) {
  const auto r = schunk();
  FakeWorld world;
  world.answer.touched = true;
  world.answer.held = false;
  world.answer.width = 0.03;
  WorldBackend b(r, world.executor());
  ASSERT_EQ(b.start(closeAtHome(r), 0.0), "");
  EXPECT_NEAR(runUntilDone(b, 1.0).gripper_width, 0.03, 1e-9);  // in the fingers after closing
  ASSERT_EQ(b.start(stayArm(r), 3.0), "");
  EXPECT_NEAR(runUntilDone(b, 3.0).gripper_width, 0.0, 1e-12);  // lost in the lift
}

TEST(WorldBackend, ApproachCollisionEndsTheTrajectoryWithAnError) {
  const auto r = schunk();
  FakeWorld world;
  world.answer.collision = true;
  world.answer.collision_with = "object 2";
  WorldBackend b(r, world.executor());
  ASSERT_EQ(b.start(closeAtHome(r), 0.0), "");
  const DriverState s = runUntilDone(b, 1.0);
  EXPECT_EQ(s.motion, Motion::kError);
  EXPECT_EQ(s.error, "approach collision with object 2 (simulated world)");
  ASSERT_EQ(b.start(stayArm(r), 3.0), "");  // the arm can retreat
  EXPECT_EQ(runUntilDone(b, 3.0).motion, Motion::kSucceeded);
}

TEST(WorldBackend, TimeScaleRunsTrajectoriesFaster) {
  const auto r = schunk();
  FakeWorld world;
  WorldBackendParameters p;
  p.time_scale = 10.0;
  WorldBackend b(r, world.executor(), p);
  ASSERT_EQ(b.start(stayArm(r), 0.0), "");
  EXPECT_EQ(b.state(0.05).motion, Motion::kMoving);  // 0.5 s of the 1 s trajectory
  EXPECT_EQ(b.state(0.11).motion, Motion::kSucceeded);
  EXPECT_THROW(WorldBackend(r, world.executor(), WorldBackendParameters{{}, 0.0, -1.0}),
               std::invalid_argument);
  EXPECT_THROW(WorldBackend(r, driver::GraspExecutor{}), std::invalid_argument);
}

TEST(WorldBackend, EachRobotsJudgeHandIsItsUrdfHand) {
  // clear_table.launch judges grasps with config/grippers/<robot>_urdf.yaml: the opening of the
  // robot's YAML, the finger and palm boxes of its URDF (the planner's collision shapes).
  for (const char* name : {"pr2", "schunk_lwa", "kuka_lwr"}) {
    const auto r = planning::loadRobotModel(std::string(HAF_SOURCE_DIR) + "/config/robots", name);
    const haf_grasp::sim::GripperParameters g = haf_grasp::sim::loadGripper(
        std::string(HAF_SOURCE_DIR) + "/config/grippers/" + name + "_urdf.yaml");
    EXPECT_DOUBLE_EQ(g.max_opening, r.max_opening_width) << name;
    for (const auto& link : r.links) {
      if (!link.is_finger || link.shapes.empty()) continue;
      const Eigen::Vector3d box = link.shapes.front().size;
      EXPECT_DOUBLE_EQ(g.finger_depth, box.maxCoeff()) << name << " " << link.name;
      EXPECT_DOUBLE_EQ(g.finger_thickness, box.minCoeff()) << name << " " << link.name;
    }
  }
}
