// Helpers shared by the unit tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace haf_grasp {
namespace test {

/// A fresh folder /tmp/<name>_<pid>, created once per process.
inline std::string scratchDir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p.string();
}

/// Writes `bytes` to `dir`/`name` and returns the path.
inline std::string writeFile(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace test
}  // namespace haf_grasp
