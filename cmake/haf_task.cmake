# The clear-table task on a simulated world (included from CMakeLists.txt when the simulator,
# the planner and ROS are built): the sim_world and clear_table nodes, their launch files and
# rostests (doc/task.md). The ROS-free pieces are in haf_grasp_sim (sim::World, sim::TaskLoop)
# and haf_grasp_driver (driver::WorldBackend).
add_library(haf_grasp_ros_task
  src/ros/sim_world.cpp
  src/ros/clear_table.cpp
)
target_include_directories(haf_grasp_ros_task PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_include_directories(haf_grasp_ros_task SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(haf_grasp_ros_task PUBLIC haf_grasp_ros_planning haf_grasp_sim ${catkin_LIBRARIES})
target_compile_definitions(haf_grasp_ros_task PRIVATE
  HAF_GRASP_DEFAULT_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config/robots"
  HAF_GRASP_DEFAULT_GRIPPERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config/grippers")
add_dependencies(haf_grasp_ros_task ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

foreach(node sim_world clear_table)
  add_executable(${node} src/nodes/${node}_node.cpp)
  target_link_libraries(${node} PRIVATE haf_grasp_ros_task)
endforeach()
install(TARGETS haf_grasp_ros_task sim_world clear_table
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  foreach(launch_file clear_table.launch sim_world.launch)
    roslaunch_add_file_check(launch/${launch_file})
  endforeach()
  # The task on the simulated world: each robot clears a pile, basket mode, bad goals on an
  # empty table, preempt (test/ros/clear_table_test.py; trajectories at time_scale 10).
  foreach(t clear_table_pr2 clear_table_schunk_lwa clear_table_kuka_lwr clear_table_basket
            clear_table_bad_goals clear_table_preempt)
    add_rostest(test/ros/${t}.test DEPENDENCIES sim_world clear_table grasp_server
      approach_planner robot_driver)
  endforeach()
endif()
