#include "haf_grasp/sim/grasp_judge.hpp"

#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/physics.hpp"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace haf_grasp {
namespace sim {

namespace {

/// [m] pad gap below which the fingers count as closed on nothing: the slider limits stop
/// them 1 mm apart, and the limit is soft by a few hundredths of a millimetre.
constexpr double kClosedGap = 0.002;

/// Deepest penetration [m] (>= 0) of @p probe at @p pose into any body of @p world.
/// Bullet's contactTest() misses deep overlaps between convex hulls, so every convex
/// (child) shape is tested directly with GJK-EPA after an AABB check.
double deepestPenetration(btCollisionWorld& world, const btConvexShape& probe, const btTransform& pose, int* other) {
  btVector3 pmin, pmax;
  probe.getAabb(pose, pmin, pmax);
  double deepest = 0.0;
  auto test = [&](const btCollisionShape* shape, const btTransform& t, int index) {
    if (!shape->isConvex()) return;
    btVector3 smin, smax;
    shape->getAabb(t, smin, smax);
    if (!TestAabbAgainstAabb2(pmin, pmax, smin, smax)) return;
    btGjkEpaSolver2::sResults res;
    if (btGjkEpaSolver2::Penetration(&probe, pose, static_cast<const btConvexShape*>(shape), t, btVector3(0, 0, 1), res) &&
        -res.distance > deepest) {
      deepest = -res.distance;
      *other = index;
    }
  };
  const auto& objects = world.getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i) {
    const btCollisionObject* obj = objects[i];
    const btCollisionShape* shape = obj->getCollisionShape();
    if (shape->isCompound()) {
      const auto* compound = static_cast<const btCompoundShape*>(shape);
      for (int c = 0; c < compound->getNumChildShapes(); ++c)
        test(compound->getChildShape(c), obj->getWorldTransform() * compound->getChildTransform(c), obj->getUserIndex());
    } else {
      test(shape, obj->getWorldTransform(), obj->getUserIndex());
    }
  }
  return deepest;
}

std::string bodyName(int index) {
  if (index == kBodyTable) return "table";
  if (index == kBodyObstacle) return "obstacle";
  return "object " + std::to_string(index);
}

}  // namespace

std::string toString(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::kSuccess: return "success";
    case GraspOutcome::kApproachCollision: return "approach_collision";
    case GraspOutcome::kEmpty: return "empty";
    case GraspOutcome::kSlipped: return "slipped";
  }
  return "empty";
}

GraspJudge::GraspJudge(GripperParameters gripper, JudgeParameters params) : gripper_(std::move(gripper)), params_(params) {
  validateGripper(gripper_, gripper_.name);
}

