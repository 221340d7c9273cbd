# Core: height grids, features, classifier, weighting, grasp search (ROS-free).
haf_add_ros_free_library(haf_grasp_core
  src/core/height_grid.cpp
  src/core/features.cpp
  src/core/classifier.cpp
  src/core/weighting.cpp
  src/core/table_frame.cpp
  src/core/grasp_detector.cpp
)
target_include_directories(haf_grasp_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${LIBSVM_INCLUDE_DIR})
target_link_libraries(haf_grasp_core PUBLIC Eigen3::Eigen ${PCL_LIBRARIES} ${LIBSVM_LIBRARY} Threads::Threads)
