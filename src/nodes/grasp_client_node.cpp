// grasp_client: one cloud (PCD, bag or topic), plus optional further views, to calc_grasps;
// result as JSON (see doc/ros.md).
#include "haf_grasp/ros/grasp_client.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "grasp_client");
  try {
    haf_grasp::GraspClient client(ros::NodeHandle(), ros::NodeHandle("~"));
    return client.run();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("grasp_client: " << e.what());
    return 2;
  }
}
