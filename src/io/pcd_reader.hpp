// The package's own PCD (v0.7) reader: header checks, ascii / binary / binary_compressed data,
// x/y/z of any numeric type. PCL's reader is not used for reading any more: fuzzing found inputs
// on which it crashes or requests exabyte strings (doc/fuzzing.md). Internal to src/io.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <functional>
#include <istream>
#include <string>

namespace haf_grasp {
namespace pcd {

/// The largest point (sum of SIZE x COUNT over all fields) a PCD may declare: 64 KiB.
constexpr std::uint64_t kMaxPointBytes = 1 << 16;

/// Reads x/y/z of the PCD file at `path` (see loadCloud()).
/// @throw CloudReadError
pcl::PointCloud<pcl::PointXYZ> read(const std::string& path);

/// Receives decompressed bytes: `n` bytes starting at output position `pos`.
using ByteSink = std::function<void(std::uint64_t pos, const std::uint8_t* data, std::size_t n)>;

/// Decompresses an LZF stream of `compressed` bytes read from `in` into exactly `size` bytes,
/// handing them to `sink` in order of position. Memory is bounded (LZF refers back at most
/// 8 KiB), whatever `size` is.
/// @return "" on success, else what is wrong with the stream.
std::string lzfDecompress(std::istream& in, std::uint64_t compressed, std::uint64_t size,
                          const ByteSink& sink);

}  // namespace pcd
}  // namespace haf_grasp
