#include "haf_grasp/ros/grasp_client.hpp"

#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/io/grasp_output.hpp"
#include "haf_grasp/ros/conversions.hpp"

#include <actionlib/client/simple_action_client.h>
#include <ros/topic.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <nlohmann/json.hpp>

#include <iostream>
#include <stdexcept>
#include <utility>

namespace haf_grasp {

namespace {

/// A list parameter: a YAML list (launch file, rosparam), or one string of names separated by
/// commas or spaces, optionally in brackets (roscpp stores `_name:=[a, b]` from the command
/// line as that string).
std::vector<std::string> stringList(const ros::NodeHandle& pnh, const std::string& name) {
  std::vector<std::string> list;
  if (pnh.getParam(name, list)) return list;
  std::string text;
  if (!pnh.getParam(name, text)) {
    if (pnh.hasParam(name))
      throw std::runtime_error("~" + name + " must be a list of strings or one string");
    return list;
  }
  std::string item;
  for (char c : text + ",") {
    if (c == ',' || c == ' ' || c == '[' || c == ']' || c == '\'' || c == '"') {
      if (!item.empty()) list.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  return list;
}

}  // namespace

GraspClient::GraspClient(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  pnh_.getParam("pcd", pcd_);
  pnh_.getParam("bag", bag_);
  pnh_.getParam("bag_topic", bag_topic_);
  pnh_.getParam("bag_index", bag_index_);
  pnh_.getParam("topic", topic_);
  pnh_.getParam("wait", wait_);
  pnh_.getParam("frame_id", frame_id_);
  pnh_.getParam("grasp_frame", grasp_frame_);
  pnh_.getParam("fit_table", fit_table_);
  pnh_.getParam("profile", profile_);
  pnh_.getParam("max_grasps", max_grasps_);
  pnh_.getParam("max_time", max_time_);
  pnh_.getParam("quality_threshold", quality_threshold_);
  pnh_.getParam("server_wait", server_wait_);
  pnh_.getParam("keep_alive", keep_alive_);
  use_search_center_ = pnh_.getParam("search_center", search_center_);
  pnh_.getParam("search_size", search_size_);
  additional_cloud_topics_ = stringList(pnh_, "additional_cloud_topics");
  additional_pcds_ = stringList(pnh_, "additional_pcds");
  additional_frame_ids_ = stringList(pnh_, "additional_frame_ids");
  const int sources = !pcd_.empty() + !bag_.empty() + !topic_.empty();
  if (sources != 1)
    throw std::runtime_error("give exactly one of ~pcd, ~bag, ~topic (e.g. _pcd:=scene.pcd)");
  if (use_search_center_ && search_center_.size() != 3)
    throw std::runtime_error("~search_center must be [x, y, z]");
  if (!search_size_.empty() && search_size_.size() != 2)
    throw std::runtime_error("~search_size must be [sx, sy]");
  if (max_grasps_ < 0) throw std::runtime_error("~max_grasps must be >= 0");
  if (additional_frame_ids_.size() > additional_pcds_.size())
    throw std::runtime_error("~additional_frame_ids has more entries than ~additional_pcds");
}

sensor_msgs::PointCloud2 GraspClient::cloudFromBag(const std::string& path,
                                                   const std::string& topic, int index) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot open bag " + path + ": " + e.what());
  }
  rosbag::View view(bag);
  int seen = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (!topic.empty() && m.getTopic() != topic) continue;
    sensor_msgs::PointCloud2::ConstPtr c = m.instantiate<sensor_msgs::PointCloud2>();
    if (!c) continue;
    if (seen++ == index) return *c;
  }
  throw std::runtime_error("bag " + path + " has no PointCloud2 message #" + std::to_string(index) +
                           (topic.empty() ? std::string() : " on " + topic));
}

sensor_msgs::PointCloud2 GraspClient::pcdMessage(const std::string& path,
                                                 const std::string& frame) const {
  std_msgs::Header h;
  h.frame_id = frame;
  h.stamp = ros::Time(0);  // latest transform
  return ros_conversions::cloudToMessage(haf_grasp::loadCloud(path), h);
}

