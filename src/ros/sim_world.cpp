#include "haf_grasp/ros/sim_world.hpp"

#include "haf_grasp/planning/robot_model.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/sim/error.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <fstream>
#include <sstream>

namespace haf_grasp {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

pcl::PointCloud<pcl::PointXYZ> toPcl(const std::vector<Eigen::Vector3f>& pts, int width,
                                     int height) {
  pcl::PointCloud<pcl::PointXYZ> c;
  c.points.reserve(pts.size());
  for (const auto& p : pts) c.points.emplace_back(p.x(), p.y(), p.z());
  c.width = static_cast<std::uint32_t>(width);
  c.height = static_cast<std::uint32_t>(height);
  c.is_dense = false;
  return c;
}

std_msgs::ColorRGBA colour(int id) {
  static const float palette[][3] = {{0.9f, 0.3f, 0.2f}, {0.2f, 0.6f, 0.9f}, {0.3f, 0.8f, 0.3f},
                                     {0.9f, 0.7f, 0.1f}, {0.7f, 0.3f, 0.8f}, {0.2f, 0.8f, 0.8f}};
  const auto& p = palette[static_cast<std::size_t>(std::abs(id)) % 6];
  std_msgs::ColorRGBA c;
  c.r = p[0];
  c.g = p[1];
  c.b = p[2];
  c.a = 1.0f;
  return c;
}

/// " name (x, y)" per object, for the log.
std::string objectList(const sim::Scene& scene) {
  std::ostringstream s;
  s.precision(3);
  for (const auto& o : scene.objects)
    s << " " << o.model->name << " (" << o.pose.translation().x() << ", "
      << o.pose.translation().y() << ")";
  return s.str();
}

uint8_t outcomeCode(sim::GraspOutcome o) {
  switch (o) {
    case sim::GraspOutcome::kSuccess:
      return ExecuteGraspResponse::SUCCESS;
    case sim::GraspOutcome::kApproachCollision:
      return ExecuteGraspResponse::APPROACH_COLLISION;
    case sim::GraspOutcome::kEmpty:
      return ExecuteGraspResponse::EMPTY;
    case sim::GraspOutcome::kSlipped:
      return ExecuteGraspResponse::SLIPPED;
  }
  return ExecuteGraspResponse::EMPTY;
}

}  // namespace

SimWorldParameters SimWorldParameters::read(const ros::NodeHandle& pnh, ParamReader* reader) {
  SimWorldParameters p;
  ParamReader local(pnh);
  ParamReader& r = reader ? *reader : local;
  r.get("scene", p.scene);
  r.get("objects", p.objects);
  r.get("count", p.count);
  r.get("seed", p.seed);
  r.get("scene_file", p.scene_file);
  r.get("cameras", p.cameras);
  r.get("camera_setup", p.camera_setup);
  r.get("gripper", p.gripper);
  r.get("table_frame", p.table_frame);
  r.get("camera_frame", p.camera_frame);
  r.get("noise", p.noise);
  r.get("approach_margin", p.approach_margin);
  r.get("robot", p.robot);
  r.get("robots_dir", p.robots_dir);
  if (p.count < 0) throw std::runtime_error("parameter ~count must be >= 0 (0 = an empty table)");
  if (p.seed < 0) throw std::runtime_error("parameter ~seed must be >= 0");
  if (p.cameras != 1 && p.cameras != 2)
    throw std::runtime_error("parameter ~cameras must be 1 or 2");
  if (p.table_frame.empty() || p.camera_frame.empty())
    throw std::runtime_error("parameters ~table_frame and ~camera_frame must not be empty");
  if (!(p.approach_margin >= 0.0))
    throw std::runtime_error("parameter ~approach_margin must be >= 0 m");
  return p;
}

SimWorld::SimWorld(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  ParamReader reader(pnh_);
  params_ = SimWorldParameters::read(pnh_, &reader);
  ROS_INFO_STREAM("sim_world: " << reader.summary());
  sim::sceneTypeFromString(params_.scene);           // named error for a bad type, now
  sim::cameraSetupFromString(params_.camera_setup);  // and for a bad camera setup
  object_set_ = sim::ObjectSet::fromSpec(params_.objects);
  const std::string gripper_file =
      endsWith(params_.gripper, ".yaml")
          ? params_.gripper
          : std::string(HAF_GRASP_DEFAULT_GRIPPERS_DIR) + "/" + params_.gripper + ".yaml";
  judge_ = std::make_unique<sim::GraspJudge>(sim::loadGripper(gripper_file));
  world_ = build(params_.count, static_cast<std::uint64_t>(params_.seed), params_.scene_file);

  for (int i = 0; i < params_.cameras; ++i)
    camera_pubs_.push_back(pnh_.advertise<sensor_msgs::PointCloud2>(
        "camera" + std::to_string(i) + "/points", 1, true));
  marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("objects", 1, true);
  publishCameraTf();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    publishWorld();
  }
  capture_srv_ = pnh_.advertiseService("capture", &SimWorld::capture, this);
  execute_srv_ = pnh_.advertiseService("execute_grasp", &SimWorld::executeGrasp, this);
  object_srv_ = pnh_.advertiseService("object_cloud", &SimWorld::objectCloud, this);
  reset_srv_ = pnh_.advertiseService("reset", &SimWorld::reset, this);
  ROS_INFO_STREAM(
      "sim_world: " << world_->objectsLeft() << " objects on the table (" << params_.scene << ", "
                    << params_.objects << ", seed " << params_.seed << "), " << params_.cameras
                    << " camera(s), judge gripper " << judge_->gripper().name << ";"
                    << objectList(world_->scene()) << "; serving " << pnh_.resolveName("capture")
                    << ", " << pnh_.resolveName("execute_grasp"));
}

