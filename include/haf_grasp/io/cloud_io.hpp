// Safe PCD reading: the header is checked before PCL parses the file, because PCL's reader
// crashes on garbage and blocks on a directory.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>

namespace haf_grasp {

class CloudReadError : public std::runtime_error {
 public:
  enum class Code {
    kCannotOpen,  ///< missing, unreadable or not a regular file
    kCorrupt,     ///< not a PCD, malformed header, truncated data, no x/y/z fields
  };
  CloudReadError(Code code, const std::string& what) : std::runtime_error(what), code_(code) {}
  Code code() const { return code_; }

 private:
  Code code_;
};

/// Reads x/y/z of a PCD file (ascii, binary or binary_compressed; any extra fields ignored).
/// An empty but well-formed file gives an empty cloud.
/// @throw CloudReadError with a one-line message naming the file and the problem.
pcl::PointCloud<pcl::PointXYZ> loadCloud(const std::string& path);

/// Writes a binary PCD. @throw std::runtime_error on failure.
void saveCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud);

}  // namespace haf_grasp
