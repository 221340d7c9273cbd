# Core: height grids, features, classifier, weighting, grasp search (ROS-free).
haf_add_ros_free_library(haf_grasp_core
  src/core/height_grid.cpp
  src/core/features.cpp
  src/core/dot_kernel.cpp
  src/core/classifier.cpp
  src/core/tree_ensemble.cpp
  src/core/svm_model_file.cpp
  src/core/weighting.cpp
  src/core/table_frame.cpp
  src/core/window_grid.cpp
  src/core/grasp_centering.cpp
  src/core/grasp_balance.cpp
  src/core/grasp_detector.cpp
  src/io/cloud_io.cpp
  src/io/pcd_reader.cpp
  src/io/cloud_fusion.cpp
  src/io/rgb_image.cpp
  src/io/grasp_output.cpp
)
# FeatureSet::evaluateRun's SIMD lanes must give evaluate()'s values bit for bit: no FMA fusion.
set_source_files_properties(src/core/features.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(haf_grasp_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${LIBSVM_INCLUDE_DIR})
# libsvm first, and only the PCL libraries we use: pcl_ml (pulled in by pcl_segmentation)
# exports its own, incompatible copy of libsvm's svm_* symbols.
target_link_libraries(haf_grasp_core PUBLIC ${LIBSVM_LIBRARY} Eigen3::Eigen nlohmann_json::nlohmann_json PNG::PNG
  ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} Threads::Threads)

# Training (ROS-free): synthetic scenes, labels, feature selection, SVM training.
haf_add_ros_free_library(haf_grasp_training
  src/training/synthetic_scene.cpp
  src/training/label_rule.cpp
  src/training/feature_selection.cpp
  src/training/first_model.cpp
  src/training/augmentation.cpp
  src/training/boosting.cpp
)
target_link_libraries(haf_grasp_training PUBLIC haf_grasp_core)

add_executable(haf_detect src/cli/haf_detect.cpp)
target_link_libraries(haf_detect PRIVATE haf_grasp_core)
target_compile_definitions(haf_detect PRIVATE
  HAF_GRASP_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/model")

if(CATKIN_ENABLE_TESTING)
  foreach(t height_grid_test window_grid_test grasp_centering_test grasp_balance_test features_test classifier_test tree_ensemble_test weighting_test grasp_detector_test
            cloud_io_test pcd_reader_test cloud_fusion_test haf_detect_cli_test png_panels_test
            io_fuzz_regression_test)
    catkin_add_gtest(${t} test/unit/${t}.cpp)
    target_link_libraries(${t} haf_grasp_core gtest_main)
    target_compile_definitions(${t} PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
      HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" HAF_DETECT_BIN="$<TARGET_FILE:haf_detect>")
  endforeach()
  add_dependencies(haf_detect_cli_test haf_detect)
  catkin_add_gtest(boosting_test test/unit/boosting_test.cpp)
  target_link_libraries(boosting_test haf_grasp_training gtest_main)
  add_dependencies(io_fuzz_regression_test haf_detect)
endif()

# Benchmark (not part of the tests; `make bench`).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(detect_bench EXCLUDE_FROM_ALL bench/detect_bench.cpp)
  target_link_libraries(detect_bench PRIVATE haf_grasp_core benchmark::benchmark)
  target_compile_definitions(detect_bench PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
    HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

install(TARGETS haf_grasp_core haf_grasp_training haf_detect
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/haf_grasp/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY data/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/data)
