# ROS 1 layer (included from CMakeLists.txt when HAF_BUILD_ROS=ON): converters, the grasp_server
# and grasp_client nodes, markers, launch files and rostests. The algorithms stay in
# haf_grasp_core; everything here links haf_grasp_core and ${catkin_LIBRARIES}.
find_package(catkin REQUIRED COMPONENTS
  roscpp actionlib actionlib_msgs geometry_msgs sensor_msgs std_msgs std_srvs visualization_msgs
  tf2 tf2_ros tf2_eigen rosbag dynamic_reconfigure)

add_library(haf_grasp_ros
  src/ros/conversions.cpp
  src/ros/markers.cpp
  src/ros/parameters.cpp
  src/ros/grasp_server.cpp
  src/ros/grasp_client.cpp
)
target_include_directories(haf_grasp_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_include_directories(haf_grasp_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(haf_grasp_ros PUBLIC haf_grasp_core ${catkin_LIBRARIES})
target_compile_definitions(haf_grasp_ros PRIVATE
  HAF_GRASP_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/model")
add_dependencies(haf_grasp_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

foreach(node grasp_server grasp_client)
  add_executable(${node} src/nodes/${node}_node.cpp)
  target_link_libraries(${node} PRIVATE haf_grasp_ros)
endforeach()

install(TARGETS haf_grasp_ros grasp_server grasp_client
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/grasp_client.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  foreach(launch_file demo.launch rviz.launch grasp_server.launch)
    roslaunch_add_file_check(launch/${launch_file})
  endforeach()
  # Node tests: one gtest executable, several .test files (each starts its own server).
  add_rostest_gtest(grasp_server_rostest test/ros/grasp_server.test test/ros/grasp_server_test.cpp)
  target_link_libraries(grasp_server_rostest haf_grasp_ros gtest)
  target_compile_definitions(grasp_server_rostest PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
    HAF_DEVEL_PYTHON_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}"
    HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" HAF_DETECT_BIN="$<TARGET_FILE:haf_detect>" GRASP_CLIENT_BIN="$<TARGET_FILE:grasp_client>")
  add_dependencies(grasp_server_rostest haf_detect grasp_server grasp_client)
  add_rostest(test/ros/grasp_server_memory.test DEPENDENCIES grasp_server_rostest)
  # Several views (additional_clouds) and object_model: views rendered by the simulator.
  if(TARGET haf_grasp_sim)
    add_rostest_gtest(multi_view_rostest test/ros/multi_view.test test/ros/multi_view_test.cpp
      test/ros/object_model_test.cpp)
    target_link_libraries(multi_view_rostest haf_grasp_ros haf_grasp_sim gtest)
    target_compile_definitions(multi_view_rostest PRIVATE
      HAF_DEVEL_PYTHON_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}"
      HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" HAF_DETECT_BIN="$<TARGET_FILE:haf_detect>"
      GRASP_CLIENT_BIN="$<TARGET_FILE:grasp_client>")
    add_dependencies(multi_view_rostest haf_detect grasp_server grasp_client)
    add_rostest(test/ros/object_model.test DEPENDENCIES multi_view_rostest)
    add_rostest(test/ros/sensor_origin.test DEPENDENCIES multi_view_rostest)
  endif()
  catkin_add_gtest(cloud_conversion_fuzz_regression_test test/unit/cloud_conversion_fuzz_regression_test.cpp)
  target_link_libraries(cloud_conversion_fuzz_regression_test haf_grasp_ros gtest_main)
endif()
