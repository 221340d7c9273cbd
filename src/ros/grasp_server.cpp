#include "haf_grasp/ros/grasp_server.hpp"

#include "haf_grasp/io/cloud_fusion.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/ros/conversions.hpp"
#include "haf_grasp/ros/markers.hpp"

#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace haf_grasp {

namespace {

/// A goal field that makes the request impossible (aborts with BAD_INPUT).
struct BadGoal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Status + message of an aborted goal.
struct Abort : std::runtime_error {
  Abort(uint8_t s, const std::string& m) : std::runtime_error(m), status(s) {}
  uint8_t status;
};

std::string modelDirOrDefault(const std::string& dir) {
  return dir.empty() ? std::string(HAF_GRASP_DEFAULT_MODEL_DIR) : dir;
}

GraspServerConfig toConfig(const ServerParameters& p) {
  GraspServerConfig c = GraspServerConfig::__getDefault__();
  c.base_frame = p.base_frame;
  c.tf_timeout = p.tf_timeout;
  c.pcd_frame = p.pcd_frame;
  c.cloud_fit_table = p.cloud_fit_table;
  c.profile = p.profile;
  c.max_grasps = p.max_grasps;
  c.max_time = p.max_time;
  c.quality_threshold = p.quality_threshold;
  c.search_size_x = p.search_size_x;
  c.search_size_y = p.search_size_y;
  c.max_auto_search_size = p.max_auto_search_size;
  c.min_center_height = p.min_center_height;
  c.flat_object_height = p.flat_object_height;
  c.center_max_shift = p.center_max_shift;
  c.center_drop = p.center_drop;
  c.min_finger_reach = p.min_finger_reach;
  c.max_moment = p.max_moment;
  c.max_tilt_fraction = p.max_tilt_fraction;
  c.search_score_offset = p.search_score_offset;
  c.sensor_at_cloud_origin = p.sensor_at_cloud_origin;
  c.max_opening_width = p.max_opening_width;
  c.threads = p.threads;
  c.model_dir = p.model_dir;
  c.use_prefilter = p.use_prefilter;
  c.publish_markers = p.publish_markers;
  c.marker_grippers = p.markers.grippers;
  c.marker_bar_height_per_unit = p.markers.bar_height_per_unit;
  return c;
}

/// `p` with the run-time parameters of `c` (the others, e.g. cloud_topic, kept).
ServerParameters fromConfig(const GraspServerConfig& c, ServerParameters p) {
  p.base_frame = c.base_frame;
  p.tf_timeout = c.tf_timeout;
  p.pcd_frame = c.pcd_frame;
  p.cloud_fit_table = c.cloud_fit_table;
  p.profile = c.profile;
  p.max_grasps = c.max_grasps;
  p.max_time = c.max_time;
  p.quality_threshold = c.quality_threshold;
  p.search_size_x = c.search_size_x;
  p.search_size_y = c.search_size_y;
  p.max_auto_search_size = c.max_auto_search_size;
  p.min_center_height = c.min_center_height;
  p.flat_object_height = c.flat_object_height;
  p.center_max_shift = c.center_max_shift;
  p.center_drop = c.center_drop;
  p.min_finger_reach = c.min_finger_reach;
  p.max_moment = c.max_moment;
  p.max_tilt_fraction = c.max_tilt_fraction;
  p.search_score_offset = c.search_score_offset;
  p.sensor_at_cloud_origin = c.sensor_at_cloud_origin;
  p.max_opening_width = c.max_opening_width;
  p.threads = c.threads;
  p.model_dir = c.model_dir;
  p.use_prefilter = c.use_prefilter;
  p.publish_markers = c.publish_markers;
  p.markers.grippers = c.marker_grippers;
  p.markers.bar_height_per_unit = c.marker_bar_height_per_unit;
  return p;
}

DetectorParameters detectorParameters(const CalcGraspsGoal& goal, const ServerParameters& sp) {
  const std::string profile = goal.profile.empty() ? sp.profile : goal.profile;
  if (profile != "top" && profile != "full")
    throw BadGoal("profile must be 'top' or 'full' (got '" + goal.profile + "')");
  DetectorParameters p = profile == "full" ? DetectorParameters::full() : DetectorParameters::top();
  if (!goal.rolls.empty()) p.rolls.assign(goal.rolls.begin(), goal.rolls.end());
  if (!goal.tilts.empty()) p.tilts.assign(goal.tilts.begin(), goal.tilts.end());
  if (!goal.width_fractions.empty())
    p.width_fractions.assign(goal.width_fractions.begin(), goal.width_fractions.end());

  try {
    p.restrictToApproach(
        Vec3(goal.approach_vector.x, goal.approach_vector.y, goal.approach_vector.z));
  } catch (const std::invalid_argument& e) {
    throw BadGoal(e.what());
  }
  p.top_k = goal.max_grasps > 0 ? static_cast<int>(std::min<uint32_t>(goal.max_grasps, 10000))
                                : sp.max_grasps;
  p.fit_table = goal.fit_table;
  p.search_center_set = goal.use_search_center;
  p.search_center = Vec3(goal.search_center.x, goal.search_center.y, goal.search_center.z);
  if (!p.search_center.allFinite()) throw BadGoal("search_center is not finite");
  if (!(goal.search_size_x >= 0.0f) || !(goal.search_size_y >= 0.0f))
    throw BadGoal("search_size_x/y must be >= 0 m (0 = automatic)");
  if (goal.search_size_x > 0.0f || goal.search_size_y > 0.0f) {
    if (!(goal.search_size_x > 0.0f && goal.search_size_y > 0.0f))
      throw BadGoal("give both search_size_x and search_size_y, or neither");
    p.search_size = Eigen::Vector2d(goal.search_size_x, goal.search_size_y);
  } else {
    p.search_size = Eigen::Vector2d(sp.search_size_x, sp.search_size_y);
  }
  const double max_time = goal.max_time.toSec();
  if (max_time < 0.0) {
    std::ostringstream s;
    s << "max_time must be >= 0 s (0 = the server's ~max_time, " << sp.max_time << " s; got "
      << max_time << " s)";
    throw BadGoal(s.str());
  }
  p.max_time = max_time > 0.0 ? max_time : sp.max_time;
  if (!std::isfinite(goal.quality_threshold)) throw BadGoal("quality_threshold is not finite");
  // 0 = the server's ~quality_threshold; < 0 = off for this goal.
  p.quality_threshold =
      goal.quality_threshold != 0.0f ? goal.quality_threshold : sp.quality_threshold;
  p.max_auto_search_size = sp.max_auto_search_size;
  p.min_center_height = sp.min_center_height;
  p.flat_object_height = sp.flat_object_height;
  p.centering.max_shift = sp.center_max_shift;
  p.centering.drop = sp.center_drop;
  p.centering.min_reach = sp.min_finger_reach;
  p.balance.max_moment = sp.max_moment;
  p.balance.max_tilt_fraction = sp.max_tilt_fraction;
  p.search_score_offset = sp.search_score_offset;
  p.max_opening_width = sp.max_opening_width;
  p.threads = sp.threads;
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw BadGoal(e.what());
  }
  return p;
}

