// grasp_server: the calc_grasps action server (see doc/ros.md).
#include "haf_grasp/ros/grasp_server.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "grasp_server");
  try {
    haf_grasp::GraspServer server(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("grasp_server: " << e.what());
    return 1;
  }
  return 0;
}
