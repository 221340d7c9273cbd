# Approach planner (ROS-free): robot models (urdfdom + yaml-cpp), kinematics (orocos-kdl),
# collision world (FCL 0.7), joint-space paths (OMPL 1.5). Included by the top CMakeLists.txt
# when HAF_BUILD_PLANNING is ON.
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_library(HAF_URDFDOM_MODEL_LIBRARY NAMES urdfdom_model REQUIRED)
find_path(HAF_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h REQUIRED)

# The robots shipped with the package (config/robots/<name>/robot.{urdf,yaml}); passed to the
# CLI, tests and benchmark as a compile definition (the library itself reads no fixed path).
set(HAF_ROBOTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config/robots")

# collision.cpp includes FCL, whose headers use the identifier `tf2`: it gets the guard after
# FCL (cmake/planning_fcl_prelude.hpp) instead of before everything.
add_library(haf_grasp_planning_fcl OBJECT src/planning/collision.cpp)
target_include_directories(haf_grasp_planning_fcl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(haf_grasp_planning_fcl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(haf_grasp_planning_fcl PRIVATE Eigen3::Eigen fcl)
target_compile_options(haf_grasp_planning_fcl PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/cmake/planning_fcl_prelude.hpp)

haf_add_ros_free_library(haf_grasp_planning
  src/planning/robot_model.cpp
  src/planning/trajectory.cpp
  src/planning/kinematics.cpp
  src/planning/approach.cpp
  src/planning/planner.cpp
  $<TARGET_OBJECTS:haf_grasp_planning_fcl>
)
target_include_directories(haf_grasp_planning SYSTEM PUBLIC
  ${HAF_URDFDOM_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(haf_grasp_planning PUBLIC haf_grasp_core
  ${HAF_URDFDOM_MODEL_LIBRARY} ${orocos_kdl_LIBRARIES} fcl ${OMPL_LIBRARIES} yaml-cpp tinyxml2::tinyxml2)

add_executable(haf_plan src/cli/haf_plan.cpp)
target_link_libraries(haf_plan PRIVATE haf_grasp_planning)
target_compile_definitions(haf_plan PRIVATE
  HAF_GRASP_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/model"
  HAF_GRASP_DEFAULT_ROBOTS_DIR="${HAF_ROBOTS_DIR}")

if(CATKIN_ENABLE_TESTING)
  foreach(t robot_model_test trajectory_test kinematics_test approach_test planner_test haf_plan_cli_test)
    catkin_add_gtest(${t} test/planning/${t}.cpp)
    target_link_libraries(${t} haf_grasp_planning gtest_main)
    target_compile_definitions(${t} PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
      HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" HAF_ROBOTS_DIR="${HAF_ROBOTS_DIR}"
      HAF_PLAN_BIN="$<TARGET_FILE:haf_plan>")
  endforeach()
  add_dependencies(haf_plan_cli_test haf_plan)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(planning_bench EXCLUDE_FROM_ALL bench/planning_bench.cpp)
  target_link_libraries(planning_bench PRIVATE haf_grasp_planning benchmark::benchmark)
  target_compile_definitions(planning_bench PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
    HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" HAF_ROBOTS_DIR="${HAF_ROBOTS_DIR}")
endif()

install(TARGETS haf_grasp_planning haf_plan
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config/robots DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