/// One input cloud of a goal; `what` names it in the abort message ("" for goal.cloud, whose
/// messages stay as they were before the other inputs existed).
pcl::PointCloud<pcl::PointXYZ> readGoalCloud(const sensor_msgs::PointCloud2& msg,
                                             const std::string& what) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  try {
    cloud = ros_conversions::cloudFromMessage(msg);
  } catch (const ros_conversions::CloudMessageError& e) {
    throw Abort(CalcGraspsResult::BAD_INPUT, what.empty() ? e.what() : what + ": " + e.what());
  }
  return cloud;
}

bool hasObjectModel(const CalcGraspsGoal& goal) {
  return !goal.object_model.data.empty() ||
         static_cast<std::uint64_t>(goal.object_model.width) * goal.object_model.height > 0;
}

}  // namespace

struct GraspServer::Outcome {
  CalcGraspsResult result;
  bool detected = false;  // detection ran (result.grasps valid, markers possible)
  DetectionResult detection;
  std::shared_ptr<const GraspDetector> detector;
  pcl::PointCloud<pcl::PointXYZ> cloud;  // in result frame (the detector's input)
  std_msgs::Header header;               // frame of the result
};

std::shared_ptr<const GraspServer::Model> GraspServer::loadModel(const std::string& dir,
                                                                 bool use_prefilter) {
  auto m = std::make_shared<Model>();
  m->dir = dir;
  m->use_prefilter = use_prefilter;
  m->models = DetectorModels::load(modelDirOrDefault(dir), use_prefilter);
  return m;
}

