# Simulation: objects, MuJoCo scenes, virtual depth sensor, grasp judge, benchmark (ROS-free).
# MuJoCo 2.2.2 (Debian libmujoco-dev): CMake config, target mujoco::mujoco.
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)

haf_add_ros_free_library(haf_grasp_sim
  src/sim/error.cpp
  src/sim/mesh.cpp
  src/sim/convex_parts.cpp
  src/sim/object.cpp
  src/sim/procedural.cpp
  src/sim/mujoco_model.cpp
  src/sim/physics.cpp
  src/sim/scene.cpp
  src/sim/depth_sensor.cpp
  src/sim/gripper.cpp
  src/sim/grasp_judge.cpp
  src/sim/baselines.cpp
  src/sim/benchmark.cpp
  src/sim/oracle.cpp
  src/sim/haf_method.cpp
  src/sim/world.cpp
  src/sim/world_task.cpp
)
target_include_directories(haf_grasp_sim SYSTEM PUBLIC ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(haf_grasp_sim PUBLIC haf_grasp_core Eigen3::Eigen nlohmann_json::nlohmann_json
  mujoco::mujoco ${YAML_CPP_LIBRARIES} PNG::PNG Threads::Threads)

# Judge-labelled training pipeline (needs the simulator) and its CLI.
haf_add_ros_free_library(haf_grasp_training_sim
  src/training/judged_dataset.cpp
  src/training/pipeline.cpp
  src/training/example_cache.cpp
  src/training/report.cpp
)
target_link_libraries(haf_grasp_training_sim PUBLIC haf_grasp_training haf_grasp_sim)
add_executable(haf_train src/cli/haf_train.cpp)
target_link_libraries(haf_train PRIVATE haf_grasp_training_sim)
target_compile_definitions(haf_train PRIVATE HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(haf_sim src/sim/cli/haf_sim_main.cpp)
target_link_libraries(haf_sim PRIVATE haf_grasp_sim)
target_compile_definitions(haf_sim PRIVATE HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
install(TARGETS haf_grasp_sim haf_grasp_training_sim haf_sim haf_train
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config/grippers DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)

if(CATKIN_ENABLE_TESTING)
  foreach(t sim_scene_test sim_sensor_test sim_judge_test sim_bench_test sim_oracle_test sim_fuzz_regression_test sim_world_test)
    catkin_add_gtest(${t} test/unit/${t}.cpp)
    target_link_libraries(${t} haf_grasp_sim)
    target_compile_definitions(${t} PRIVATE HAF_SHARED_DIR="${HAF_SHARED_DIR}"
      HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" HAF_SIM_BIN="$<TARGET_FILE:haf_sim>")
    add_dependencies(${t} haf_sim)  # sim_bench_test runs the CLI
  endforeach()
  # The training pipeline, including its quick end-to-end profile (a few minutes).
  catkin_add_gtest(training_test test/unit/training_test.cpp TIMEOUT 900)
  target_link_libraries(training_test haf_grasp_training_sim gtest_main)
  target_compile_definitions(training_test PRIVATE HAF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # The judged-example cache format (seconds).
  catkin_add_gtest(training_cache_test test/unit/training_cache_test.cpp)
  target_link_libraries(training_cache_test haf_grasp_training_sim gtest_main)
endif()