JudgeResult GraspJudge::judge(const Scene& scene, const Grasp& grasp) const {
  const GripperParameters& g = gripper_;
  if (grasp.approach.norm() < 1e-9 || grasp.closing.norm() < 1e-9 || !grasp.center.allFinite())
    throw SimError(SimErrorCode::kBadInput, "grasp needs a finite centre and non-zero approach and closing vectors");
  const Eigen::Vector3d z = grasp.approach.normalized();
  Eigen::Vector3d x = grasp.closing - grasp.closing.dot(z) * z;
  if (x.norm() < 1e-6) throw SimError(SimErrorCode::kBadInput, "grasp closing direction is parallel to the approach");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rotation;
  rotation << x, y, z;
  const double opening = (grasp.opening_width > 0.0 && grasp.opening_width < g.max_opening) ? grasp.opening_width : g.max_opening;
  auto gripperPose = [&](double d) {  // tool centre point d past the grasp centre along the approach
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation;
    pose.translation() = grasp.center + d * z;
    return pose;
  };
  const double finger_offset = opening / 2 + g.finger_thickness / 2;
  const Eigen::Vector3d finger_half(g.finger_thickness / 2, g.finger_width / 2, g.finger_depth / 2);
  const Eigen::Vector3d palm_half(g.palm_width / 2, g.palm_height / 2, g.palm_depth / 2);
  const Eigen::Vector3d palm_centre(0, 0, -g.finger_depth - g.palm_depth / 2);
  const Eigen::Vector3d finger_centre[2] = {{-finger_offset, 0, -g.finger_depth / 2}, {finger_offset, 0, -g.finger_depth / 2}};
  auto box = [](const Eigen::Vector3d& h) {
    auto shape = std::make_unique<btBoxShape>(btVector3(h.x(), h.y(), h.z()));
    shape->setMargin(std::min(0.001, 0.4 * h.minCoeff()));  // inside the box (btBoxShape convention)
    shape->initializePolyhedralFeatures();
    return shape;
  };

  JudgeResult result;
  PhysicsParameters pp;
  pp.time_step = params_.time_step;
  pp.solver_iterations = params_.solver_iterations;

  // 1. Kinematic sweep of the open gripper against the static scene.
  {
    PhysicsWorld world(scene, pp, /*dynamic_objects=*/false);
    // The open gripper as three boxes in the gripper frame.
    std::vector<std::unique_ptr<btBoxShape>> parts;
    std::vector<Eigen::Vector3d> centres;
    parts.push_back(box(finger_half));
    centres.push_back(finger_centre[0]);
    parts.push_back(box(finger_half));
    centres.push_back(finger_centre[1]);
    parts.push_back(box(palm_half));
    centres.push_back(palm_centre);
    auto penetration = [&](double d, int* other) {
      const Eigen::Isometry3d pose = gripperPose(d);
      double deepest = 0.0;
      for (std::size_t p = 0; p < parts.size(); ++p) {
        Eigen::Isometry3d part_pose = pose;
        part_pose.translation() = pose * centres[p];
        int hit = 0;
        const double depth = deepestPenetration(world.world(), *parts[p], toBullet(part_pose), &hit);
        if (depth > deepest) {
          deepest = depth;
          *other = hit;
        }
      }
      return deepest;
    };
    const int approach_steps = static_cast<int>(std::ceil(params_.pregrasp_distance / params_.sweep_step));
    for (int i = 0; i <= approach_steps; ++i) {
      const double d = -params_.pregrasp_distance + params_.pregrasp_distance * i / approach_steps;
      int other = 0;
      if (penetration(d, &other) > params_.penetration_tolerance) {
        result.outcome = GraspOutcome::kApproachCollision;
        result.collision_with = bodyName(other);
        result.insertion = d;
        return result;
      }
    }
    double d = 0.0;
    const int insert_steps = static_cast<int>(std::ceil(g.finger_depth / params_.sweep_step));
    for (int i = 1; i <= insert_steps; ++i) {
      const double next = g.finger_depth * i / insert_steps;
      int other = 0;
      if (penetration(next, &other) > params_.penetration_tolerance) break;
      d = next;
    }
    result.insertion = d - params_.standoff;
  }

  // 2. Close with force, lift and hold in the dynamic world.
  pp.polyhedral_contacts = true;
  PhysicsWorld world(scene, pp, /*dynamic_objects=*/true);
  const Eigen::Isometry3d grasp_pose = gripperPose(result.insertion);
  Eigen::Isometry3d palm_pose = grasp_pose;
  palm_pose.translation() = grasp_pose * palm_centre;
  btRigidBody* palm = world.addBody(box(palm_half), 0.0, palm_pose);
  palm->setCollisionFlags(palm->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  palm->setActivationState(DISABLE_DEACTIVATION);
  palm->setUserIndex(kBodyGripper);
  btRigidBody* fingers[2];
  btSliderConstraint* sliders[2];
  for (int i = 0; i < 2; ++i) {
    Eigen::Isometry3d finger_pose = grasp_pose;
    finger_pose.translation() = grasp_pose * finger_centre[i];
    fingers[i] = world.addBody(box(finger_half), g.finger_mass, finger_pose);
    fingers[i]->setGravity(btVector3(0, 0, 0));
    fingers[i]->setFriction(g.finger_friction);
    fingers[i]->setActivationState(DISABLE_DEACTIVATION);
    fingers[i]->setUserIndex(kBodyGripper - 1 - i);
    btTransform in_palm;
    in_palm.setIdentity();
    const Eigen::Vector3d rel = finger_centre[i] - palm_centre;
    in_palm.setOrigin(btVector3(rel.x(), rel.y(), rel.z()));
    btTransform in_finger;
    in_finger.setIdentity();
    auto slider = std::make_unique<btSliderConstraint>(*palm, *fingers[i], in_palm, in_finger, true);
    btSliderConstraint* s = slider.get();
    const double travel = opening / 2 - 0.0005;
    const double sign = i == 0 ? 1.0 : -1.0;  // finger 0 sits at -x and closes towards +x
    s->setLowerLinLimit(sign > 0 ? 0.0 : -travel);
    s->setUpperLinLimit(sign > 0 ? travel : 0.0);
    s->setLowerAngLimit(0.0);
    s->setUpperAngLimit(0.0);
    s->setPoweredLinMotor(true);
    s->setTargetLinMotorVelocity(sign * g.closing_speed);
    s->setMaxLinMotorForce(g.closing_force);
    world.addConstraint(std::move(slider), /*disable_linked_collisions=*/true);
    sliders[i] = s;
  }

  std::vector<double> start_z;
  for (std::size_t i = 0; i < world.objectCount(); ++i) start_z.push_back(world.objectPose(i).translation().z());

  const int max_close = static_cast<int>(std::lround(params_.max_close_time / params_.time_step));
  const int window = std::max(1, static_cast<int>(std::lround(0.05 / params_.time_step)));
  double last[2] = {0.0, 0.0};
  for (int step = 1; step <= max_close; ++step) {
    world.step();
    ++result.sim_steps;
    if (step % window == 0) {
      const double p0 = sliders[0]->getLinearPos(), p1 = sliders[1]->getLinearPos();
      const bool still = std::abs(p0 - last[0]) < 2e-4 && std::abs(p1 - last[1]) < 2e-4;
      last[0] = p0;
      last[1] = p1;
      if (still && step >= 2 * window) break;
    }
  }
  {
    const Eigen::Isometry3d inv = grasp_pose.inverse();
    const Eigen::Vector3d a = inv * fromBullet(fingers[0]->getWorldTransform()).translation();
    const Eigen::Vector3d b = inv * fromBullet(fingers[1]->getWorldTransform()).translation();
    result.final_opening = std::max(0.0, b.x() - a.x() - g.finger_thickness);
  }
  std::map<int, int> touching;  // object id -> bit mask of the fingers it touches
  btDispatcher* dispatcher = world.world().getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    for (int f = 0; f < 2; ++f) {
      const btCollisionObject* other = a == fingers[f] ? b : (b == fingers[f] ? a : nullptr);
      if (!other || other->getUserIndex() < 0) continue;
      for (int c = 0; c < manifold->getNumContacts(); ++c)
        if (manifold->getContactPoint(c).getDistance() < 0.001) touching[other->getUserIndex()] |= 1 << f;
    }
  }
  for (const auto& entry : touching) result.touched_ids.push_back(entry.first);
  // Fully closed fingers hold nothing, whatever one of them may have pushed aside.
  if (result.touched_ids.empty() || result.final_opening < kClosedGap) {
    result.outcome = GraspOutcome::kEmpty;
    return result;
  }

  const int lift_steps = std::max(1, static_cast<int>(std::lround(params_.lift_height / params_.lift_speed / params_.time_step)));
  for (int step = 1; step <= lift_steps; ++step) {
    Eigen::Isometry3d p = palm_pose;
    p.translation().z() += params_.lift_height * step / lift_steps;
    palm->setWorldTransform(toBullet(p));
    world.step();
    ++result.sim_steps;
  }
  const int hold_steps = static_cast<int>(std::lround(params_.hold_time / params_.time_step));
  world.step(hold_steps);
  result.sim_steps += hold_steps;
  for (std::size_t i = 0; i < world.objectCount(); ++i)
    if (world.objectPose(i).translation().z() - start_z[i] > params_.held_height) result.held_ids.push_back(scene.objects[i].id);
  result.outcome = result.held_ids.empty() ? GraspOutcome::kSlipped : GraspOutcome::kSuccess;
  return result;
}

}  // namespace sim
}  // namespace haf_grasp
