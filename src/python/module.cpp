// The haf_grasp._core extension module; src/python/haf_grasp/__init__.py re-exports it.
#include "bindings.hpp"
#include "conversions.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "haf_grasp: grasps for unknown objects from point clouds (Height Accumulated Features), "
      "and approach planning. See doc/python.md.";
  m.attr("__version__") = HAF_GRASP_VERSION;
  m.attr("DEFAULT_MODEL_DIR") = HAF_GRASP_DEFAULT_MODEL_DIR;
  haf_grasp::python::registerExceptions(m);
  haf_grasp::python::bindDetection(m);
#ifdef HAF_PYTHON_WITH_PLANNING
  haf_grasp::python::bindPlanning(m);
#endif
}
