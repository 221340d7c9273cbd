// The package's own PCD reader (src/io/pcd_reader.cpp): LZF decompression on hand-made streams,
// agreement with PCL's reader on files PCL writes and on the shared Kinect clouds, and the
// inputs on which PCL's reader crashed (doc/fuzzing.md). Every file is written here.
#include "../../src/io/pcd_reader.hpp"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>

#include "haf_grasp/io/cloud_io.hpp"
#include "test_util.hpp"

using namespace haf_grasp;

namespace {

std::string dir() {
  static const std::string d = test::scratchDir("haf_pcd_reader_test");
  return d;
}

// Decompresses `stream` into `size` bytes; the error ("" = none) goes to `err`.
std::string lzf(const std::string& stream, std::uint64_t size, std::string* err) {
  std::istringstream in(stream);
  std::string out;
  *err = pcd::lzfDecompress(in, stream.size(), size,
                            [&](std::uint64_t pos, const std::uint8_t* data, std::size_t n) {
                              EXPECT_EQ(pos, out.size());
                              out.append(reinterpret_cast<const char*>(data), n);
                            });
  return out;
}

std::string lzfOk(const std::string& stream, std::uint64_t size) {
  std::string err;
  const std::string out = lzf(stream, size, &err);
  EXPECT_EQ(err, "");
  return out;
}

// A back reference of `len` (>= 3) bytes from `distance` (1..8192) bytes back.
std::string backRef(std::size_t len, std::size_t distance) {
  const std::size_t l = len - 2, d = distance - 1;
  std::string s;
  if (l < 7) {
    s += static_cast<char>((l << 5) | (d >> 8));
  } else {
    s += static_cast<char>((7 << 5) | (d >> 8));
    s += static_cast<char>(l - 7);
  }
  s += static_cast<char>(d & 0xff);
  return s;
}

bool sameXyz(const pcl::PointXYZ& a, const pcl::PointXYZ& b) {
  for (int k = 0; k < 3; ++k) {
    const float u = a.data[k], v = b.data[k];
    if (!(u == v || (std::isnan(u) && std::isnan(v)))) return false;
  }
  return true;
}

// loadCloud agrees with PCL's own reader on `path`: size, organisation, every x/y/z.
void expectSameAsPcl(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> ref;
  ASSERT_EQ(pcl::io::loadPCDFile(path, ref), 0) << path;
  const auto ours = loadCloud(path);
  ASSERT_EQ(ours.size(), ref.size()) << path;
  EXPECT_EQ(ours.width, ref.width) << path;
  EXPECT_EQ(ours.height, ref.height) << path;
  EXPECT_EQ(ours.is_dense, ref.is_dense) << path;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) differ += !sameXyz(ours[i], ref[i]);
  EXPECT_EQ(differ, 0u) << path;
}

}  // namespace

TEST(Lzf, HandMadeStreams) {
  EXPECT_EQ(lzfOk(std::string("\x02"
                              "abc",
                              4),
                  3),
            "abc");
  // "abc", then 6 bytes from 3 back (overlapping): abcabcabc.
  EXPECT_EQ(lzfOk(std::string("\x02"
                              "abc",
                              4) +
                      backRef(6, 3),
                  9),
            "abcabcabc");
  // A long reference (length byte): 'x' then 20 more from 1 back.
  EXPECT_EQ(lzfOk(std::string("\x00"
                              "x",
                              2) +
                      backRef(20, 1),
                  21),
            std::string(21, 'x'));
}

TEST(Lzf, BadStreamsAreErrorsNotCrashes) {
  std::string err;
  lzf(backRef(3, 1), 3, &err);  // refers before the start
  EXPECT_NE(err.find("before the start"), std::string::npos) << err;
  lzf(std::string("\x05"
                  "ab",
                  3),
      6, &err);  // literal cut short
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  lzf(std::string("\x02"
                  "abc",
                  4),
      2, &err);  // more than declared
  EXPECT_NE(err.find("more data"), std::string::npos) << err;
  lzf(std::string("\x02"
                  "abc",
                  4),
      5, &err);  // less than declared
  EXPECT_NE(err.find("3 bytes"), std::string::npos) << err;
  lzf(std::string("\x00"
                  "x",
                  2) +
          "\xe0",
      40, &err);  // reference without its length byte
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
}

// References 8192 bytes back (LZF's longest) across the reader's buffer boundary (64 KiB):
// the output repeats with period 8192.
TEST(Lzf, LongestReferencesAcrossTheBuffer) {
  std::mt19937 rng(3);
  std::string stream, expected;
  for (int run = 0; run < 256; ++run) {  // 256 literal runs of 32 bytes = 8192 bytes
    stream += static_cast<char>(31);
    for (int i = 0; i < 32; ++i) {
      const char c = static_cast<char>(rng() & 0xff);
      stream += c;
      expected += c;
    }
  }
  while (expected.size() + 264 <= 200000) {
    stream += backRef(264, 8192);
    for (int i = 0; i < 264; ++i) expected += expected[expected.size() - 8192];
  }
  const std::string out = lzfOk(stream, expected.size());
  ASSERT_EQ(out.size(), expected.size());
  EXPECT_TRUE(out == expected);
}

