// The scene of the multi-view and object-model rostests: one cylinder lying on the table along
// x, seen by two simulated depth cameras (sim::DepthSensor, noise off) from its -y and +y
// sides at a low angle, so that each view sees only the near half of its top. The cameras and
// the object have frames on tf (static, published by the test process); the grasp frame is
// base_link = the simulator's world frame (z up, table top at z = 0).
#pragma once

#include "haf_grasp/core/types.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/grasp_msg.hpp"
#include "haf_grasp/sim/depth_sensor.hpp"
#include "haf_grasp/sim/mesh.hpp"
#include "haf_grasp/sim/object.hpp"
#include "haf_grasp/sim/scene.hpp"

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace multi_view {

using haf_grasp::CalcGraspsAction;
using haf_grasp::CalcGraspsGoal;
using haf_grasp::CalcGraspsResult;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using State = actionlib::SimpleClientGoalState;
namespace conv = haf_grasp::ros_conversions;
namespace sim = haf_grasp::sim;

const std::string kBaseFrame = "base_link";  // the server's base_frame in the .test files
const std::string kObjectFrame = "haf_test_object";
inline std::string viewFrame(int view) {
  return "haf_test_view" + std::to_string(view) + "_optical";
}

constexpr double kRadius = 0.03;                     // [m] of the lying cylinder
constexpr double kLength = 0.14;                     // [m] along x
const Eigen::Vector3d kCenter(0.04, 0.03, kRadius);  // [m] its axis' midpoint, in base_link
constexpr double kEyeHeight = 0.20;                  // [m] of both cameras above the table
constexpr double kEyeDistance = 0.60;                // [m] horizontal, along -y / +y

/// A cylinder of radius kRadius along the object frame's x axis (origin at its centre).
inline sim::ObjectModel cylinderModel() {
  std::vector<Eigen::Vector3d> rim;
  for (int i = 0; i < 48; ++i) {
    const double a = 2.0 * haf_grasp::kPi * i / 48;
    for (double x : {-kLength / 2, kLength / 2})
      rim.emplace_back(x, kRadius * std::cos(a), kRadius * std::sin(a));
  }
  return sim::makeMeshModel("lying_cylinder", "test:lying_cylinder", sim::convexHull(rim), 0.2);
}

struct World {
  sim::Scene scene;
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // base_link_T_object
  Eigen::Isometry3d camera[2];                                    // base_link_T_view

  World() {
    sim::SceneObject o;
    o.id = 1;
    o.model = std::make_shared<sim::ObjectModel>(cylinderModel());
    object_pose.translation() = kCenter;
    o.pose = object_pose;
    scene.objects.push_back(o);
    for (int v = 0; v < 2; ++v) {
      const double side = v == 0 ? -1.0 : 1.0;
      camera[v] =
          sim::lookAt(kCenter + Eigen::Vector3d(0, side * kEyeDistance, kEyeHeight - kRadius),
                      Eigen::Vector3d(kCenter.x(), kCenter.y(), 0.03));
    }
  }
};

inline const World& world() {
  static const World w;
  return w;
}

/// Organised cloud of one view in its optical frame (NaN where nothing was seen).
inline Cloud viewCloud(int view) {
  sim::DepthNoiseParameters noise;
  noise.enabled = false;
  const sim::DepthSensor sensor(sim::CameraIntrinsics{}, noise);
  const sim::DepthImage image = sensor.render(world().scene, world().camera[view], 1);
  const std::vector<Eigen::Vector3f> points = sensor.toCloud(image);
  Cloud c(image.width, image.height);
  for (std::size_t i = 0; i < points.size(); ++i)
    c[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
  return c;
}

/// The complete surface of the cylinder (its model, the "recognised object" of section 8.7),
/// sampled every ~3 mm on each mesh triangle, in the object frame.
inline Cloud objectModelCloud() {
  const sim::TriangleMesh& m = world().scene.objects.front().model->render_mesh;
  Cloud c;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]], b = m.vertices[t[1]], d = m.vertices[t[2]];
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::max((b - a).norm(), (d - a).norm()) / 0.003)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d p = a + (b - a) * i / n + (d - a) * j / n;
        c.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      }
  }
  return c;
}

inline sensor_msgs::PointCloud2 message(const Cloud& c, const std::string& frame) {
  std_msgs::Header h;
  h.frame_id = frame;
  return conv::cloudToMessage(c, h);
}

/// Publishes base_link -> the two view frames and the object frame (once per process).
inline void publishFrames() {
  static tf2_ros::StaticTransformBroadcaster broadcaster;
  static bool sent = false;
  if (sent) return;
  std::vector<geometry_msgs::TransformStamped> ts;
  auto add = [&](const Eigen::Isometry3d& pose, const std::string& child) {
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(pose);
    t.header.frame_id = kBaseFrame;
    t.header.stamp = ros::Time::now();
    t.child_frame_id = child;
    ts.push_back(t);
  };
  add(world().camera[0], viewFrame(0));
  add(world().camera[1], viewFrame(1));
  add(world().object_pose, kObjectFrame);
  broadcaster.sendTransform(ts);
  sent = true;
}