GraspServer::GraspServer(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  ParamReader reader(pnh_);
  params_ = ServerParameters::read(pnh_, &reader);
  ROS_INFO_STREAM("grasp_server: " << reader.summary());
  model_ = loadModel(params_.model_dir, params_.use_prefilter);
  ROS_INFO_STREAM("grasp_server: model " << modelDirOrDefault(params_.model_dir) << " ("
                                         << model_->models.vertical->features.size() << " features"
                                         << (model_->models.search ? ", search model" : "")
                                         << "), base_frame " << params_.base_frame << ", profile "
                                         << params_.profile << ", max_time " << params_.max_time
                                         << " s");
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  best_pub_ = pnh_.advertise<GraspMsg>("best_grasp", 1, true);
  result_pub_ = pnh_.advertise<CalcGraspsResult>("result", 1, true);
  reload_srv_ = pnh_.advertiseService("reload_parameters", &GraspServer::reloadParameters, this);

  topic_nh_ = nh_;
  topic_nh_.setCallbackQueue(&topic_queue_);
  topic_pnh_ = pnh_;
  topic_pnh_.setCallbackQueue(&topic_queue_);
  pcd_sub_ = topic_pnh_.subscribe("pcd_path", 1, &GraspServer::pcdCallback, this);
  if (!params_.cloud_topic.empty()) {
    cloud_sub_ = topic_nh_.subscribe(params_.cloud_topic, 1, &GraspServer::cloudCallback, this);
    ROS_INFO_STREAM("grasp_server: detecting on clouds from " << cloud_sub_.getTopic());
  }
  topic_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &topic_queue_);
  topic_spinner_->start();

  server_ = std::make_unique<ActionServer>(
      nh_, "calc_grasps", [this](const CalcGraspsGoalConstPtr& g) { execute(g); }, false);
  server_->registerPreemptCallback([this] { preemptRequested(); });

  // dynamic_reconfigure: starts from the parameters read above (the server writes them all back
  // to the parameter server, so `rosparam get` shows the values in use).
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<GraspServerConfig>>(reconfigure_mutex_, pnh_);
  reconfigure_server_->updateConfig(toConfig(params_));
  reconfigure_server_->setCallback(
      [this](GraspServerConfig& c, uint32_t level) { reconfigure(c, level); });

  server_->start();
  ROS_INFO_STREAM("grasp_server: serving " << nh_.resolveName("calc_grasps")
                                           << "; parameters: dynamic_reconfigure on "
                                           << pnh_.getNamespace());
}

GraspServer::~GraspServer() {
  cancel_ = true;
  if (server_) server_->shutdown();
  if (topic_spinner_) topic_spinner_->stop();
}

void GraspServer::preemptRequested() { cancel_ = true; }

