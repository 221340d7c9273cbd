# Approach planning on ROS (included from CMakeLists.txt when HAF_BUILD_ROS and HAF_BUILD_PLANNING
# are ON): the ROS-free trajectory driver (haf_grasp_driver: DriverBackend, SimBackend, Driver),
# the approach_planner / robot_driver / pick_client nodes, pipeline.launch and their tests.
# The planning itself is haf_grasp_planning (cmake/haf_planning.cmake).
if(NOT TARGET haf_grasp_planning)
  message(FATAL_ERROR "cmake/haf_ros_planning.cmake needs haf_grasp_planning (cmake/haf_planning.cmake)")
endif()

# --- ROS-free driver core ------------------------------------------------------------------
haf_add_ros_free_library(haf_grasp_driver
  src/driver/sim_backend.cpp
  src/driver/driver.cpp
  src/driver/world_backend.cpp
)
target_link_libraries(haf_grasp_driver PUBLIC haf_grasp_planning)

# --- ROS layer -----------------------------------------------------------------------------
find_package(catkin REQUIRED COMPONENTS
  roscpp actionlib actionlib_msgs geometry_msgs sensor_msgs std_msgs trajectory_msgs
  visualization_msgs tf2 tf2_ros tf2_eigen rosbag dynamic_reconfigure)

add_library(haf_grasp_ros_planning
  src/ros/trajectory_conversions.cpp
  src/ros/planning_markers.cpp
  src/ros/approach_planner.cpp
  src/ros/robot_driver.cpp
  src/ros/pick_client.cpp
  src/ros/pick_steps.cpp
)
target_include_directories(haf_grasp_ros_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_include_directories(haf_grasp_ros_planning SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(haf_grasp_ros_planning PUBLIC haf_grasp_ros haf_grasp_planning haf_grasp_driver
  ${catkin_LIBRARIES})  # urdfdom (urdf_parser) comes with haf_grasp_planning
target_compile_definitions(haf_grasp_ros_planning PRIVATE
  HAF_GRASP_DEFAULT_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config/robots"
  HAF_GRASP_DEMO_CLOUD="${CMAKE_CURRENT_SOURCE_DIR}/data/demo/synthetic_scene.pcd")
add_dependencies(haf_grasp_ros_planning ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg
  ${catkin_EXPORTED_TARGETS})

foreach(node approach_planner robot_driver pick_client)
  add_executable(${node} src/nodes/${node}_node.cpp)
  target_link_libraries(${node} PRIVATE haf_grasp_ros_planning)
endforeach()

install(TARGETS haf_grasp_driver haf_grasp_ros_planning approach_planner robot_driver pick_client
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Driver core: interpolation, refusals, preemption (explicit times, no ROS master).
  catkin_add_gtest(driver_test test/driver/driver_test.cpp)
  target_link_libraries(driver_test haf_grasp_driver gtest_main)
  target_compile_definitions(driver_test PRIVATE HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # World backend: the grasp handed to the world at the closing, the gripper reading after it.
  catkin_add_gtest(world_backend_test test/driver/world_backend_test.cpp)
  target_link_libraries(world_backend_test haf_grasp_driver haf_grasp_sim gtest_main)
  target_compile_definitions(world_backend_test PRIVATE HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  foreach(launch_file pipeline.launch approach_planner.launch robot_driver.launch)
    roslaunch_add_file_check(launch/${launch_file})
  endforeach()
  # Node tests: one gtest executable; one .test per robot (each starts its own pipeline) and
  # one for the bad inputs.
  add_rostest_gtest(pipeline_rostest test/ros/pipeline_pr2.test test/ros/pipeline_test.cpp)
  target_link_libraries(pipeline_rostest haf_grasp_ros_planning gtest)
  target_compile_definitions(pipeline_rostest PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
    HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" PICK_CLIENT_BIN="$<TARGET_FILE:pick_client>"
    ROBOT_DRIVER_BIN="$<TARGET_FILE:robot_driver>")
  add_dependencies(pipeline_rostest grasp_server approach_planner robot_driver pick_client)
  foreach(t pipeline_schunk_lwa.test pipeline_kuka_lwr.test pipeline_bad_input.test)
    add_rostest(test/ros/${t} DEPENDENCIES pipeline_rostest)
  endforeach()
  # Every node with no parameters (as under plain rosrun), zero goal fields, dynamic_reconfigure,
  # feedback, pick_client: a Python rostest (test/ros/defaults_test.py).
  add_rostest(test/ros/defaults.test DEPENDENCIES grasp_server approach_planner robot_driver pick_client)
endif()
