// clear_table: the clear-the-table / empty-the-basket task as an action (doc/task.md).
#include "haf_grasp/ros/clear_table.hpp"

#include <iostream>

int main(int argc, char** argv) {
  ros::init(argc, argv, "clear_table");
  try {
    haf_grasp::ClearTable task(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    std::cerr << "clear_table: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
