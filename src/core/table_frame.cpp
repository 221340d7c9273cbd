#include "haf_grasp/core/table_frame.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <cstdlib>

namespace haf_grasp {

TableFit fitTable(const pcl::PointCloud<pcl::PointXYZ>& cloud, const TableFitParameters& params) {
  TableFit fit;
  pcl::PointCloud<pcl::PointXYZ>::Ptr finite(new pcl::PointCloud<pcl::PointXYZ>);
  finite->reserve(cloud.size());
  for (const auto& p : cloud.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite->push_back(p);
  if (finite->size() < 3) return fit;

  std::srand(params.seed);  // PCL's RANSAC draws samples with rand()
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(params.distance_threshold);
  seg.setMaxIterations(params.max_iterations);
  seg.setInputCloud(finite);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeff;
  seg.segment(inliers, coeff);
  if (coeff.values.size() != 4 ||
      inliers.indices.size() < params.min_inlier_fraction * static_cast<double>(finite->size()))
    return fit;

  Eigen::Vector3d n(coeff.values[0], coeff.values[1], coeff.values[2]);
  double d = coeff.values[3];
  const double norm = n.norm();
  if (!(norm > 0.0)) return fit;
  n /= norm;
  d /= norm;
  // The sensor (input origin) must be on the positive side (n.0 + d > 0). A cloud already in
  // a table frame has its origin on the plane; there "up" is the input's +z.
  const bool flip = std::abs(d) < 1e-3 ? n.z() < 0.0 : d < 0.0;
  if (flip) {
    n = -n;
    d = -d;
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : inliers.indices) centroid += finite->points[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  centroid /= static_cast<double>(inliers.indices.size());
  const Eigen::Vector3d origin = centroid - (n.dot(centroid) + d) * n;

  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n.x() * n;
  if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitY() - n.y() * n;
  x.normalize();
  const Eigen::Vector3d y = n.cross(x);
  Eigen::Matrix3d input_from_table_rot;
  input_from_table_rot.col(0) = x;
  input_from_table_rot.col(1) = y;
  input_from_table_rot.col(2) = n;
  Eigen::Isometry3d input_from_table = Eigen::Isometry3d::Identity();
  input_from_table.linear() = input_from_table_rot;
  input_from_table.translation() = origin;

  fit.found = true;
  fit.table_from_input = input_from_table.inverse();
  fit.plane << n, d;
  fit.inliers = inliers.indices.size();
  return fit;
}

}  // namespace haf_grasp
