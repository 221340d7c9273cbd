#include "haf_grasp/sim/haf_method.hpp"

#include "haf_grasp/core/grasp_detector.hpp"

#include <stdexcept>

namespace haf_grasp {
namespace sim {

HafMethod::HafMethod(const std::string& model_dir, std::string name, const std::string& profile,
                     double max_opening, const CenteringParameters& centering,
                     bool use_sensor_origin, const BalanceParameters& balance,
                     std::optional<double> search_score_offset)
    : name_(std::move(name)) {
  if (profile != "top" && profile != "full")
    throw std::invalid_argument("HafMethod: unknown profile '" + profile + "' (top, full)");
  if (!(max_opening >= 0.0)) throw std::invalid_argument("HafMethod: max_opening must be >= 0");
  DetectorParameters params =
      profile == "full" ? DetectorParameters::full() : DetectorParameters::top();
  params.threads = 1;
  params.centering = centering;
  params.balance = balance;
  if (search_score_offset) params.search_score_offset = *search_score_offset;
  if (max_opening > 0.0) params.max_opening_width = max_opening;
  const DetectorModels models = DetectorModels::load(model_dir, params.use_prefilter);
  fused_detector_ = std::make_unique<GraspDetector>(models, params);
  params.use_sensor_origin = use_sensor_origin;  // one view: the camera is the sensor
  detector_ = std::make_unique<GraspDetector>(models, params);
}

HafMethod::~HafMethod() = default;

Proposal HafMethod::propose(const View& view, Rng&) const {
  Proposal out;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  setSensorOrigin(cloud, view.world_T_camera.translation());  // read only for one view
  for (const auto& p : view.cloud) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d w = view.world_T_camera * p.cast<double>();
    if (std::abs(w.x()) > view.search_half || std::abs(w.y()) > view.search_half) continue;
    cloud.push_back(pcl::PointXYZ(static_cast<float>(w.x()), static_cast<float>(w.y()),
                                  static_cast<float>(w.z())));
  }
  try {
    out.grasps = (view.views == 1 ? *detector_ : *fused_detector_).detect(cloud).grasps;
  } catch (const DetectionError&) {
    // Nothing usable to grasp in this view: the protocol's "no grasp found".
  } catch (const std::exception& e) {
    out.error = std::string("haf detector: ") + e.what();
  }
  return out;
}

}  // namespace sim
}  // namespace haf_grasp
