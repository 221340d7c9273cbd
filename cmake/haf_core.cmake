# Core: height grids, features, classifier, weighting, grasp search (ROS-free).
haf_add_ros_free_library(haf_grasp_core
  src/core/height_grid.cpp
  src/core/features.cpp
  src/core/classifier.cpp
  src/core/weighting.cpp
  src/core/table_frame.cpp
  src/core/window_grid.cpp
  src/core/grasp_detector.cpp
  src/io/cloud_io.cpp
)
target_include_directories(haf_grasp_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${LIBSVM_INCLUDE_DIR})
# libsvm first, and only the PCL libraries we use: pcl_ml (pulled in by pcl_segmentation)
# exports its own, incompatible copy of libsvm's svm_* symbols.
target_link_libraries(haf_grasp_core PUBLIC ${LIBSVM_LIBRARY} Eigen3::Eigen
  ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} Threads::Threads)

# Training (ROS-free): synthetic scenes, labels, feature selection, SVM training.
haf_add_ros_free_library(haf_grasp_training
  src/training/synthetic_scene.cpp
  src/training/label_rule.cpp
  src/training/feature_selection.cpp
  src/training/first_model.cpp
)
target_link_libraries(haf_grasp_training PUBLIC haf_grasp_core)

add_executable(haf_train src/cli/haf_train.cpp)
target_link_libraries(haf_train PRIVATE haf_grasp_training)