std::string SimWorld::cameraFrame(int view) const {
  return params_.camera_frame + std::to_string(view) + "_optical_frame";
}

std::unique_ptr<sim::World> SimWorld::build(int count, std::uint64_t seed,
                                            const std::string& scene_file) const {
  sim::Scene scene;
  if (!scene_file.empty()) {
    std::ifstream in(scene_file);
    if (!in)
      throw sim::SimError(sim::SimErrorCode::kIo, "cannot read scene file '" + scene_file + "'");
    std::stringstream text;
    text << in.rdbuf();
    scene = sim::sceneFromJson(text.str());
  } else if (count > 0) {
    sim::SceneParameters sp;
    sp.type = sim::sceneTypeFromString(params_.scene);
    sp.num_objects = count;
    scene = sim::generateScene(object_set_, sp, seed);
  } else {
    scene.seed = seed;  // an empty table
  }
  sim::DepthNoiseParameters noise;
  noise.enabled = params_.noise;
  sim::WorldParameters wp;
  wp.camera = sim::cameraSetupFromString(params_.camera_setup);
  wp.views = params_.cameras;
  return std::make_unique<sim::World>(std::move(scene), sim::DepthSensor({}, noise), wp);
}

void SimWorld::publishCameraTf() {
  std::vector<geometry_msgs::TransformStamped> tfs;
  for (int i = 0; i < params_.cameras; ++i) {
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(world_->cameraPose(i));
    t.header.frame_id = params_.table_frame;
    t.header.stamp = ros::Time::now();
    t.child_frame_id = cameraFrame(i);
    tfs.push_back(t);
  }
  if (!params_.robot.empty()) {  // robot base <- table, as robot_driver's publish_base_tf
    const planning::RobotModel robot = planning::loadRobotModel(
        params_.robots_dir.empty() ? HAF_GRASP_DEFAULT_ROBOTS_DIR : params_.robots_dir,
        params_.robot);
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(robot.table_from_base);
    t.header.frame_id = params_.table_frame;
    t.header.stamp = ros::Time::now();
    t.child_frame_id = robot.base_link;
    tfs.push_back(t);
  }
  static_tf_.sendTransform(tfs);
}

std::vector<sensor_msgs::PointCloud2> SimWorld::clouds() const {
  std::vector<sensor_msgs::PointCloud2> out;
  for (int i = 0; i < world_->views(); ++i) {
    const sim::WorldCapture c = world_->capture(i);
    std_msgs::Header h;
    h.frame_id = cameraFrame(i);
    h.stamp = ros::Time::now();
    out.push_back(ros_conversions::cloudToMessage(toPcl(c.cloud, c.width, c.height), h));
  }
  return out;
}

void SimWorld::publishWorld() {
  const auto cs = clouds();
  for (std::size_t i = 0; i < cs.size() && i < camera_pubs_.size(); ++i)
    camera_pubs_[i].publish(cs[i]);
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  const sim::Scene& scene = world_->scene();
  for (const auto& o : scene.objects) {
    visualization_msgs::Marker m;
    m.header.frame_id = params_.table_frame;
    m.header.stamp = ros::Time::now();
    m.ns = "objects";
    m.id = o.id;
    m.type = visualization_msgs::Marker::TRIANGLE_LIST;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 1.0;
    m.color = colour(o.id);
    for (const auto& t : o.model->render_mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v = o.pose * o.model->render_mesh.vertices[t[k]];
        geometry_msgs::Point p;
        p.x = v.x();
        p.y = v.y();
        p.z = v.z();
        m.points.push_back(p);
      }
    markers.markers.push_back(m);
  }
  int k = 0;
  for (const auto& ob : scene.obstacles) {
    visualization_msgs::Marker m;
    m.header.frame_id = params_.table_frame;
    m.header.stamp = ros::Time::now();
    m.ns = "obstacles";
    m.id = k++;
    m.type = visualization_msgs::Marker::CUBE;
    m.pose = tf2::toMsg(ob.pose);
    m.scale.x = 2 * ob.half_extents.x();
    m.scale.y = 2 * ob.half_extents.y();
    m.scale.z = 2 * ob.half_extents.z();
    m.color.r = m.color.g = m.color.b = 0.6f;
    m.color.a = 0.5f;
    markers.markers.push_back(m);
  }
  visualization_msgs::Marker text;
  text.header.frame_id = params_.table_frame;
  text.ns = "status";
  text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  text.pose.position.z = 0.4;
  text.pose.orientation.w = 1.0;
  text.scale.z = 0.04;
  text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
  text.text = std::to_string(world_->objectsLeft()) + " on the table, " +
              std::to_string(world_->bin().size()) + " in the bin, " +
              std::to_string(world_->executions().size()) + " grasps";
  markers.markers.push_back(text);
  marker_pub_.publish(markers);
}