Eigen::Isometry3d GraspServer::toFrame(pcl::PointCloud<pcl::PointXYZ>& cloud,
                                       const std_msgs::Header& header, const std::string& frame,
                                       double tf_timeout, const std::string& what) {
  if (header.frame_id.empty())
    throw Abort(CalcGraspsResult::BAD_INPUT, what + " has no header.frame_id");
  if (header.frame_id == frame) return Eigen::Isometry3d::Identity();
  geometry_msgs::TransformStamped t;
  try {
    t = tf_buffer_.lookupTransform(frame, header.frame_id, header.stamp, ros::Duration(tf_timeout));
  } catch (const tf2::TransformException& e) {
    std::ostringstream s;
    s << "no transform from " << what << " frame '" << header.frame_id << "' to grasp frame '"
      << frame << "' within " << tf_timeout << " s: " << e.what();
    throw Abort(CalcGraspsResult::TF_ERROR, s.str());
  }
  const Eigen::Isometry3d frame_from_in = tf2::transformToEigen(t);
  ros_conversions::transformCloud(cloud, frame_from_in);
  return frame_from_in;
}

pcl::PointCloud<pcl::PointXYZ> GraspServer::sceneCloud(const CalcGraspsGoal& goal,
                                                       const std::string& frame, double tf_timeout,
                                                       Eigen::Isometry3d* frame_from_cloud,
                                                       std::size_t* views) {
  pcl::PointCloud<pcl::PointXYZ> cloud = readGoalCloud(goal.cloud, "");
  if (cloud.empty()) throw Abort(CalcGraspsResult::BAD_INPUT, "the cloud is empty (no points)");
  if (frame.empty()) throw Abort(CalcGraspsResult::BAD_INPUT, "the cloud has no header.frame_id");
  *frame_from_cloud = toFrame(cloud, goal.cloud.header, frame, tf_timeout, "cloud");
  *views = 1;
  if (goal.additional_clouds.empty() && !hasObjectModel(goal)) return cloud;  // one view

  // Every other input in the grasp frame, then one fused cloud: cloud, additional_clouds in
  // order, object_model (paper section 8.7: the recognised object's complete cloud at its pose).
  std::vector<pcl::PointCloud<pcl::PointXYZ>> others;
  std::vector<std::string> names{"cloud"};
  for (std::size_t i = 0; i < goal.additional_clouds.size(); ++i) {
    const sensor_msgs::PointCloud2& msg = goal.additional_clouds[i];
    names.push_back("additional_clouds[" + std::to_string(i) + "]");
    others.push_back(readGoalCloud(msg, names.back()));
    if (others.back().empty())
      throw Abort(CalcGraspsResult::BAD_INPUT, names.back() + " is empty (no points)");
    toFrame(others.back(), msg.header, frame, tf_timeout, names.back());
  }
  if (hasObjectModel(goal)) {
    names.push_back("object_model");
    others.push_back(readGoalCloud(goal.object_model, names.back()));
    toFrame(others.back(), goal.object_model.header, frame, tf_timeout, names.back());
  }
  std::vector<const pcl::PointCloud<pcl::PointXYZ>*> inputs{&cloud};
  for (const auto& c : others) inputs.push_back(&c);
  CloudFusionResult fused = fuseClouds(inputs);
  if (fused.status == CloudFusionStatus::kTooManyPoints) {
    std::ostringstream s;
    s << "too many points: cloud through " << names[fused.first_over_limit] << " hold "
      << fused.points << " points, more than the limit of " << kMaxCloudPoints
      << " for all clouds of a goal together";
    throw Abort(CalcGraspsResult::BAD_INPUT, s.str());
  }
  *views = inputs.size();
  return std::move(fused.cloud);
}

