#include "haf_grasp/core/table_frame.hpp"

#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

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

  // Plain RANSAC from pcl_sample_consensus (pcl_segmentation would drag in pcl_ml, which
  // carries its own incompatible copy of libsvm's symbols).
  std::srand(params.seed);  // PCL's RANSAC draws samples with rand()
  pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(
      new pcl::SampleConsensusModelPlane<pcl::PointXYZ>(finite));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, params.distance_threshold);
  ransac.setMaxIterations(params.max_iterations);
  if (!ransac.computeModel()) return fit;
  pcl::Indices inlier_idx;
  ransac.getInliers(inlier_idx);
  Eigen::VectorXf coeff;
  ransac.getModelCoefficients(coeff);
  if (inlier_idx.size() >= 3) {
    Eigen::VectorXf refined;
    model->optimizeModelCoefficients(inlier_idx, coeff, refined);
    if (refined.size() == 4 && refined.allFinite()) {
      coeff = refined;
      model->selectWithinDistance(coeff, params.distance_threshold, inlier_idx);
    }
  }
  if (coeff.size() != 4 ||
      inlier_idx.size() < params.min_inlier_fraction * static_cast<double>(finite->size()))
    return fit;
  Eigen::Vector3d n(coeff[0], coeff[1], coeff[2]);
  double d = coeff[3];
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
  for (const auto i : inlier_idx)
    centroid += finite->points[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  centroid /= static_cast<double>(inlier_idx.size());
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
  fit.inliers = inlier_idx.size();
  return fit;
}

}  // namespace haf_grasp
