# libFuzzer harnesses for every input haf_grasp parses (doc/fuzzing.md). A standalone project,
# not part of the catkin build: it compiles the ROS-free sources it needs with clang and
# -fsanitize=fuzzer-no-link,address,undefined, and links each harness with -fsanitize=fuzzer.
#   cmake -S fuzz -B <build> -DCMAKE_CXX_COMPILER=clang++-14 -DHAF_MSG_INCLUDE_DIR=<ws>/devel/include
# (`make fuzz` does this). HAF_MSG_INCLUDE_DIR holds the generated haf_grasp messages that
# src/ros/conversions.cpp includes; sensor_msgs and the rest are header-only in /usr/include.
cmake_minimum_required(VERSION 3.16)
project(haf_grasp_fuzz LANGUAGES C CXX)  # C: PCL's VTK config looks for MPI_C

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(HAF_MSG_INCLUDE_DIR "" CACHE PATH "catkin devel include folder with the generated haf_grasp messages")
get_filename_component(HAF_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# Sanitizers on everything we compile; UB aborts (a finding), it is not only printed.
set(HAF_SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${HAF_SAN} -fsanitize=fuzzer-no-link -Wall -Wextra)
add_link_options(${HAF_SAN})

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(mujoco REQUIRED)
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_library(URDFDOM_MODEL_LIBRARY NAMES urdfdom_model REQUIRED)
find_path(URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h REQUIRED)
find_package(tinyxml2 REQUIRED)

set(src ${HAF_ROOT}/src)
add_library(fuzz_core STATIC
  ${src}/core/height_grid.cpp ${src}/core/features.cpp ${src}/core/dot_kernel.cpp
  ${src}/core/classifier.cpp ${src}/core/tree_ensemble.cpp ${src}/core/svm_model_file.cpp ${src}/core/weighting.cpp
  ${src}/core/table_frame.cpp
  ${src}/core/window_grid.cpp ${src}/core/grasp_centering.cpp ${src}/core/grasp_balance.cpp
  ${src}/core/grasp_detector.cpp
  ${src}/io/cloud_io.cpp ${src}/io/pcd_reader.cpp ${src}/io/rgb_image.cpp ${src}/io/grasp_output.cpp)
target_include_directories(fuzz_core PUBLIC ${HAF_ROOT}/include)
target_include_directories(fuzz_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${LIBSVM_INCLUDE_DIR})
target_link_libraries(fuzz_core PUBLIC ${LIBSVM_LIBRARY} Eigen3::Eigen nlohmann_json::nlohmann_json
  PNG::PNG ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} pthread)

add_library(fuzz_sim STATIC
  ${src}/sim/error.cpp ${src}/sim/mesh.cpp ${src}/sim/convex_parts.cpp ${src}/sim/object.cpp ${src}/sim/procedural.cpp
  ${src}/sim/mujoco_model.cpp ${src}/sim/physics.cpp ${src}/sim/scene.cpp ${src}/sim/gripper.cpp)
target_include_directories(fuzz_sim SYSTEM PUBLIC ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(fuzz_sim PUBLIC fuzz_core mujoco::mujoco ${YAML_CPP_LIBRARIES})

add_library(fuzz_planning STATIC ${src}/planning/robot_model.cpp)
target_include_directories(fuzz_planning SYSTEM PUBLIC ${URDFDOM_INCLUDE_DIR})
target_link_libraries(fuzz_planning PUBLIC fuzz_core ${URDFDOM_MODEL_LIBRARY} ${YAML_CPP_LIBRARIES} tinyxml2::tinyxml2)

add_library(fuzz_ros STATIC ${src}/ros/conversions.cpp)
target_include_directories(fuzz_ros SYSTEM PUBLIC ${HAF_MSG_INCLUDE_DIR} /usr/include)
target_link_libraries(fuzz_ros PUBLIC fuzz_core)

# harness name -> library it exercises
set(HAF_HARNESSES
  pcd:fuzz_core pointcloud2:fuzz_ros model:fuzz_core grasps_json:fuzz_core camera_pose:fuzz_core
  scene_json:fuzz_sim gripper_yaml:fuzz_sim robot:fuzz_planning)
foreach(entry ${HAF_HARNESSES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