GraspServer::Outcome GraspServer::calculate(const CalcGraspsGoal& goal,
                                            const std::atomic<bool>* cancel,
                                            const ProgressCallback& progress, bool sensor_frame) {
  Outcome out;
  ServerParameters sp;
  std::shared_ptr<const Model> model;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    sp = params_;
    model = model_;
  }
  CalcGraspsResult& r = out.result;
  try {
    DetectorParameters dp = detectorParameters(goal, sp);
    out.header.stamp = goal.cloud.header.stamp;
    out.header.frame_id = goal.fit_table
                              ? goal.cloud.header.frame_id
                              : (goal.grasp_frame.empty() ? sp.base_frame : goal.grasp_frame);
    Eigen::Isometry3d out_from_cloud;
    std::size_t views = 1;
    pcl::PointCloud<pcl::PointXYZ> cloud =
        sceneCloud(goal, out.header.frame_id, sp.tf_timeout, &out_from_cloud, &views);
    const std::string& cloud_frame = goal.cloud.header.frame_id;
    // One camera-frame cloud: its origin, in the detector's input frame, is the sensor.
    if (sensor_frame && sp.sensor_at_cloud_origin && views == 1) {
      dp.use_sensor_origin = true;
      setSensorOrigin(cloud, out_from_cloud.translation());
    }

    auto detector = std::make_shared<GraspDetector>(model->models, dp);
    const auto start = std::chrono::steady_clock::now();
    try {
      out.detection = detector->detect(cloud, Termination(cancel), progress);
    } catch (const DetectionError& e) {
      throw Abort(e.code() == DetectionError::Code::kTableNotFound ? CalcGraspsResult::NO_TABLE
                                                                   : CalcGraspsResult::BAD_INPUT,
                  e.what());
    }
    r.detection_time =
        std::chrono::duration<float>(std::chrono::steady_clock::now() - start).count();
    out.detected = true;
    out.detector = detector;
    out.cloud = std::move(cloud);
    std_msgs::Header cloud_header = out.header;
    cloud_header.frame_id = cloud_frame;
    const Eigen::Isometry3d cloud_from_out = out_from_cloud.inverse();
    for (const Grasp& g : out.detection.grasps) {
      r.grasps.push_back(ros_conversions::graspToMessage(g, out.header));
      r.cloud_frame_grasps.push_back(
          ros_conversions::graspToMessage(haf_grasp::transformed(g, cloud_from_out), cloud_header));
    }
    r.hypotheses_done = static_cast<uint32_t>(out.detection.hypotheses_done);
    r.hypotheses_total = static_cast<uint32_t>(out.detection.hypotheses_total);
    std::ostringstream s;
    switch (out.detection.status) {
      case DetectionStatus::kOk:
        r.status = CalcGraspsResult::OK;
        s << r.grasps.size() << " grasps";
        break;
      case DetectionStatus::kNoGrasp:
        r.status = CalcGraspsResult::NO_GRASP;
        s << "no graspable position found";
        break;
      case DetectionStatus::kThresholdReached:
        r.status = CalcGraspsResult::THRESHOLD_REACHED;
        s << "quality_threshold " << dp.quality_threshold << " reached, " << r.grasps.size()
          << " grasps";
        break;
      case DetectionStatus::kCancelled:
        r.status = CalcGraspsResult::PREEMPTED;
        s << "preempted, best " << r.grasps.size() << " grasps so far";
        break;
      case DetectionStatus::kTimeout:
        r.status = CalcGraspsResult::TIMEOUT;
        s << "max_time " << dp.max_time << " s reached, best " << r.grasps.size()
          << " grasps so far";
        break;
    }
    s << " (" << r.hypotheses_done << "/" << r.hypotheses_total << " hypotheses, "
      << r.detection_time << " s, frame " << out.header.frame_id;
    if (views > 1) s << ", " << views << " clouds fused: " << out.cloud.size() << " points";
    if (out.detection.grasps_unreachable > 0)
      s << ", " << out.detection.grasps_unreachable
        << " grasps left out: the fingers cannot reach down or are not seen (min_finger_reach, "
           "sensor_at_cloud_origin)";
    if (out.detection.grasps_unbalanced > 0)
      s << ", " << out.detection.grasps_unbalanced
        << " grasps left out: the object would turn out of the fingers (max_moment, "
           "max_tilt_fraction)";
    s << ")";
    r.message = s.str();
  } catch (const Abort& e) {
    r.status = e.status;
    r.message = e.what();
  } catch (const BadGoal& e) {
    r.status = CalcGraspsResult::BAD_INPUT;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.status = CalcGraspsResult::INTERNAL_ERROR;
    r.message = std::string("internal error: ") + e.what();
  } catch (...) {
    r.status = CalcGraspsResult::INTERNAL_ERROR;
    r.message = "internal error: unknown exception";
  }
  if (!out.detected) {
    r.grasps.clear();
    r.cloud_frame_grasps.clear();
  }
  return out;
}

