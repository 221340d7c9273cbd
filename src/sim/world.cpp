#include "haf_grasp/sim/world.hpp"

#include "haf_grasp/sim/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace haf_grasp {
namespace sim {

namespace {

void checkView(int view, int views) {
  if (view < 0 || view >= views)
    throw SimError(SimErrorCode::kBadInput, "camera " + std::to_string(view) +
                                                " does not exist (the world has " +
                                                std::to_string(views) + ")");
}

/// Points on triangle (a, b, c), about @p spacing apart, uniformly at random (seeded).
void sampleTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    double spacing, Rng& rng, std::vector<Eigen::Vector3f>& out) {
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(area / (spacing * spacing))));
  for (int i = 0; i < n; ++i) {
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    out.push_back((a + u * (b - a) + v * (c - a)).cast<float>());
  }
}

}  // namespace

World::World(Scene scene, DepthSensor sensor, WorldParameters params)
    : scene_(std::move(scene)), sensor_(std::move(sensor)), params_(params) {
  if (params_.views != 1 && params_.views != 2)
    throw SimError(SimErrorCode::kBadInput,
                   "a world has 1 or 2 cameras (got " + std::to_string(params_.views) + ")");
}

Eigen::Isometry3d World::cameraPose(int view) const {
  checkView(view, params_.views);
  return sim::cameraPose(params_.camera, view);
}

WorldCapture World::capture(int view) const {
  checkView(view, params_.views);
  WorldCapture c;
  c.world_T_camera = cameraPose(view);
  Rng seed(scene_.seed * 0x9E3779B97F4A7C15ull + 7919ull * executions_.size() + view);
  const DepthImage image = sensor_.render(scene_, c.world_T_camera, seed.next());
  c.cloud = sensor_.toCloud(image);
  c.width = image.width;
  c.height = image.height;
  return c;
}

const WorldExecution& World::execute(const GraspJudge& judge, const Grasp& grasp) {
  WorldExecution e;
  e.index = static_cast<int>(executions_.size());
  e.grasp = grasp;
  e.objects_before = objectsLeft();
  Scene after;
  e.judged = judge.judge(scene_, grasp, &after);  // throws before anything changed
  for (int id : e.judged.held_ids)
    for (const auto& o : scene_.objects)
      if (o.id == id) bin_.push_back(o);
  scene_ = std::move(after);  // held objects removed, the others settled where they were pushed
  e.objects_after = objectsLeft();
  executions_.push_back(e);
  return executions_.back();
}

void World::addObstacles(const std::vector<Obstacle>& obstacles) {
  scene_.obstacles.insert(scene_.obstacles.end(), obstacles.begin(), obstacles.end());
}

std::vector<Eigen::Vector3f> World::objectCloud(int id, double spacing) const {
  if (!(spacing > 0.0))
    throw SimError(SimErrorCode::kBadInput, "object cloud spacing must be > 0 m");
  std::vector<Eigen::Vector3f> out;
  bool found = false;
  Rng rng(scene_.seed + 17);
  for (const auto& o : scene_.objects) {
    if (id >= 0 && o.id != id) continue;
    found = true;
    const TriangleMesh& m = o.model->render_mesh;
    for (const auto& t : m.triangles)
      sampleTriangle(o.pose * m.vertices[t[0]], o.pose * m.vertices[t[1]],
                     o.pose * m.vertices[t[2]], spacing, rng, out);
  }
  if (id >= 0 && !found)
    throw SimError(SimErrorCode::kBadInput,
                   "no object " + std::to_string(id) + " on the table of this world");
  return out;
}

std::vector<Obstacle> basketWalls(const Eigen::Isometry3d& world_T_basket,
                                  const Eigen::Vector2d& inner_size, double height,
                                  double thickness) {
  if (!(inner_size.minCoeff() > 0.0 && height > 0.0 && thickness > 0.0))
    throw SimError(SimErrorCode::kBadInput,
                   "a basket needs a positive inner size, wall height and wall thickness");
  const Eigen::Vector2d half = inner_size / 2;
  std::vector<Obstacle> walls;
  for (int i = 0; i < 4; ++i) {
    const bool along_y = i < 2;  // walls 0, 1 at +-x (they run along y)
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    Obstacle w;
    w.name = "basket_wall_" + std::to_string(i);
    w.half_extents = along_y ? Eigen::Vector3d(thickness / 2, half.y() + thickness, height / 2)
                             : Eigen::Vector3d(half.x() + thickness, thickness / 2, height / 2);
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = along_y
                              ? Eigen::Vector3d(sign * (half.x() + thickness / 2), 0, height / 2)
                              : Eigen::Vector3d(0, sign * (half.y() + thickness / 2), height / 2);
    w.pose = world_T_basket * local;
    walls.push_back(w);
  }
  return walls;
}

bool insideBasket(const Eigen::Vector3d& point, const Eigen::Isometry3d& world_T_basket,
                  const Eigen::Vector2d& inner_size, double margin) {
  const Eigen::Vector3d p = world_T_basket.inverse() * point;
  return std::abs(p.x()) <= inner_size.x() / 2 - margin &&
         std::abs(p.y()) <= inner_size.y() / 2 - margin;
}

}  // namespace sim
}  // namespace haf_grasp
