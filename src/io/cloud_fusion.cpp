#include "haf_grasp/io/cloud_fusion.hpp"

#include <cmath>

namespace haf_grasp {

namespace {

bool finite(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

CloudFusionResult fuseClouds(const std::vector<const pcl::PointCloud<pcl::PointXYZ>*>& clouds,
                             const CloudFusionParameters& params) {
  CloudFusionResult r;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    r.points += clouds[i]->size();
    if (r.points > params.max_points) {
      r.status = CloudFusionStatus::kTooManyPoints;
      r.first_over_limit = i;
      return r;
    }
  }
  std::size_t kept = 0;
  for (const auto* c : clouds)
    for (const auto& p : *c) kept += finite(p);
  r.cloud.reserve(kept);
  for (const auto* c : clouds)
    for (const auto& p : *c)
      if (finite(p)) r.cloud.push_back(p);
  r.cloud.width = static_cast<std::uint32_t>(r.cloud.size());
  r.cloud.height = 1;
  r.cloud.is_dense = true;
  return r;
}

}  // namespace haf_grasp
