// The parts of the haf_grasp Python module (src/python/module.cpp puts them together).
#pragma once

#include <pybind11/pybind11.h>

namespace haf_grasp {
namespace python {

/// Grasp, DetectionResult, Detector, load_cloud.
void bindDetection(pybind11::module_& m);
/// Planner, PlanResult, Trajectory, robots() and RobotModelError.
void bindPlanning(pybind11::module_& m);

}  // namespace python
}  // namespace haf_grasp