void GraspServer::publish(const Outcome& o) {
  result_pub_.publish(o.result);
  if (!o.result.grasps.empty()) best_pub_.publish(o.result.grasps.front());
  bool markers;
  ros_markers::MarkerParameters mp;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    markers = params_.publish_markers;
    mp = params_.markers;
  }
  if (!o.detected || !markers) return;
  try {
    std::unique_ptr<HypothesisGrids> best;
    if (!o.detection.grasps.empty())
      best = std::make_unique<HypothesisGrids>(
          o.detector->evaluate(o.cloud, o.detection.best_hypothesis));
    markers_pub_.publish(ros_markers::detectionMarkers(o.detection, best.get(), o.header, mp));
  } catch (const std::exception& e) {
    ROS_WARN_STREAM("grasp_server: markers not published: " << e.what());
  }
}

void GraspServer::execute(const CalcGraspsGoalConstPtr& goal) {
  cancel_ = false;
  if (server_->isPreemptRequested()) cancel_ = true;
  CalcGraspsFeedback fb;
  fb.progress = 0.0f;
  fb.best_score = 0.0f;
  server_->publishFeedback(fb);
  // Feedback while the search runs, at every further tenth of the hypotheses. The detector
  // reports each finished hypothesis in order on this (the goal's) thread.
  int last_tenth = 0;
  const ProgressCallback progress = [&](int done, int total, double best) {
    const int tenth = total > 0 ? 10 * done / total : 10;
    if (tenth <= last_tenth || done == total) return;  // the final one is sent below
    last_tenth = tenth;
    fb.progress = static_cast<float>(done) / static_cast<float>(total);
    fb.best_score = static_cast<float>(best);
    fb.hypotheses_done = static_cast<uint32_t>(done);
    fb.hypotheses_total = static_cast<uint32_t>(total);
    server_->publishFeedback(fb);
  };
  Outcome o = calculate(*goal, &cancel_, progress);
  const CalcGraspsResult& r = o.result;
  fb.progress =
      r.hypotheses_total > 0 ? static_cast<float>(r.hypotheses_done) / r.hypotheses_total : 1.0f;
  fb.best_score = r.grasps.empty() ? 0.0f : r.grasps.front().score;
  fb.hypotheses_done = r.hypotheses_done;
  fb.hypotheses_total = r.hypotheses_total;
  if (o.detected) server_->publishFeedback(fb);
  publish(o);
  switch (r.status) {
    case CalcGraspsResult::OK:
    case CalcGraspsResult::NO_GRASP:
    case CalcGraspsResult::TIMEOUT:
    case CalcGraspsResult::THRESHOLD_REACHED:
      ROS_INFO_STREAM("grasp_server: goal succeeded: " << r.message);
      server_->setSucceeded(r, r.message);
      break;
    case CalcGraspsResult::PREEMPTED:
      ROS_INFO_STREAM("grasp_server: goal preempted: " << r.message);
      server_->setPreempted(r, r.message);
      break;
    default:
      ROS_WARN_STREAM("grasp_server: goal aborted: " << r.message);
      server_->setAborted(r, r.message);
  }
}

