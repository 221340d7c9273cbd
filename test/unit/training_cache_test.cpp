// The judged-example cache (example_cache.hpp): stable hash, round trip, and refusal of files
// of another version, other parameters, truncated or corrupted.
#include "haf_grasp/training/example_cache.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

using namespace haf_grasp;
using namespace haf_grasp::training;

namespace {

// Two 2 x 2 windows with every column filled.
JudgedDataset smallDataset() {
  JudgedDataset d;
  d.data.window = 2;
  d.data.heights = {0.01f, 0.02f, 0.03f, 0.04f, 0.0f, -0.5f, 1e-7f, 0.125f};
  d.data.labels = {1, -1};
  d.scene_type = {0, 3};
  d.outcome = {0, 2};
  d.consistent = {1, 0};
  d.success_votes = {5, 2};
  d.hard_case = {2, 6};
  d.votes = 5;
  d.scenes_ok = 7;
  d.scenes_failed = 1;
  d.judge_seconds = 12.5;
  return d;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& b) {
  std::ofstream(path, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

std::string cachePath(const std::string& name) {
  return test::scratchDir("haf_cache_test") + "/" + name;
}

}  // namespace

TEST(Fnv1a64, PublishedTestVectors) {
  // The FNV reference's test vectors: "" is the offset basis.
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ull);
  // Continuing from a hash is the hash of the concatenation.
  EXPECT_EQ(fnv1a64("bar", 3, fnv1a64("foo", 3)), 0x85944171f73967e8ull);
}

TEST(Fingerprint, HashesCanonicalLittleEndianBytes) {
  // add(1) then add("ab"): 8 bytes 01 00 .. 00, 8 bytes 02 00 .. 00 (the length), 'a' 'b'.
  const unsigned char bytes[] = {1, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 'a', 'b'};
  const std::uint64_t expected = fnv1a64(bytes, sizeof bytes);
  EXPECT_EQ(expected, 0xd7f08d97d9df7665ull);  // FNV-1a 64 of those 18 bytes, by a reference
  EXPECT_EQ(Fingerprint().add(std::int64_t{1}).add(std::string("ab")).value(), expected);
  // A double is hashed as its IEEE 754 bits: 1.0 = 0x3FF0000000000000.
  EXPECT_EQ(Fingerprint().add(1.0).value(),
            Fingerprint().add(static_cast<std::int64_t>(0x3FF0000000000000ll)).value());
}

namespace {
std::uint64_t centredFingerprint(JudgedDatasetParameters p) {
  p.centred_labels = true;
  return examplesFingerprint(p, 1, "");
}
}  // namespace

TEST(ExamplesFingerprint, FollowsEveryLabelParameterNotThreads) {
  JudgedDatasetParameters p;
  const std::uint64_t base = examplesFingerprint(p, 1, "");
  EXPECT_EQ(examplesFingerprint(p, 1, ""), base);
  JudgedDatasetParameters q = p;
  q.threads = 7;
  EXPECT_EQ(examplesFingerprint(q, 1, ""), base);
  EXPECT_NE(examplesFingerprint(p, 2, ""), base);
  EXPECT_NE(examplesFingerprint(p, 1, "ycb"), base);
  q = p;
  q.votes = 5;
  EXPECT_NE(examplesFingerprint(q, 1, ""), base);
  q = p;
  q.vote_angle *= 2;
  EXPECT_NE(examplesFingerprint(q, 1, ""), base);
  q = p;
  q.hard_case_fraction = 0.3;
  EXPECT_NE(examplesFingerprint(q, 1, ""), base);
  q = p;
  q.camera = sim::CameraSetup::kSideView;
  EXPECT_NE(examplesFingerprint(q, 1, ""), base);
  q = p;
  q.gripper.closing_force += 1;
  EXPECT_NE(examplesFingerprint(q, 1, ""), base);
  // Centred labels: off, the centring parameters do not matter; on, they do.
  q = p;
  q.centering.max_shift = 0.01;
  EXPECT_EQ(examplesFingerprint(q, 1, ""), base);
  q.centred_labels = true;
  const std::uint64_t centred = examplesFingerprint(q, 1, "");
  EXPECT_NE(centred, base);
  q.centering.max_shift = 0.02;
  EXPECT_NE(examplesFingerprint(q, 1, ""), centred);
  q.centering.min_reach = 0.0;  // the reach check does not change the judged grasp
  EXPECT_EQ(examplesFingerprint(q, 1, ""), centredFingerprint(p));
  // The full-search draws: off, their lists do not matter (vertical-only caches stay valid).
  q = p;
  q.search_widths = {0.5};
  EXPECT_EQ(examplesFingerprint(q, 1, ""), base);
  q.search_fraction = 1.0;
  const std::uint64_t search = examplesFingerprint(q, 1, "");
  EXPECT_NE(search, base);
  q.search_widths = {0.25};
  EXPECT_NE(examplesFingerprint(q, 1, ""), search);
  q.search_widths = {0.5};
  q.search_tilts = {0.0, 0.2};
  EXPECT_NE(examplesFingerprint(q, 1, ""), search);
  // Stretched meshes: 0 hashes as before (the unstretched caches stay valid), each value apart.
  q = p;
  q.mesh_scale = 0.0;
  EXPECT_EQ(examplesFingerprint(q, 1, ""), base);
  q.mesh_scale = 0.2;
  const std::uint64_t stretched = examplesFingerprint(q, 1, "");
  EXPECT_NE(stretched, base);
  q.mesh_scale = 0.1;
  EXPECT_NE(examplesFingerprint(q, 1, ""), stretched);
}

TEST(ExampleCache, RoundTripKeepsEveryField) {
  const std::string path = cachePath("round_trip.bin");
  const JudgedDataset d = smallDataset();
  saveExampleCache(path, 42, d);
  // Header 56 + 2 x (16 + 4 + 5) + checksum 8.
  EXPECT_EQ(readBytes(path).size(), 56u + 2 * 25 + 8);
  JudgedDataset r;
  const CacheLoad c = loadExampleCache(path, 42, r);
  ASSERT_EQ(c.status, CacheStatus::kLoaded) << c.message;
  EXPECT_EQ(r.data.window, 2);
  EXPECT_EQ(r.data.heights, d.data.heights);
  EXPECT_EQ(r.data.labels, d.data.labels);
  EXPECT_EQ(r.scene_type, d.scene_type);
  EXPECT_EQ(r.outcome, d.outcome);
  EXPECT_EQ(r.consistent, d.consistent);
  EXPECT_EQ(r.success_votes, d.success_votes);
  EXPECT_EQ(r.hard_case, d.hard_case);
  EXPECT_EQ(r.votes, 5);
  EXPECT_EQ(r.scenes_ok, 7);
  EXPECT_EQ(r.scenes_failed, 1);
  EXPECT_EQ(r.judge_seconds, 12.5);
  // The version field (bytes 8..11, little-endian).
  const std::string b = readBytes(path);
  EXPECT_EQ(b.substr(0, 8), std::string("HAFJEXC\0", 8));
  EXPECT_EQ(static_cast<unsigned char>(b[8]), kExampleCacheVersion);
  EXPECT_EQ(b[9] | b[10] | b[11], 0);
}

TEST(ExampleCache, MissingFileIsReportedAsMissing) {
  JudgedDataset r;
  const CacheLoad c = loadExampleCache(cachePath("does_not_exist.bin"), 1, r);
  EXPECT_EQ(c.status, CacheStatus::kMissing);
  EXPECT_NE(c.message.find("does_not_exist.bin"), std::string::npos) << c.message;
}

TEST(ExampleCache, OtherVersionIsRefused) {
  const std::string path = cachePath("version.bin");
  saveExampleCache(path, 42, smallDataset());
  std::string b = readBytes(path);
  b[8] = static_cast<char>(kExampleCacheVersion + 1);
  writeBytes(path, b);
  JudgedDataset r;
  const CacheLoad c = loadExampleCache(path, 42, r);
  EXPECT_EQ(c.status, CacheStatus::kVersionMismatch);
  EXPECT_NE(c.message.find("version " + std::to_string(kExampleCacheVersion + 1)),
            std::string::npos)
      << c.message;
  EXPECT_EQ(r.data.size(), 0u);
}

TEST(ExampleCache, OtherParametersAreRefused) {
  const std::string path = cachePath("fingerprint.bin");
  saveExampleCache(path, 42, smallDataset());
  JudgedDataset r;
  const CacheLoad c = loadExampleCache(path, 43, r);
  EXPECT_EQ(c.status, CacheStatus::kFingerprintMismatch);
  EXPECT_NE(c.message.find("other parameters"), std::string::npos) << c.message;
  EXPECT_EQ(r.data.size(), 0u);
}

TEST(ExampleCache, TruncatedCorruptedOrForeignFilesAreRefused) {
  const std::string path = cachePath("corrupt.bin");
  saveExampleCache(path, 42, smallDataset());
  const std::string good = readBytes(path);
  JudgedDataset r;
  // Truncated by one byte.
  writeBytes(path, good.substr(0, good.size() - 1));
  CacheLoad c = loadExampleCache(path, 42, r);
  EXPECT_EQ(c.status, CacheStatus::kCorrupt);
  EXPECT_NE(c.message.find("truncated"), std::string::npos) << c.message;
  // One height bit flipped.
  std::string bad = good;
  bad[60] = static_cast<char>(bad[60] ^ 0x01);
  writeBytes(path, bad);
  c = loadExampleCache(path, 42, r);
  EXPECT_EQ(c.status, CacheStatus::kCorrupt);
  EXPECT_NE(c.message.find("checksum"), std::string::npos) << c.message;
  EXPECT_EQ(r.data.size(), 0u);
  // An example count that does not fit the file.
  bad = good;
  bad[16] = 3;
  writeBytes(path, bad);
  EXPECT_EQ(loadExampleCache(path, 42, r).status, CacheStatus::kCorrupt);
  // Not a cache at all (the old headerless format starts with the count).
  writeBytes(path, std::string(200, '\x01'));
  c = loadExampleCache(path, 42, r);
  EXPECT_EQ(c.status, CacheStatus::kCorrupt);
  EXPECT_NE(c.message.find("not an example cache"), std::string::npos) << c.message;
}

TEST(ExampleCache, InconsistentDatasetIsNotWritten) {
  JudgedDataset d = smallDataset();
  d.hard_case.pop_back();
  EXPECT_THROW(saveExampleCache(cachePath("inconsistent.bin"), 1, d), std::runtime_error);
}
