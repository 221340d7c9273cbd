<?xml version="1.0"?>
<package format="3">
  <name>haf_grasp</name>
  <version>0.1.0</version>
  <description>
    Grasp detection for unknown objects from point clouds with Height Accumulated Features
    (HAF) and Symmetry HAF (Fischinger, Weiss, Vincze, IJRR 2015): a ROS-free core library,
    command-line tools, simulation and training pipeline, and ROS 1 nodes.
  </description>
  <maintainer email="haf_grasp@example.org">haf_grasp developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libsvm-dev</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>libpng-dev</depend>
  <!-- physics judge (MuJoCo C API) -->
  <depend>libmujoco-dev</depend>
  <depend>yaml-cpp</depend>

  <!-- ROS 1 layer: messages, grasp_server / grasp_client nodes, rviz markers -->
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>rosbag</depend>
  <depend>dynamic_reconfigure</depend>
  <!-- approach planning and driver: PlanGrasp / ExecuteTrajectory actions, robot models -->
  <depend>trajectory_msgs</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <depend>urdf</depend>
  <depend>kdl_parser</depend>
  <depend>orocos_kdl</depend>
  <depend>liburdfdom-dev</depend>
  <depend>tinyxml2</depend>
  <depend>libfcl-dev</depend>
  <depend>libompl-dev</depend>
  <depend>octomap</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <!-- Python module (pybind11) -->
  <build_depend>pybind11-dev</build_depend>
  <depend>python3-numpy</depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
</package>
