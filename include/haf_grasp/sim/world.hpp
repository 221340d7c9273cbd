// A simulated world for a robot task (IJRR 2015 sections 8.2, 8.3): a scene on the table, the
// objects taken out of it (the bin), virtual depth cameras, and grasps executed in it with the
// physics judge of the benchmark. The world changes with every grasp: a held object leaves
// the table for the bin, a pushed one stays where physics left it. ROS-free; the sim_world
// node wraps it. World frame = table frame (z up, table top at z = 0).
#pragma once

#include "haf_grasp/sim/depth_sensor.hpp"
#include "haf_grasp/sim/grasp_judge.hpp"
#include "haf_grasp/sim/scene.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace haf_grasp {
namespace sim {

struct WorldParameters {
  CameraSetup camera = CameraSetup::kRobotHead;  ///< where the cameras are (cameraPose())
  int views = 1;                                 ///< cameras: 1, or 2 (the paper's two Kinects)
};

/// One camera image as an organised cloud.
struct WorldCapture {
  std::vector<Eigen::Vector3f> cloud;  ///< organised, camera (optical) frame, NaN = no return
  int width = 0, height = 0;
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
};

/// One grasp executed in the world.
struct WorldExecution {
  int index = 0;  ///< 0, 1, ... in execution order
  Grasp grasp;    ///< world frame, as executed
  JudgeResult judged;
  int objects_before = 0, objects_after = 0;  ///< on the table
};

/// Not thread-safe: one call at a time (the node serialises them).
class World {
 public:
  /// @p scene may have no objects (an empty table).
  /// @throw SimError(kBadInput) if params.views is not 1 or 2.
  World(Scene scene, DepthSensor sensor, WorldParameters params = {});

  /// Camera @p view's image of the current scene (0 <= view < views()). The noise is a pure
  /// function of the scene seed, the view and the number of grasps executed so far, so a
  /// world replayed with the same grasps gives the same clouds.
  /// @throw SimError(kBadInput) for a view out of range.
  WorldCapture capture(int view) const;
  /// world_T_camera of camera @p view. @throw SimError(kBadInput) for a view out of range.
  Eigen::Isometry3d cameraPose(int view) const;

  /// Executes @p grasp (world frame) with @p judge and applies its physics to the world: held
  /// objects go to the bin, the others stay where the attempt left them.
  /// @throw SimError as GraspJudge::judge (then the world is unchanged).
  const WorldExecution& execute(const GraspJudge& judge, const Grasp& grasp);

  /// Adds static boxes (e.g. basket walls) to the scene: the cameras see them, the judge
  /// collides with them.
  void addObstacles(const std::vector<Obstacle>& obstacles);

  /// Surface points of the objects still on the table (world frame), about @p spacing [m]
  /// apart (triangle sampling): what a recognised object's model gives (section 8.7).
  /// @param id one object's id, or -1 for all. @throw SimError(kBadInput) for an unknown id or
  ///        spacing <= 0.
  std::vector<Eigen::Vector3f> objectCloud(int id, double spacing = 0.004) const;

  const Scene& scene() const { return scene_; }
  int objectsLeft() const { return static_cast<int>(scene_.objects.size()); }
  const std::vector<SceneObject>& bin() const { return bin_; }
  const std::vector<WorldExecution>& executions() const { return executions_; }
  int views() const { return params_.views; }
  const DepthSensor& sensor() const { return sensor_; }

 private:
  Scene scene_;
  DepthSensor sensor_;
  WorldParameters params_;
  std::vector<SceneObject> bin_;
  std::vector<WorldExecution> executions_;
};

/// The four walls of a basket (boxes), the basket's floor centre at @p world_T_basket (its z
/// axis up), inner size @p inner_size (x, y) [m], wall height and thickness [m].
std::vector<Obstacle> basketWalls(const Eigen::Isometry3d& world_T_basket,
                                  const Eigen::Vector2d& inner_size, double height,
                                  double thickness);

/// True if @p point (world frame) lies inside the basket's inner rectangle (x, y in the basket
/// frame within the inner half sizes minus @p margin [m]).
bool insideBasket(const Eigen::Vector3d& point, const Eigen::Isometry3d& world_T_basket,
                  const Eigen::Vector2d& inner_size, double margin = 0.0);

}  // namespace sim
}  // namespace haf_grasp
