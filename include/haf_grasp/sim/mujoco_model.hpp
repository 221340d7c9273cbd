// MJCF text of a scene (and optionally the hand) for MuJoCo 2.2.2, which has no model-editing
// API: the world is written as XML in memory and compiled with mj_loadXML from a virtual file.
//
// Names: objects are bodies "object<i>" (i = index in scene.objects) with one mesh geom per
// convex part; the table is the plane "table", obstacles are boxes "obstacle<i>"; the hand is the
// body "hand" (geom "palm") with the bodies/joints/actuators "finger0", "finger1", and the
// joints/actuators "lift" and "approach".
#pragma once

#include "haf_grasp/sim/physics.hpp"

#include <string>

namespace haf_grasp {
namespace sim {

std::string sceneMjcf(const Scene& scene, const PhysicsParameters& params, const HandSpec* hand);

/// True if @p object is static in a world with @p hand (see HandSpec::dynamic_radius).
bool frozenObject(const SceneObject& object, const HandSpec* hand);

}  // namespace sim
}  // namespace haf_grasp
