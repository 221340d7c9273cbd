// Safe PCD reading with the package's own reader (src/io/pcd_reader.cpp): PCL's reader
// crashed on fuzzed files and blocks on a directory.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include <cstdint>

#include <stdexcept>
#include <string>

namespace haf_grasp {

class CloudReadError : public std::runtime_error {
 public:
  enum class Code {
    kCannotOpen,  ///< missing, unreadable or not a regular file
    kCorrupt,     ///< not a PCD, malformed header or data, truncated data, no x/y/z fields
    kTooLarge,    ///< more than kMaxCloudPoints points (refused before the data is read)
  };
  CloudReadError(Code code, const std::string& what) : std::runtime_error(what), code_(code) {}
  Code code() const { return code_; }

 private:
  Code code_;
};

/// The largest cloud loadCloud() and the PointCloud2 conversion accept: 4 000 000 points
/// (13 Kinect frames; 64 MB as pcl::PointXYZ). Larger clouds are refused before their data is
/// read, so that memory stays bounded (about 250 MB peak for haf_detect at the limit).
constexpr std::uint64_t kMaxCloudPoints = 4000000;

/// Reads x/y/z of a PCD file (ascii, binary or binary_compressed; any extra fields ignored).
/// x, y and z may be of any PCD type (F 4/8, I or U 1/2/4/8), each with COUNT 1; integers
/// are converted to their float value, as pcl::io does for float fields. ASCII values must be
/// numbers of their field's type ("nan" / "inf" for F fields). An empty but well-formed file
/// gives an empty cloud.
/// @throw CloudReadError with a one-line message naming the file and the problem.
pcl::PointCloud<pcl::PointXYZ> loadCloud(const std::string& path);

/// Writes a binary PCD. @throw std::runtime_error on failure.
void saveCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud);

/// A camera pose file that is missing, not a regular file or malformed.
class CameraPoseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a camera pose file as written by haf_sim render: {"world_T_camera": [16 numbers,
/// row-major]}, a rigid transform into a z-up world whose table top is at z = 0.
/// @throw CameraPoseError with a one-line message naming the file and the problem.
Eigen::Isometry3d loadCameraPose(const std::string& path);

}  // namespace haf_grasp