sensor_msgs::PointCloud2 GraspClient::topicMessage(const std::string& topic) {
  auto msg = ros::topic::waitForMessage<sensor_msgs::PointCloud2>(topic, nh_, ros::Duration(wait_));
  if (!msg)
    throw std::runtime_error("no cloud on " + nh_.resolveName(topic) + " within " +
                             std::to_string(wait_) + " s");
  return *msg;
}

sensor_msgs::PointCloud2 GraspClient::loadCloud() {
  if (!pcd_.empty()) return pcdMessage(pcd_, frame_id_);
  if (!bag_.empty()) return cloudFromBag(bag_, bag_topic_, bag_index_);
  return topicMessage(topic_);
}

std::vector<sensor_msgs::PointCloud2> GraspClient::loadAdditionalClouds() {
  std::vector<sensor_msgs::PointCloud2> clouds;
  for (std::size_t i = 0; i < additional_pcds_.size(); ++i)
    clouds.push_back(pcdMessage(additional_pcds_[i], i < additional_frame_ids_.size()
                                                         ? additional_frame_ids_[i]
                                                         : frame_id_));
  for (const std::string& topic : additional_cloud_topics_) clouds.push_back(topicMessage(topic));
  return clouds;
}

CalcGraspsGoal GraspClient::makeGoal(const sensor_msgs::PointCloud2& cloud,
                                     std::vector<sensor_msgs::PointCloud2> additional) const {
  CalcGraspsGoal g;
  g.cloud = cloud;
  g.additional_clouds = std::move(additional);
  g.grasp_frame = grasp_frame_;
  g.fit_table = fit_table_;
  g.profile = profile_;
  g.max_grasps = static_cast<uint32_t>(max_grasps_);
  g.max_time = ros::Duration(max_time_);
  g.quality_threshold = static_cast<float>(quality_threshold_);
  if (use_search_center_) {
    g.use_search_center = true;
    g.search_center.x = search_center_[0];
    g.search_center.y = search_center_[1];
    g.search_center.z = search_center_[2];
  }
  if (search_size_.size() == 2) {
    g.search_size_x = static_cast<float>(search_size_[0]);
    g.search_size_y = static_cast<float>(search_size_[1]);
  }
  return g;
}

int GraspClient::run() {
  sensor_msgs::PointCloud2 cloud;
  std::vector<sensor_msgs::PointCloud2> additional;
  try {
    cloud = loadCloud();
    additional = loadAdditionalClouds();
  } catch (const std::exception& e) {
    std::cerr << "grasp_client: " << e.what() << "\n";
    return 1;
  }
  cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("cloud", 1, true);
  cloud_pub_.publish(cloud);
  actionlib::SimpleActionClient<CalcGraspsAction> client(nh_, "calc_grasps", true);
  if (!client.waitForServer(ros::Duration(server_wait_))) {
    std::cerr << "grasp_client: no action server " << nh_.resolveName("calc_grasps") << " within "
              << server_wait_ << " s\n";
    return 1;
  }
  client.sendGoal(makeGoal(cloud, std::move(additional)));
  // Generous guard: the server honours max_time itself; this only catches a dead server.
  if (!client.waitForResult(ros::Duration(max_time_ + 60.0))) {
    client.cancelGoal();
    std::cerr << "grasp_client: no result within max_time + 60 s; goal cancelled\n";
    return 1;
  }
  const actionlib::SimpleClientGoalState state = client.getState();
  const CalcGraspsResultConstPtr r = client.getResult();
  nlohmann::json j;
  j["state"] = state.toString();
  j["status"] = r->status;
  j["message"] = r->message;
  j["frame"] = r->grasps.empty() ? std::string() : r->grasps.front().pose.header.frame_id;
  j["grasps"] = nlohmann::json::array();
  for (const auto& g : r->grasps)
    j["grasps"].push_back(toJson(ros_conversions::graspFromMessage(g)));
  std::cout << j.dump(1) << std::endl;
  if (keep_alive_) ros::waitForShutdown();
  if (state != actionlib::SimpleClientGoalState::SUCCEEDED) return 1;
  return r->grasps.empty() ? 8 : 0;
}

}  // namespace haf_grasp
