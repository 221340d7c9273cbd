# The haf_grasp Python module (pybind11, doc/python.md). Included by the top CMakeLists.txt
# when HAF_BUILD_PYTHON is ON (after haf_core, haf_planning and haf_tests).
#
# Layout in the devel space (${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}, on
# PYTHONPATH after `source devel/setup.bash`), shared with the generated ROS messages:
#   haf_grasp/__init__.py            ours (src/python/haf_grasp/__init__.py): loads _core lazily
#   haf_grasp/_core.cpython-*.so     the extension
#   haf_grasp/msg/, haf_grasp/srv/   genpy's messages and services
# genpy writes an empty haf_grasp/__init__.py at configure time only when there is none, and
# generate_messages() runs before this file, so ours replaces it and stays.
find_package(pybind11 CONFIG REQUIRED)

set(HAF_PYTHON_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
set(HAF_PYTHON_PACKAGE_DIR ${HAF_PYTHON_DIR}/haf_grasp)

set(haf_python_sources src/python/module.cpp src/python/conversions.cpp
  src/python/detector_bindings.cpp)
if(TARGET haf_grasp_planning)
  list(APPEND haf_python_sources src/python/planner_bindings.cpp)
endif()
# NO_EXTRAS: no link-time optimisation (its serial LTRANS step is slow on two cores; the
# module is a thin layer over the libraries, which are not LTO-built either).
pybind11_add_module(haf_grasp_python MODULE NO_EXTRAS ${haf_python_sources})
set_target_properties(haf_grasp_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${HAF_PYTHON_PACKAGE_DIR})
# -Wno-maybe-uninitialized: GCC 12 false positive inside pybind11's Eigen caster (eigen/matrix.h).
target_compile_options(haf_grasp_python PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_free_guard.hpp
  -Wno-maybe-uninitialized)
target_compile_definitions(haf_grasp_python PRIVATE
  HAF_GRASP_VERSION="${PROJECT_VERSION}"
  HAF_GRASP_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/model")
target_link_libraries(haf_grasp_python PRIVATE haf_grasp_core)
if(TARGET haf_grasp_planning)
  target_link_libraries(haf_grasp_python PRIVATE haf_grasp_planning)
  target_compile_definitions(haf_grasp_python PRIVATE HAF_PYTHON_WITH_PLANNING
    HAF_GRASP_DEFAULT_ROBOTS_DIR="${HAF_ROBOTS_DIR}")
endif()

configure_file(src/python/haf_grasp/__init__.py ${HAF_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)
add_custom_command(TARGET haf_grasp_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
    ${CMAKE_CURRENT_SOURCE_DIR}/src/python/haf_grasp/__init__.py ${HAF_PYTHON_PACKAGE_DIR}/__init__.py)

install(TARGETS haf_grasp_python LIBRARY DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION}/haf_grasp)
install(FILES src/python/haf_grasp/__init__.py DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION}/haf_grasp)

if(CATKIN_ENABLE_TESTING)
  # The test compares with haf_detect / haf_plan on the shared clouds: missing data fails.
  set(haf_python_test_deps haf_grasp_python haf_detect)
  set(haf_python_test_env PYTHONPATH=${HAF_PYTHON_DIR} HAF_SHARED_DIR=${HAF_SHARED_DIR}
    HAF_DETECT_BIN=$<TARGET_FILE:haf_detect>)
  if(TARGET haf_plan)
    list(APPEND haf_python_test_deps haf_plan)
    list(APPEND haf_python_test_env HAF_PLAN_BIN=$<TARGET_FILE:haf_plan>)
  endif()
  haf_add_pytest(test/python/test_python_api.py
    DEPENDENCIES ${haf_python_test_deps} ENV ${haf_python_test_env})
endif()
