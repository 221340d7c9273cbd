// sim_world: a simulated table for the ROS pipeline (cameras, tf, markers, physics-judged
// grasps; doc/task.md).
#include "haf_grasp/ros/sim_world.hpp"

#include <iostream>

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_world");
  try {
    haf_grasp::SimWorld world(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    std::cerr << "sim_world: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