/// base_link_T_frame as tf gives it to the server (the same lookup, so the same doubles).
inline Eigen::Isometry3d lookup(const std::string& frame) {
  static tf2_ros::Buffer buffer;
  static tf2_ros::TransformListener listener(buffer);
  return tf2::transformToEigen(
      buffer.lookupTransform(kBaseFrame, frame, ros::Time(0), ros::Duration(10.0)));
}

/// One view transformed into base_link through tf.
inline Cloud viewInBase(int view) {
  Cloud c = viewCloud(view);
  conv::transformCloud(c, lookup(viewFrame(view)));
  return c;
}

struct Outcome {
  State state{State::LOST};
  CalcGraspsResult result;
};

inline actionlib::SimpleActionClient<CalcGraspsAction>& client() {
  static actionlib::SimpleActionClient<CalcGraspsAction> c("calc_grasps", true);
  return c;
}

/// Runs one goal (hang guard only, no timing assertion).
inline Outcome run(CalcGraspsGoal goal) {
  if (goal.max_time.isZero()) goal.max_time = ros::Duration(60.0);
  if (goal.grasp_frame.empty()) goal.grasp_frame = kBaseFrame;
  Outcome o;
  client().sendGoal(goal);
  if (!client().waitForResult(ros::Duration(180.0))) {
    client().cancelGoal();
    ADD_FAILURE() << "goal not finished within the 180 s hang guard";
    return o;
  }
  o.state = client().getState();
  if (client().getResult()) o.result = *client().getResult();
  return o;
}

inline CalcGraspsGoal goalFor(const sensor_msgs::PointCloud2& cloud) {
  CalcGraspsGoal g;
  g.cloud = cloud;
  return g;
}

inline haf_grasp::Grasp best(const Outcome& o) {
  EXPECT_FALSE(o.result.grasps.empty()) << o.result.message;
  return o.result.grasps.empty() ? haf_grasp::Grasp{}
                                 : conv::graspFromMessage(o.result.grasps.front());
}

/// Offset across the cylinder's axis, y - kCenter.y [m], of each of the best `n` grasps.
inline std::vector<double> axisOffsets(const Outcome& o, std::size_t n = 3) {
  std::vector<double> dy;
  EXPECT_GE(o.result.grasps.size(), n) << o.result.message;
  for (std::size_t i = 0; i < std::min(n, o.result.grasps.size()); ++i)
    dy.push_back(o.result.grasps[i].center.y - kCenter.y());
  return dy;
}

/// Grasp centres lie on the cell centres of a 1 cm grid rotated by the grasp's roll, so the one
/// nearest a line can still be up to sqrt(2)/2 cm from it: "on the axis" = within 0.75 cm.
constexpr double kOnAxis = 0.0075;  // [m]

/// The two results list the same grasps (score, centre, roll, opening), best first.
inline void expectSameGrasps(const CalcGraspsResult& ref, const CalcGraspsResult& r,
                             double tol = 1e-5) {
  ASSERT_EQ(ref.grasps.size(), r.grasps.size()) << ref.message << " vs " << r.message;
  for (std::size_t i = 0; i < ref.grasps.size(); ++i) {
    const haf_grasp::Grasp a = conv::graspFromMessage(ref.grasps[i]);
    const haf_grasp::Grasp b = conv::graspFromMessage(r.grasps[i]);
    EXPECT_NEAR(a.score, b.score, 1e-4 * (1 + std::abs(a.score))) << "grasp " << i;
    EXPECT_LT((a.center - b.center).norm(), tol) << "grasp " << i << ": [" << a.center.transpose()
                                                 << "] vs [" << b.center.transpose() << "]";
    EXPECT_NEAR(a.roll, b.roll, 1e-6) << "grasp " << i;
    EXPECT_NEAR(a.opening_width, b.opening_width, 1e-6) << "grasp " << i;
  }
}

/// An aborted goal: the status, and a message that contains every one of `needles`.
inline void expectAborted(const Outcome& o, uint8_t status,
                          const std::vector<std::string>& needles) {
  EXPECT_EQ(State::ABORTED, o.state.state_) << o.result.message;
  EXPECT_EQ(status, o.result.status) << o.result.message;
  for (const auto& n : needles)
    EXPECT_NE(std::string::npos, o.result.message.find(n))
        << "message '" << o.result.message << "' should name '" << n << "'";
  EXPECT_TRUE(o.result.grasps.empty());
}

}  // namespace multi_view