CalcGraspsGoal GraspServer::defaultGoal(const ServerParameters& p) const {
  CalcGraspsGoal g;
  g.grasp_frame = p.base_frame;
  g.fit_table = p.cloud_fit_table;
  g.profile = p.profile;
  g.max_grasps = static_cast<uint32_t>(p.max_grasps);
  g.max_time = ros::Duration(p.max_time);
  g.quality_threshold = static_cast<float>(p.quality_threshold);
  return g;
}

void GraspServer::cloudCallback(const sensor_msgs::PointCloud2ConstPtr& msg) {
  ServerParameters p;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    p = params_;
  }
  CalcGraspsGoal goal = defaultGoal(p);
  goal.cloud = *msg;
  const Outcome o = calculate(goal, nullptr);
  ROS_INFO_STREAM("grasp_server: cloud on " << cloud_sub_.getTopic() << ": " << o.result.message);
  publish(o);
}

void GraspServer::pcdCallback(const std_msgs::StringConstPtr& msg) {
  ServerParameters p;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    p = params_;
  }
  CalcGraspsGoal goal = defaultGoal(p);
  Outcome o;
  try {
    std_msgs::Header h;
    h.frame_id = p.pcdFrame();
    goal.cloud = ros_conversions::cloudToMessage(loadCloud(msg->data), h);
    o = calculate(goal, nullptr, {}, false);  // a PCD file's frame is not the sensor's
  } catch (const CloudReadError& e) {
    o.result.status = CalcGraspsResult::BAD_INPUT;
    o.result.message = e.what();
  }
  ROS_INFO_STREAM("grasp_server: " << msg->data << ": " << o.result.message);
  publish(o);
}

void GraspServer::apply(ServerParameters p) {
  p.validate();
  std::shared_ptr<const Model> model;
  ServerParameters old;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    model = model_;
    old = params_;
  }
  if (p.model_dir != model->dir || p.use_prefilter != model->use_prefilter) {
    model = loadModel(p.model_dir, p.use_prefilter);
    ROS_INFO_STREAM("grasp_server: model " << modelDirOrDefault(p.model_dir) << " loaded ("
                                           << model->models.vertical->features.size() << " features"
                                           << (model->models.search ? ", search model" : "")
                                           << ")");
  }
  if (p.cloud_topic != old.cloud_topic) {
    ROS_WARN("grasp_server: cloud_topic changes take effect after a restart");
    p.cloud_topic = old.cloud_topic;
  }
  std::lock_guard<std::mutex> lock(config_mutex_);
  params_ = p;
  model_ = model;
}

void GraspServer::reconfigure(GraspServerConfig& config, uint32_t) {
  ServerParameters current;
  {
    std::lock_guard<std::mutex> lock(config_mutex_);
    current = params_;
  }
  try {
    apply(fromConfig(config, current));
    if (reconfigured_once_)  // the initial call from setCallback only repeats the start-up values
      ROS_INFO_STREAM("grasp_server: reconfigured (profile "
                      << config.profile << ", max_grasps " << config.max_grasps << ", max_time "
                      << config.max_time << " s, quality_threshold " << config.quality_threshold
                      << "); applies from the next goal");
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("grasp_server: reconfigure refused, parameters not changed: " << e.what());
    config = toConfig(current);  // dynamic_reconfigure reports (and stores) the values kept
  }
  reconfigured_once_ = true;
}

bool GraspServer::reloadParameters(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  try {
    apply(ServerParameters::read(pnh_));
    ServerParameters p;
    {
      std::lock_guard<std::mutex> lock(config_mutex_);
      p = params_;
    }
    reconfigure_server_->updateConfig(
        toConfig(p));  // dynamic_reconfigure clients see the new values
    res.success = true;
    res.message = "parameters reloaded";
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string("parameters not changed: ") + e.what();
  }
  ROS_INFO_STREAM("grasp_server: " << res.message);
  return true;
}

}  // namespace haf_grasp
