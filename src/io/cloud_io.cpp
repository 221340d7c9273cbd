#include "haf_grasp/io/cloud_io.hpp"

#include "pcd_reader.hpp"

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

namespace haf_grasp {
namespace {

[[noreturn]] void badPose(const std::string& path, const std::string& what) {
  throw CameraPoseError(path + ": " + what);
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> loadCloud(const std::string& path) { return pcd::read(path); }

void saveCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (cloud.empty()) {
    std::ofstream out(path);
    out << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
    if (!out) throw std::runtime_error(path + ": cannot write");
    return;
  }
  if (pcl::io::savePCDFileBinary(path, cloud) < 0)
    throw std::runtime_error(path + ": cannot write");
}

Eigen::Isometry3d loadCameraPose(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) badPose(path, "no such camera pose file");
  if (!fs::is_regular_file(path, ec)) badPose(path, "camera pose file is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) badPose(path, "cannot open camera pose file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) badPose(path, "cannot read camera pose file");
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    const auto& m = j.at("world_T_camera");
    if (!m.is_array() || m.size() != 16) badPose(path, "world_T_camera needs 16 numbers");
    Eigen::Matrix4d t;
    for (int k = 0; k < 16; ++k) t(k / 4, k % 4) = m.at(k).get<double>();
    Eigen::Isometry3d pose;
    pose.matrix() = t;
    const Eigen::Matrix3d r = pose.linear();
    if (!t.allFinite() || !(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-4) ||
        r.determinant() < 0 || t.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      badPose(path, "world_T_camera is not a rigid transform");
    return pose;
  } catch (const nlohmann::json::exception& e) {
    badPose(path, "not a camera pose file (" + std::string(e.what()) + ")");
  }
}

}  // namespace haf_grasp
