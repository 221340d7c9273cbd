#include "haf_grasp/io/cloud_io.hpp"

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace haf_grasp {
namespace {

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw CloudReadError(CloudReadError::Code::kCorrupt, path + ": " + what);
}

// Validates the header and the data size; PCL is only handed files that pass.
void checkPcd(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw CloudReadError(CloudReadError::Code::kCannotOpen, path + ": no such file");
  if (!fs::is_regular_file(path, ec))
    throw CloudReadError(CloudReadError::Code::kCannotOpen, path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CloudReadError(CloudReadError::Code::kCannotOpen, path + ": cannot open for reading");
  const auto file_size = static_cast<std::uint64_t>(fs::file_size(path, ec));

  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long width = -1, height = -1, points = -1;
  std::string data;
  std::string line;
  constexpr std::size_t kMaxHeader = 1 << 16;
  std::size_t header_bytes = 0;
  while (data.empty()) {
    if (!std::getline(in, line)) corrupt(path, "not a PCD file (no DATA line)");
    header_bytes += line.size() + 1;
    if (header_bytes > kMaxHeader) corrupt(path, "not a PCD file (header too long)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    for (unsigned char ch : line)
      if (ch < 9 || (ch > 13 && ch < 32) || ch > 126) corrupt(path, "not a PCD file (binary header)");
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::string tok;
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      while (ls >> tok) fields.push_back(tok);
    } else if (key == "SIZE" || key == "COUNT") {
      auto& dst = key == "SIZE" ? sizes : counts;
      int v;
      while (ls >> v) dst.push_back(v);
      if (!ls.eof()) corrupt(path, "bad " + key + " line");
    } else if (key == "TYPE") {
      while (ls >> tok) {
        if (tok.size() != 1 || std::string("FIU").find(tok[0]) == std::string::npos)
          corrupt(path, "bad TYPE '" + tok + "'");
        types.push_back(tok[0]);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      long v = -1;
      if (!(ls >> v) || v < 0) corrupt(path, "bad " + key + " line");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "DATA") {
      if (!(ls >> data)) corrupt(path, "bad DATA line");
    } else {
      corrupt(path, "not a PCD file (unknown header line '" + key + "')");
    }
  }
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    corrupt(path, "unknown DATA format '" + data + "'");
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size())
    corrupt(path, "FIELDS, SIZE and TYPE do not match");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) corrupt(path, "COUNT does not match FIELDS");
  for (const char* f : {"x", "y", "z"})
    if (std::find(fields.begin(), fields.end(), f) == fields.end())
      corrupt(path, std::string("no '") + f + "' field");
  if (width < 0) corrupt(path, "no WIDTH");
  if (height < 0) height = 1;
  if (points < 0) points = width * height;
  if (points != width * height) corrupt(path, "POINTS != WIDTH * HEIGHT");
  std::uint64_t point_step = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8)
      corrupt(path, "bad SIZE " + std::to_string(sizes[i]));
    if (counts[i] < 1) corrupt(path, "bad COUNT");
    point_step += static_cast<std::uint64_t>(sizes[i]) * static_cast<std::uint64_t>(counts[i]);
  }
  const std::uint64_t data_start = static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t available = file_size > data_start ? file_size - data_start : 0;
  const std::uint64_t needed = point_step * static_cast<std::uint64_t>(points);
  if (data == "binary" && available < needed)
    corrupt(path, "truncated: " + std::to_string(available) + " data bytes, expected " +
                      std::to_string(needed));
  if (data == "ascii") {
    // PCL accepts a short last line; count complete lines ourselves.
    std::size_t values_per_point = 0;
    for (int c : counts) values_per_point += static_cast<std::size_t>(c);
    long complete = 0;
    while (complete < points && std::getline(in, line)) {
      std::istringstream ls(line);
      std::size_t n = 0;
      std::string tok;
      while (ls >> tok) ++n;
      if (n == 0) continue;
      if (n != values_per_point)
        corrupt(path, "point " + std::to_string(complete + 1) + " has " + std::to_string(n) +
                          " values, expected " + std::to_string(values_per_point));
      ++complete;
    }
    if (complete < points)
      corrupt(path, "truncated: " + std::to_string(complete) + " of " + std::to_string(points) +
                        " points");
  }
  if (data == "binary_compressed" && points > 0) {
    std::uint32_t sizes2[2] = {0, 0};
    if (!in.read(reinterpret_cast<char*>(sizes2), sizeof(sizes2)))
      corrupt(path, "truncated compressed data");
    if (sizes2[1] != needed) corrupt(path, "compressed block size does not match the header");
    if (available < sizeof(sizes2) + static_cast<std::uint64_t>(sizes2[0]))
      corrupt(path, "truncated: compressed block is " + std::to_string(sizes2[0]) +
                        " bytes, file holds " + std::to_string(available - sizeof(sizes2)));
  }
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> loadCloud(const std::string& path) {
  checkPcd(path);
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // errors are ours to report
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::PCDReader reader;
  int rc = -1;
  try {
    rc = reader.read(path, cloud);
  } catch (const std::exception& e) {
    corrupt(path, std::string("unreadable PCD (") + e.what() + ")");
  }
  if (rc < 0) corrupt(path, "unreadable PCD (malformed or truncated data)");
  return cloud;
}

void saveCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (cloud.empty()) {
    std::ofstream out(path);
    out << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
    if (!out) throw std::runtime_error(path + ": cannot write");
    return;
  }
  if (pcl::io::savePCDFileBinary(path, cloud) < 0) throw std::runtime_error(path + ": cannot write");
}

}  // namespace haf_grasp
