// Force-included (-include) into every translation unit of the ROS-free libraries.
// Any use of a ROS namespace after this point is a compile error, so an accidental
// #include <ros/ros.h> (which Debian installs into /usr/include) cannot slip into the core.
#pragma once
#pragma GCC poison ros tf2 tf2_ros sensor_msgs geometry_msgs std_msgs actionlib rosbag
