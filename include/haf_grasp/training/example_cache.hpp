// The judged-example cache: judged examples saved in the work folder under a fingerprint of
// every parameter that determines them, so that evaluations can be re-run without re-judging.
//
// File format, version kExampleCacheVersion (integers and floats little-endian, IEEE 754):
//
//   offset  size       field
//   0       8          magic "HAFJEXC\0"
//   8       4          uint32 format version
//   12      4          uint32 window W (cells per side, 1..64)
//   16      8          uint64 example count N (<= 1e8)
//   24      8          uint64 fingerprint of the parameters (examplesFingerprint)
//   32      4          int32 scenes generated
//   36      4          int32 scenes that failed to settle
//   40      4          int32 votes per window
//   44      4          zero
//   48      8          float64 summed judge CPU time [s]
//   56      4 N W W    float32 heights, example-major, row-major in the window [m]
//           4 N        int32 labels (+1 / -1)
//           N          uint8 scene type (sim::SceneType)
//           N          uint8 outcome of the unperturbed grasp (sim::GraspOutcome)
//           N          uint8 1 = all votes agreed
//           N          uint8 successes among the votes
//           N          uint8 hard case (HardCase)
//   end-8   8          uint64 FNV-1a 64 of every byte before it
//
// A file of another version, another fingerprint, the wrong size or a wrong checksum is refused
// with a message that says which; the pipeline then judges again and overwrites it.
#pragma once

#include "haf_grasp/training/judged_dataset.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace haf_grasp {
namespace training {

constexpr std::uint32_t kExampleCacheVersion = 1;

/// FNV-1a, 64 bit (offset basis 14695981039346656037, prime 1099511628211), continuing from
/// @p hash: a stable hash of bytes, the same on every platform and compiler.
std::uint64_t fnv1a64(const void* data, std::size_t size,
                      std::uint64_t hash = 14695981039346656037ull);

/// Canonical bytes of values for a fingerprint: integers as 8-byte little-endian, doubles as
/// their IEEE 754 bits, strings as their length then their bytes.
class Fingerprint {
 public:
  Fingerprint& add(std::int64_t v);
  Fingerprint& add(double v);
  Fingerprint& add(const std::string& v);
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

/// Fingerprint of everything that determines generateJudgedDataset's result (not threads),
/// the dataset seed and the mesh folder.
std::uint64_t examplesFingerprint(const JudgedDatasetParameters& params, std::uint64_t seed,
                                  const std::string& mesh_dir);

enum class CacheStatus {
  kLoaded,
  kMissing,              ///< no such file
  kVersionMismatch,      ///< written by another format version
  kFingerprintMismatch,  ///< written for other parameters
  kCorrupt               ///< wrong magic, sizes out of range, truncated, or checksum mismatch
};
const char* toString(CacheStatus s);

struct CacheLoad {
  CacheStatus status = CacheStatus::kMissing;
  std::string message;  ///< one line naming the file and the problem (empty when loaded)
};

/// Reads @p path into @p out (left empty unless kLoaded).
CacheLoad loadExampleCache(const std::string& path, std::uint64_t fingerprint, JudgedDataset& out);

/// Writes @p d atomically (a temporary file, then a rename).
/// @throw std::runtime_error naming the file if it cannot be written or @p d is inconsistent.
void saveExampleCache(const std::string& path, std::uint64_t fingerprint, const JudgedDataset& d);

}  // namespace training
}  // namespace haf_grasp
