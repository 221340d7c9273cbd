#include "haf_grasp/training/example_cache.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace haf_grasp {
namespace training {
namespace {

constexpr char kMagic[8] = {'H', 'A', 'F', 'J', 'E', 'X', 'C', '\0'};
constexpr std::size_t kHeaderBytes = 56, kChecksumBytes = 8;
constexpr std::uint64_t kMaxExamples = 100000000ull;

// Little-endian writing and reading, byte by byte (independent of the host's byte order).
void putUint(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
std::uint64_t getUint(const std::string& in, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return v;
}
// The bytes of `v` read as a `To` of the same size (std::bit_cast before C++20).
template <class To, class From>
To bitCast(From v) {
  static_assert(sizeof(To) == sizeof(From), "bitCast needs types of one size");
  To out;
  std::memcpy(&out, &v, sizeof out);
  return out;
}

// Bytes per example after the header: heights, label, five uint8 columns.
std::size_t bytesPerExample(std::uint64_t window) { return 4 * window * window + 4 + 5; }

CacheLoad fail(CacheStatus s, const std::string& path, const std::string& why) {
  return {s, path + ": " + why};
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= p[i];
    hash *= 1099511628211ull;
  }
  return hash;
}

Fingerprint& Fingerprint::add(std::int64_t v) {
  std::string b;
  putUint(b, static_cast<std::uint64_t>(v), 8);
  hash_ = fnv1a64(b.data(), b.size(), hash_);
  return *this;
}

Fingerprint& Fingerprint::add(double v) {
  return add(static_cast<std::int64_t>(bitCast<std::uint64_t>(v)));
}

Fingerprint& Fingerprint::add(const std::string& v) {
  add(static_cast<std::int64_t>(v.size()));
  hash_ = fnv1a64(v.data(), v.size(), hash_);
  return *this;
}

std::uint64_t examplesFingerprint(const JudgedDatasetParameters& d, std::uint64_t seed,
                                  const std::string& mesh_dir) {
  Fingerprint f;
  // The judge and scene code version: bump when a change there changes the labels.
  f.add(std::string("mujoco-judge-3"));  // 3: hollow objects keep their closed surfaces
  f.add(static_cast<std::int64_t>(seed)).add(mesh_dir).add(std::int64_t{d.scenes});
  for (double m : {d.mix.single, d.mix.pile, d.mix.packed, d.mix.basket, d.mix.stacked}) f.add(m);
  f.add(std::int64_t{d.min_objects}).add(std::int64_t{d.max_objects}).add(d.mesh_fraction);
  f.add(std::int64_t{d.rolls_per_scene}).add(std::int64_t{d.judged_per_roll});
  f.add(d.focused_fraction).add(d.protrusion).add(std::int64_t{d.views});
  f.add(std::int64_t{static_cast<int>(d.camera)});
  f.add(std::int64_t{d.votes}).add(d.vote_shift).add(d.vote_angle).add(d.hard_case_fraction);
  f.add(d.search_half).add(d.grid.cell_size).add(std::int64_t{d.grid.window});
  f.add(d.grid.min_center_height);
  if (d.grid.flat_object_height < d.grid.min_center_height)  // old fingerprints when off
    f.add(std::string("flat")).add(d.grid.flat_object_height).add(d.grid.flat_object_prominence);
  const sim::GripperParameters& g = d.gripper;
  f.add(g.name).add(g.max_opening).add(g.finger_width).add(g.finger_depth);
  f.add(g.finger_thickness).add(g.palm_width).add(g.palm_height).add(g.palm_depth);
  f.add(g.closing_force).add(g.closing_speed).add(g.finger_friction).add(g.finger_mass);
  const sim::JudgeParameters& j = d.judge;
  f.add(j.pregrasp_distance).add(j.sweep_step).add(j.standoff).add(j.penetration_tolerance);
  f.add(j.max_close_time).add(j.lift_height).add(j.lift_speed).add(j.hold_time);
  f.add(j.held_height).add(j.time_step).add(std::int64_t{j.solver_iterations});
  f.add(std::int64_t{j.noslip_iterations}).add(j.impratio);
  if (d.centred_labels) {  // enters only when enabled, so the earlier caches stay valid
    const CenteringParameters& c = d.centering;
    f.add(std::string("centred")).add(c.max_shift).add(c.drop).add(c.finger_width);
    f.add(c.finger_thickness).add(c.resolution).add(c.clearance);
  }
  // Added after the vertical-only datasets: enters only when enabled, so their caches stay valid.
  if (d.search_fraction > 0.0) {
    f.add(std::string("search")).add(d.search_fraction);
    f.add(static_cast<std::int64_t>(d.search_tilts.size()));
    for (double t : d.search_tilts) f.add(t);
    f.add(static_cast<std::int64_t>(d.search_widths.size()));
    for (double w : d.search_widths) f.add(w);
  }
  if (d.mesh_scale > 0.0) f.add(std::string("mesh_scale")).add(d.mesh_scale);  // as above
  return f.value();
}

const char* toString(CacheStatus s) {
  switch (s) {
    case CacheStatus::kLoaded:
      return "loaded";
    case CacheStatus::kMissing:
      return "missing";
    case CacheStatus::kVersionMismatch:
      return "version_mismatch";
    case CacheStatus::kFingerprintMismatch:
      return "fingerprint_mismatch";
    case CacheStatus::kCorrupt:
      return "corrupt";
  }
  return "?";
}

void saveExampleCache(const std::string& path, std::uint64_t fingerprint, const JudgedDataset& d) {
  const std::uint64_t n = d.data.size(), w = static_cast<std::uint64_t>(d.data.window);
  if (d.data.heights.size() != n * w * w || d.scene_type.size() != n || d.outcome.size() != n ||
      d.consistent.size() != n || d.success_votes.size() != n || d.hard_case.size() != n)
    throw std::runtime_error(path + ": cannot cache an inconsistent dataset");
  std::string b(kMagic, sizeof kMagic);
  putUint(b, kExampleCacheVersion, 4);
  putUint(b, w, 4);
  putUint(b, n, 8);
  putUint(b, fingerprint, 8);
  putUint(b, static_cast<std::uint32_t>(d.scenes_ok), 4);
  putUint(b, static_cast<std::uint32_t>(d.scenes_failed), 4);
  putUint(b, static_cast<std::uint32_t>(d.votes), 4);
  putUint(b, 0, 4);
  putUint(b, bitCast<std::uint64_t>(d.judge_seconds), 8);
  b.reserve(kHeaderBytes + n * bytesPerExample(w) + kChecksumBytes);
  for (float h : d.data.heights) putUint(b, bitCast<std::uint32_t>(h), 4);
  for (int l : d.data.labels) putUint(b, static_cast<std::uint32_t>(l), 4);
  for (const auto* col : {&d.scene_type, &d.outcome, &d.consistent, &d.success_votes, &d.hard_case})
    b.append(reinterpret_cast<const char*>(col->data()), col->size());
  putUint(b, fnv1a64(b.data(), b.size()), 8);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
    if (!out) throw std::runtime_error(tmp + ": cannot write the example cache");
  }
  std::filesystem::rename(tmp, path);
}

CacheLoad loadExampleCache(const std::string& path, std::uint64_t fingerprint, JudgedDataset& out) {
  out = JudgedDataset{};
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(CacheStatus::kMissing, path, "no such file");
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < kHeaderBytes + kChecksumBytes || b.compare(0, 8, kMagic, 8) != 0)
    return fail(CacheStatus::kCorrupt, path, "not an example cache (magic or header missing)");
  const std::uint64_t version = getUint(b, 8, 4);
  if (version != kExampleCacheVersion)
    return fail(CacheStatus::kVersionMismatch, path,
                "format version " + std::to_string(version) + ", this build reads version " +
                    std::to_string(kExampleCacheVersion));
  const std::uint64_t w = getUint(b, 12, 4), n = getUint(b, 16, 8);
  if (w < 1 || w > 64 || n > kMaxExamples)
    return fail(CacheStatus::kCorrupt, path,
                "window " + std::to_string(w) + " or count " + std::to_string(n) + " out of range");
  const std::size_t expected = kHeaderBytes + n * bytesPerExample(w) + kChecksumBytes;
  if (b.size() != expected)
    return fail(CacheStatus::kCorrupt, path,
                std::to_string(b.size()) + " bytes, expected " + std::to_string(expected) +
                    " (truncated or padded)");
  if (getUint(b, expected - kChecksumBytes, 8) != fnv1a64(b.data(), expected - kChecksumBytes))
    return fail(CacheStatus::kCorrupt, path, "checksum mismatch");
  if (getUint(b, 24, 8) != fingerprint)
    return fail(CacheStatus::kFingerprintMismatch, path, "written for other parameters");
  JudgedDataset d;
  d.data.window = static_cast<int>(w);
  d.scenes_ok = static_cast<int>(getUint(b, 32, 4));
  d.scenes_failed = static_cast<int>(getUint(b, 36, 4));
  d.votes = static_cast<int>(getUint(b, 40, 4));
  d.judge_seconds = bitCast<double>(getUint(b, 48, 8));
  std::size_t at = kHeaderBytes;
  d.data.heights.resize(n * w * w);
  for (float& h : d.data.heights)
    h = bitCast<float>(static_cast<std::uint32_t>(getUint(b, at, 4))), at += 4;
  d.data.labels.resize(n);
  for (int& l : d.data.labels)
    l = static_cast<std::int32_t>(static_cast<std::uint32_t>(getUint(b, at, 4))), at += 4;
  for (auto* col : {&d.scene_type, &d.outcome, &d.consistent, &d.success_votes, &d.hard_case}) {
    col->assign(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
    at += n;
  }
  out = std::move(d);
  return {CacheStatus::kLoaded, ""};
}

}  // namespace training
}  // namespace haf_grasp
