cmake_minimum_required(VERSION 3.16)
project(haf_grasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra -Wpedantic)
include(cmake/haf_sanitizers.cmake)  # -DHAF_SANITIZE=address|thread (doc/reliability.md)

# Read-only shared data beside the checkout (real clouds, meshes). Tests that need it fail with a
# message naming the missing file when it is absent; nothing from it is ever copied into the project.
get_filename_component(HAF_DEFAULT_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" ABSOLUTE)
set(HAF_SHARED_DIR "${HAF_DEFAULT_SHARED_DIR}" CACHE PATH "Folder holding the shared data/ tree")

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs sensor_msgs actionlib_msgs trajectory_msgs
  dynamic_reconfigure)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)

add_message_files(FILES Grasp.msg ClearTableAttempt.msg)
add_service_files(FILES GripperCommand.srv ExecuteGrasp.srv CaptureClouds.srv GetObjectCloud.srv
  ResetWorld.srv)
add_action_files(FILES CalcGrasps.action PlanGrasp.action ExecuteTrajectory.action ClearTable.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs actionlib_msgs trajectory_msgs)
# Run-time parameters of grasp_server and approach_planner (doc/ros.md, doc/pipeline.md).
generate_dynamic_reconfigure_options(cfg/GraspServer.cfg cfg/ApproachPlanner.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES haf_grasp_core
  CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs actionlib_msgs trajectory_msgs
    dynamic_reconfigure
)

# --- ROS-free libraries ------------------------------------------------------------------
# haf_add_ros_free_library(<name> <sources...>): a library that may not use ROS. It links no
# catkin library, and cmake/ros_free_guard.hpp is force-included so that any ROS identifier
# (e.g. from an accidental #include <ros/ros.h>) is a compile error.
function(haf_add_ros_free_library name)
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(${name} PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_free_guard.hpp)
endfunction()

# Self-check of the guard: Debian puts ROS headers in /usr/include, so the guard (not the
# include path) is what keeps ROS out of the core. Make sure it really rejects them.
if(EXISTS /usr/include/ros/ros.h AND NOT HAF_GUARD_CHECKED)
  set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # compile only: no ROS libraries to link
  try_compile(HAF_GUARD_LEAKS ${CMAKE_BINARY_DIR}/ros_guard_probe
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_include_probe.cpp
    COMPILE_DEFINITIONS -include ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_free_guard.hpp
    CXX_STANDARD 17)
  try_compile(HAF_GUARD_CONTROL ${CMAKE_BINARY_DIR}/ros_guard_control
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros_include_probe.cpp CXX_STANDARD 17)
  if(HAF_GUARD_LEAKS)
    message(FATAL_ERROR "cmake/ros_free_guard.hpp no longer rejects <ros/ros.h>")
  elseif(NOT HAF_GUARD_CONTROL)
    message(WARNING "<ros/ros.h> does not compile even without the guard: guard not verified")
  endif()
  set(HAF_GUARD_CHECKED ON CACHE INTERNAL "ROS guard verified")
  unset(CMAKE_TRY_COMPILE_TARGET_TYPE)
endif()

include(cmake/haf_core.cmake)
option(HAF_BUILD_SIM "Build the simulation library and haf_sim" ON)
option(HAF_BUILD_ROS "Build the ROS nodes" ON)
if(HAF_BUILD_SIM)
  include(cmake/haf_sim.cmake)
endif()
option(HAF_BUILD_PLANNING "Build the approach planner (FCL, OMPL, urdfdom, KDL)" ON)
if(HAF_BUILD_PLANNING)
  include(cmake/haf_planning.cmake)
endif()
include(cmake/haf_tests.cmake)
option(HAF_BUILD_PYTHON "Build the haf_grasp Python module (pybind11)" ON)
if(HAF_BUILD_PYTHON)
  include(cmake/haf_python.cmake)
endif()
if(HAF_BUILD_ROS)
  include(cmake/haf_ros.cmake)
  if(HAF_BUILD_PLANNING)
    include(cmake/haf_ros_planning.cmake)
    if(HAF_BUILD_SIM)
      include(cmake/haf_task.cmake)
    endif()
  endif()
endif()