bool SimWorld::capture(CaptureClouds::Request&, CaptureClouds::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.clouds = clouds();
  res.objects_left = world_->objectsLeft();
  return true;
}

bool SimWorld::executeGrasp(ExecuteGrasp::Request& req, ExecuteGrasp::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.objects_left = world_->objectsLeft();
  const std::string& frame = req.tool_pose.header.frame_id;
  if (!frame.empty() && frame != params_.table_frame) {
    res.outcome = ExecuteGraspResponse::REFUSED;
    res.message =
        "tool_pose is in '" + frame + "', the world's table frame is '" + params_.table_frame + "'";
    ROS_WARN_STREAM("sim_world: grasp refused: " << res.message);
    return true;
  }
  Eigen::Vector3d tcp, approach, closing;
  tf2::fromMsg(req.tool_pose.pose.position, tcp);
  tf2::fromMsg(req.approach, approach);
  tf2::fromMsg(req.closing, closing);
  Grasp g;
  if (approach.norm() > 1e-9) approach.normalize();
  // The judge's centre is where its fingertips stop sweeping and start searching for contact:
  // approach_margin before the arm's fingertips (the arm stops at contact there, too).
  g.center = tcp + approach * (req.tip_offset - params_.approach_margin);
  g.approach = approach;
  g.closing = closing;
  g.opening_width = req.opening;
  try {
    const sim::WorldExecution& e = world_->execute(*judge_, g);
    res.outcome = outcomeCode(e.judged.outcome);
    res.held_ids = std::vector<int32_t>(e.judged.held_ids.begin(), e.judged.held_ids.end());
    res.touched_ids =
        std::vector<int32_t>(e.judged.touched_ids.begin(), e.judged.touched_ids.end());
    res.collision_with = e.judged.collision_with;
    res.final_opening = e.judged.final_opening;
    res.objects_left = e.objects_after;
    std::ostringstream m;
    m << "grasp " << e.index << ": " << sim::toString(e.judged.outcome)
      << (e.judged.collision_with.empty() ? "" : " (" + e.judged.collision_with + ")") << ", "
      << e.objects_after << " objects left";
    res.message = m.str();
    ROS_INFO_STREAM("sim_world: " << res.message);
    publishWorld();
  } catch (const sim::SimError& e) {
    res.outcome = ExecuteGraspResponse::REFUSED;
    res.message = e.what();
    ROS_WARN_STREAM("sim_world: grasp refused: " << res.message);
  }
  return true;
}

bool SimWorld::objectCloud(GetObjectCloud::Request& req, GetObjectCloud::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    const auto pts = world_->objectCloud(req.id);
    std_msgs::Header h;
    h.frame_id = params_.table_frame;
    h.stamp = ros::Time::now();
    res.cloud = ros_conversions::cloudToMessage(toPcl(pts, static_cast<int>(pts.size()), 1), h);
    res.success = true;
    res.message = std::to_string(pts.size()) + " points";
  } catch (const sim::SimError& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

bool SimWorld::reset(ResetWorld::Request& req, ResetWorld::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int count = req.count < 0 ? params_.count : req.count;
  const std::uint64_t seed = static_cast<std::uint64_t>(req.seed < 0 ? params_.seed : req.seed);
  const std::string file = req.scene_file.empty() ? params_.scene_file : req.scene_file;
  try {
    world_ = build(count, seed, file);
    publishWorld();
    res.success = true;
    res.objects = world_->objectsLeft();
    res.message = "new world: " + std::to_string(res.objects) + " objects (seed " +
                  std::to_string(seed) + "):" + objectList(world_->scene());
    ROS_INFO_STREAM("sim_world: " << res.message);
  } catch (const sim::SimError& e) {
    res.success = false;
    res.objects = world_->objectsLeft();
    res.message = e.what();
    ROS_WARN_STREAM("sim_world: reset refused: " << res.message);
  }
  return true;
}

}  // namespace haf_grasp
