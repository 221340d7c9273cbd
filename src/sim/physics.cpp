#include "haf_grasp/sim/physics.hpp"

#include <algorithm>

#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

namespace haf_grasp {
namespace sim {

namespace {
constexpr int kMaxHullVertices = 48;
constexpr double kDetailedMargin = 0.003;  // [m]
}  // namespace

btTransform toBullet(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.rotation();
  const Eigen::Vector3d t = pose.translation();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, btVector3(t.x(), t.y(), t.z()));
}

Eigen::Isometry3d fromBullet(const btTransform& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = b[i][j];
  // Re-orthonormalise: single-precision Bullet drifts slightly from a rotation.
  pose.linear() = Eigen::Quaterniond(r).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  return pose;
}

std::unique_ptr<btCollisionShape> makeObjectShape(const ObjectModel& model, double margin, bool polyhedral,
                                                  std::vector<std::unique_ptr<btCollisionShape>>& children) {
  // Two contact paths, chosen per hull (both measured on squeezed objects, see doc/simulation.md):
  //  - simple hulls (<= kMaxHullVertices: boxes, cylinders, segments) get polyhedral features,
  //    so pairs of them meet by separating axes and face clipping: whole contact patches;
  //    with GJK's one point per step, squeezed cylinders squirt out sideways.
  //  - detailed hulls (spheres, scanned meshes) keep GJK: clipping their many near-coplanar
  //    faces let fingers sink through them. GJK is reliable only while the overlap stays
  //    within the margins, so the hull is shrunk by up to kDetailedMargin (clamped for thin
  //    parts) and inflated back by the same margin: same surface, slightly rounded edges.
  auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(model.convex_parts.size()));
  for (const auto& part : model.convex_parts) {
    auto hull = std::make_unique<btConvexHullShape>();
    if (static_cast<int>(part.size()) <= kMaxHullVertices) {
      for (const auto& v : part) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
      hull->setMargin(margin);
      hull->recalcLocalAabb();
      if (polyhedral) hull->initializePolyhedralFeatures();
    } else {
      std::vector<double> coords;
      for (const auto& v : part) coords.insert(coords.end(), {v.x(), v.y(), v.z()});
      btConvexHullComputer computer;
      const double shrink =
          computer.compute(coords.data(), 3 * sizeof(double), static_cast<int>(part.size()), kDetailedMargin, 0.3);
      if (shrink > 1e-5 && computer.vertices.size() >= 4) {
        for (int i = 0; i < computer.vertices.size(); ++i) hull->addPoint(computer.vertices[i], false);
        hull->setMargin(shrink);
      } else {
        for (const auto& v : part) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
        hull->setMargin(margin);
      }
      hull->recalcLocalAabb();
    }
    btTransform identity;
    identity.setIdentity();
    compound->addChildShape(identity, hull.get());
    children.push_back(std::move(hull));
  }
  return compound;
}

PhysicsWorld::PhysicsWorld(const Scene& scene, const PhysicsParameters& params, bool dynamic_objects)
    : params_(params) {
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, -params.gravity));
  world_->getSolverInfo().m_numIterations = params.solver_iterations;
  // Deterministic solver order (no random shuffling of constraints).
  world_->getSolverInfo().m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  // Separating-axis test + polygon clipping for polyhedra: whole contact patches instead of
  // GJK's one point per step, which lets squeezed boxes rock and slip.
  world_->getDispatchInfo().m_enableSatConvex = params.polyhedral_contacts;

  const double table_thickness = 0.05;
  Eigen::Isometry3d table_pose = Eigen::Isometry3d::Identity();
  table_pose.translation() = Eigen::Vector3d(0, 0, -table_thickness / 2);
  auto table_shape = std::make_unique<btBoxShape>(btVector3(scene.table_half_size, scene.table_half_size, table_thickness / 2));
  table_shape->setMargin(0.004);  // Bullet's default 4 cm would exceed the half thickness
  if (params.polyhedral_contacts) table_shape->initializePolyhedralFeatures();
  btRigidBody* table = addBody(std::move(table_shape), 0.0, table_pose);
  table->setFriction(params.table_friction);
  table->setUserIndex(kBodyTable);
  for (const auto& obstacle : scene.obstacles) {
    const auto& h = obstacle.half_extents;
    auto shape = std::make_unique<btBoxShape>(btVector3(h.x(), h.y(), h.z()));
    shape->setMargin(std::min(0.004, 0.5 * h.minCoeff()));
    if (params.polyhedral_contacts) shape->initializePolyhedralFeatures();
    btRigidBody* body = addBody(std::move(shape), 0.0, obstacle.pose);
    body->setFriction(params.table_friction);
    body->setUserIndex(kBodyObstacle);
  }
  for (const auto& object : scene.objects) {
    btRigidBody* body = addBody(makeObjectShape(*object.model, params.collision_margin, params.polyhedral_contacts, shapes_),
                                dynamic_objects ? object.model->mass : 0.0, object.pose);
    body->setFriction(params.object_friction);
    body->setUserIndex(object.id);
    // Rolling friction is a length (torque = coefficient x normal force): large values hold
    // boxes balanced on an edge; this one only stops spheres and cylinders from rolling away.
    body->setRollingFriction(0.002);
    body->setSpinningFriction(0.002);
    body->setDamping(0.05, 0.2);
    // Bullet's default sleeping thresholds (0.8 m/s, 1 rad/s) freeze slowly toppling objects.
    body->setSleepingThresholds(0.005, 0.02);
    objects_.push_back(body);
  }
}

PhysicsWorld::~PhysicsWorld() {
  for (int i = world_->getNumConstraints() - 1; i >= 0; --i) world_->removeConstraint(world_->getConstraint(i));
  for (auto& body : bodies_) world_->removeRigidBody(body.get());
}

btRigidBody* PhysicsWorld::addBody(std::unique_ptr<btCollisionShape> shape, double mass, const Eigen::Isometry3d& pose) {
  btVector3 inertia(0, 0, 0);
  if (mass > 0.0) shape->calculateLocalInertia(mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape.get(), inertia);
  info.m_startWorldTransform = toBullet(pose);
  auto body = std::make_unique<btRigidBody>(info);
  world_->addRigidBody(body.get());
  btRigidBody* raw = body.get();
  shapes_.push_back(std::move(shape));
  bodies_.push_back(std::move(body));
  return raw;
}

btTypedConstraint* PhysicsWorld::addConstraint(std::unique_ptr<btTypedConstraint> constraint, bool disable_linked_collisions) {
  world_->addConstraint(constraint.get(), disable_linked_collisions);
  constraints_.push_back(std::move(constraint));
  return constraints_.back().get();
}

void PhysicsWorld::step(int steps) {
  for (int i = 0; i < steps; ++i) world_->stepSimulation(params_.time_step, 0, params_.time_step);
}

bool PhysicsWorld::atRest(double linear_speed, double angular_speed) const {
  for (const btRigidBody* body : objects_) {
    if (!body->isActive()) continue;
    if (body->getLinearVelocity().length() > linear_speed || body->getAngularVelocity().length() > angular_speed)
      return false;
  }
  return true;
}

Eigen::Isometry3d PhysicsWorld::objectPose(std::size_t index) const {
  return fromBullet(objects_[index]->getWorldTransform());
}

void PhysicsWorld::writePoses(Scene& scene) const {
  for (std::size_t i = 0; i < objects_.size() && i < scene.objects.size(); ++i) scene.objects[i].pose = objectPose(i);
}

}  // namespace sim
}  // namespace haf_grasp
