// Configure-time self-check: with ros_free_guard.hpp force-included this must NOT compile.
#include <ros/ros.h>
int main() { return ros::isInitialized() ? 0 : 1; }
