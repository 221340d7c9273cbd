// A single-threaded Bullet world holding a scene: static table and obstacles, dynamic objects.
// Determinism: fixed time step, one sub-step, objects inserted in scene order.
#pragma once

#include "haf_grasp/sim/scene.hpp"

#include <memory>
#include <vector>

class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionObject;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btDiscreteDynamicsWorld;
class btRigidBody;
class btSequentialImpulseConstraintSolver;
class btTransform;
class btTypedConstraint;

namespace haf_grasp {
namespace sim {

/// btCollisionObject::getUserIndex() of the bodies: object id (>= 0), or one of these.
constexpr int kBodyTable = -1;
constexpr int kBodyObstacle = -2;
constexpr int kBodyGripper = -10;

struct PhysicsParameters {
  double time_step = 1.0 / 240.0;  ///< [s]
  int solver_iterations = 20;
  double gravity = 9.81;           ///< [m/s^2]
  double object_friction = 0.6;    ///< Coulomb coefficient (Bullet multiplies the two bodies')
  double table_friction = 0.6;
  double collision_margin = 0.0005; ///< [m] hull margin (Bullet's default 4 cm is far too big for household objects)
  /// Separating-axis contacts with face clipping between hulls: whole contact patches, needed
  /// when fingers squeeze an object; several times slower, so settling leaves it off (GJK).
  bool polyhedral_contacts = false;
};

class PhysicsWorld {
 public:
  /// @param dynamic_objects false: objects are static (for collision queries only).
  PhysicsWorld(const Scene& scene, const PhysicsParameters& params, bool dynamic_objects = true);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  void step(int steps = 1);
  /// True if every object is asleep or slower than the given speeds [m/s], [rad/s].
  bool atRest(double linear_speed, double angular_speed) const;
  Eigen::Isometry3d objectPose(std::size_t index) const;  ///< world_T_object of scene.objects[index]
  /// Copies the object poses back into @p scene (same object order as at construction).
  void writePoses(Scene& scene) const;

  btDiscreteDynamicsWorld& world() { return *world_; }
  btRigidBody* objectBody(std::size_t index) { return objects_[index]; }
  std::size_t objectCount() const { return objects_.size(); }
  /// Adds a body whose shape this world keeps alive. mass 0 = static or kinematic.
  btRigidBody* addBody(std::unique_ptr<btCollisionShape> shape, double mass, const Eigen::Isometry3d& pose);
  /// Adds a constraint that this world keeps alive (and removes before its bodies).
  btTypedConstraint* addConstraint(std::unique_ptr<btTypedConstraint> constraint, bool disable_linked_collisions);
  const PhysicsParameters& parameters() const { return params_; }

 private:
  PhysicsParameters params_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<btRigidBody*> objects_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
};

/// Collision shape of a model: a compound of its convex parts. Hulls of at most 48 vertices
/// get polyhedral features when @p polyhedral (separating-axis contacts) and margin @p margin;
/// larger hulls use GJK with a 3 mm margin taken inside the hull.
std::unique_ptr<btCollisionShape> makeObjectShape(const ObjectModel& model, double margin, bool polyhedral,
                                                  std::vector<std::unique_ptr<btCollisionShape>>& children);

btTransform toBullet(const Eigen::Isometry3d& pose);
Eigen::Isometry3d fromBullet(const btTransform& t);

}  // namespace sim
}  // namespace haf_grasp