// Every PCL data format, with extra fields of other types around x/y/z, and NaN points.
TEST(PcdReader, AgreesWithPclOnFilesPclWrites) {
  pcl::PointCloud<pcl::PointXYZRGBNormal> cloud;
  cloud.width = 37;
  cloud.height = 11;
  cloud.resize(cloud.width * cloud.height);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& p = cloud[i];
    p.x = u(rng), p.y = u(rng), p.z = u(rng);
    p.normal_x = u(rng), p.curvature = u(rng);
    p.rgba = rng();
    if (i % 7 == 3) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  }
  cloud.is_dense = false;
  const std::string d = dir();
  ASSERT_EQ(pcl::io::savePCDFileASCII(d + "/a.pcd", cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(d + "/b.pcd", cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(d + "/c.pcd", cloud), 0);
  for (const char* f : {"/a.pcd", "/b.pcd", "/c.pcd"}) expectSameAsPcl(d + f);
  // The binary and compressed files hold the exact floats.
  const auto c = loadCloud(d + "/c.pcd");
  ASSERT_EQ(c.size(), cloud.size());
  EXPECT_EQ(c[100].x, cloud[100].x);
  EXPECT_EQ(c[cloud.size() - 1].z, cloud[cloud.size() - 1].z);
}

TEST(PcdReader, AgreesWithPclOnTheSharedClouds) {
  const std::string folder = std::string(HAF_SHARED_DIR) + "/data/real_clouds";
  ASSERT_TRUE(std::filesystem::is_directory(folder)) << folder << " is missing";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(folder))
    if (e.path().extension() == ".pcd") {
      expectSameAsPcl(e.path().string());
      ++files;
    }
  EXPECT_GE(files, 6);
}

TEST(PcdReader, EmptyPointsAndOversizedPoints) {
  const std::string h = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    const auto c =
        loadCloud(test::writeFile(dir(), std::string("zero_") + data + ".pcd",
                                  h + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA " + data + "\n"));
    EXPECT_TRUE(c.empty()) << data;
  }
  // A point of 4 + 4 + 4 + 4 * 20000 bytes: more than 64 KiB.
  const std::string big =
      "VERSION 0.7\nFIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 20000\nWIDTH 1\n"
      "HEIGHT 1\nPOINTS 1\nDATA binary\n" +
      std::string(12 + 80000, '\0');
  try {
    loadCloud(test::writeFile(dir(), "big_point.pcd", big));
    ADD_FAILURE() << "a point of 80012 bytes was accepted";
  } catch (const CloudReadError& e) {
    EXPECT_EQ(e.code(), CloudReadError::Code::kCorrupt);
    EXPECT_NE(std::string(e.what()).find("limit of 65536"), std::string::npos) << e.what();
  }
}

// A compressed block whose LZF stream is garbage or cut short: one clear refusal.
TEST(PcdReader, CorruptCompressedDataIsRefused) {
  const std::string h =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "POINTS 2\nDATA binary_compressed\n";
  auto sizes = [](std::uint32_t c, std::uint32_t u) {
    std::string s(8, '\0');
    std::memcpy(&s[0], &c, 4);
    std::memcpy(&s[4], &u, 4);
    return s;
  };
  const std::string garbage = backRef(10, 5) + backRef(10, 5);  // refers before the start
  for (const auto& body : {sizes(static_cast<std::uint32_t>(garbage.size()), 24) + garbage,
                           sizes(4, 24) + std::string("\x1f"
                                                      "abc",
                                                      4)}) {
    try {
      loadCloud(test::writeFile(dir(), "bad_lzf.pcd", h + body));
      ADD_FAILURE() << "corrupt compressed data was accepted";
    } catch (const CloudReadError& e) {
      EXPECT_EQ(e.code(), CloudReadError::Code::kCorrupt);
      EXPECT_NE(std::string(e.what()).find("bad compressed data"), std::string::npos) << e.what();
    }
  }
}

// The shapes of the inputs on which PCL's reader crashed under the fuzzer (doc/fuzzing.md):
// a binary comment byte and a second header inside binary data, and a binary cloud followed by
// text. The data is read as what the header declares.
TEST(PcdReader, InputsThatCrashedPclAreReadAsDeclared) {
  const std::string second_header = "VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\n";
  const std::string a =
      "#\xd0\x0b\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
      "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" +
      second_header;  // 34 bytes >= 2 points of 12
  const auto ca = loadCloud(test::writeFile(dir(), "second_header.pcd", a));
  ASSERT_EQ(ca.size(), 2u);
  float x0;
  std::memcpy(&x0, second_header.data(), 4);
  EXPECT_TRUE(ca[0].x == x0 || (std::isnan(ca[0].x) && std::isnan(x0)));

  std::string b =
      "VERSION 0.7\nFIELDS label x y z rgba\nSIZE 4 4 4 4 4\nTYPE U F F F U\nCOUNT 1 1 1 1 1\n"
      "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
  for (int i = 0; i < 3; ++i) {
    const float v[5] = {0.0f, 1.0f + i, 2.0f, 3.0f, 0.0f};
    b.append(reinterpret_cast<const char*>(v), sizeof v);
  }
  b += "FIELDS x y z\nDATA ascii\n" + std::string(300, 'z');
  const auto cb = loadCloud(test::writeFile(dir(), "trailing_text.pcd", b));
  ASSERT_EQ(cb.size(), 3u);
  EXPECT_EQ(cb[2].x, 3.0f);
  EXPECT_EQ(cb[2].z, 3.0f);
}
