// The grasp_client node: sends one cloud (from a PCD file, a bag or a topic) to the
// calc_grasps action and prints the result as JSON on stdout.
#pragma once

#include "haf_grasp/ros/grasp_msg.hpp"

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

namespace haf_grasp {

/// Private parameters (all optional except one cloud source):
///   ~pcd (path), or ~bag (path) with ~bag_topic ("" = first PointCloud2 topic) and ~bag_index
///   (0 = first message), or ~topic (waits up to ~wait [s] for one message);
///   ~frame_id (frame of a PCD's points, default "base_link"), ~grasp_frame, ~fit_table,
///   ~profile, ~max_grasps, ~max_time [s] (default 10), ~quality_threshold, ~search_center
///   ([x, y, z] m, sets use_search_center), ~search_size ([sx, sy] m), ~server_wait [s] (10),
///   ~keep_alive (false: exit after the result; true: keep running, e.g. for rviz).
/// Further views, sent as the goal's additional_clouds (fused with the cloud by the server):
///   ~additional_cloud_topics (list of topics, one message each, each waited for up to ~wait
///   [s]) and ~additional_pcds (list of paths) with ~additional_frame_ids (one frame per PCD;
///   missing = ~frame_id); the PCDs come first, then the topics. Each list may also be one
///   string of names separated by commas or spaces (as `_additional_pcds:=a.pcd,b.pcd`).
/// The cloud sent is also published, latched, on ~cloud (for rviz).
class GraspClient {
 public:
  /// @throw std::runtime_error on missing/contradictory parameters.
  GraspClient(ros::NodeHandle nh, ros::NodeHandle pnh);

  /// Loads the cloud, sends the goal, waits, prints the JSON result.
  /// @return 0 if the goal succeeded with at least one grasp, 8 if it succeeded without one,
  ///         1 if it was aborted/preempted or the server/cloud was unavailable.
  int run();

  /// The goal that run() sends (exposed for tests).
  CalcGraspsGoal makeGoal(const sensor_msgs::PointCloud2& cloud,
                          std::vector<sensor_msgs::PointCloud2> additional = {}) const;

  /// First PointCloud2 on `topic` ("" = any) at position `index` in a bag.
  /// @throw std::runtime_error if the bag cannot be read or has no such message.
  static sensor_msgs::PointCloud2 cloudFromBag(const std::string& path, const std::string& topic,
                                               int index);

 private:
  sensor_msgs::PointCloud2 loadCloud();
  /// @throw std::runtime_error naming the PCD or topic that could not be read.
  std::vector<sensor_msgs::PointCloud2> loadAdditionalClouds();
  sensor_msgs::PointCloud2 pcdMessage(const std::string& path, const std::string& frame) const;
  sensor_msgs::PointCloud2 topicMessage(const std::string& topic);

  ros::NodeHandle nh_, pnh_;
  std::string pcd_, bag_, bag_topic_, topic_, frame_id_ = "base_link", grasp_frame_, profile_;
  int bag_index_ = 0, max_grasps_ = 0;
  bool fit_table_ = false, use_search_center_ = false, keep_alive_ = false;
  ros::Publisher cloud_pub_;
  double wait_ = 10.0, max_time_ = 10.0, quality_threshold_ = 0.0, server_wait_ = 10.0;
  std::vector<double> search_center_, search_size_;
  std::vector<std::string> additional_cloud_topics_, additional_pcds_, additional_frame_ids_;
};

}  // namespace haf_grasp
