// Fusion of several views of one scene (e.g. two cameras, or a camera and a recognised object's
// model) into the one cloud the detector reads. The clouds must already be in one frame: the
// caller transforms them (the ROS layer does it with tf).
#pragma once

#include "haf_grasp/io/cloud_io.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace haf_grasp {

struct CloudFusionParameters {
  /// Most points the inputs may hold together (NaN points included, since they are counted
  /// before anything is copied). Default: the limit of one cloud, kMaxCloudPoints, so that a
  /// fused cloud never needs more memory than the largest single cloud accepted.
  std::uint64_t max_points = kMaxCloudPoints;
};

enum class CloudFusionStatus {
  kOk,             ///< `cloud` holds the fused points
  kTooManyPoints,  ///< the inputs hold more than max_points together; `cloud` is empty
};

struct CloudFusionResult {
  CloudFusionStatus status = CloudFusionStatus::kOk;
  /// Every finite point of the inputs, in input order (cloud 0's points first); unorganised
  /// (height 1). Non-finite points are dropped: they carry nothing and the detector skips them.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  /// Points counted: all of them (kOk), or up to and including the input that passed the
  /// limit (kTooManyPoints).
  std::uint64_t points = 0;
  /// kTooManyPoints: index of the first input at which the running total passed max_points.
  std::size_t first_over_limit = 0;
};

/// Concatenates clouds that are in one frame. A height grid keeps the highest point per cell,
/// so overlapping views need no de-duplication: a surface seen twice gives the same heights.
/// Null pointers are not allowed. Thread-safe (no shared state).
CloudFusionResult fuseClouds(const std::vector<const pcl::PointCloud<pcl::PointXYZ>*>& clouds,
                             const CloudFusionParameters& params = {});

}  // namespace haf_grasp
