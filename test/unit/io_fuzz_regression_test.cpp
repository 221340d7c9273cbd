// Regression tests for bad input that was accepted (issue 16) and for what the fuzz harnesses
// found (doc/fuzzing.md): PCD data and types, the camera pose file, huge clouds. Every input is
// written here by hand or by our own code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "test_util.hpp"

using namespace haf_grasp;

namespace {

std::string dir() {
  static const std::string d = test::scratchDir("haf_io_fuzz_regression_test");
  return d;
}

std::string write(const std::string& name, const std::string& bytes) {
  return test::writeFile(dir(), name, bytes);
}

test::CommandResult detect(const std::string& args) {
  return test::runCommand(std::string(HAF_DETECT_BIN) + " " + args, dir());
}

// The message of the CloudReadError that loadCloud throws (empty, and a test failure, if it
// loads), with its code.
std::string refusal(const std::string& path,
                    CloudReadError::Code expected = CloudReadError::Code::kCorrupt) {
  try {
    const auto c = loadCloud(path);
    ADD_FAILURE() << path << " was accepted (" << c.size() << " points)";
  } catch (const CloudReadError& e) {
    EXPECT_EQ(static_cast<int>(e.code()), static_cast<int>(expected)) << e.what();
    return e.what();
  }
  return "";
}

// A 2-point header whose x field has the given TYPE and SIZE.
std::string header(const std::string& x_type, int x_size, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE " + std::to_string(x_size) + " 4 4\nTYPE " + x_type +
         " F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA " + data + "\n";
}

template <class T>
std::string bytes(T v) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  return s;
}

// A model folder of two HAF features with the given model.svm; returns its path.
std::string modelFolder(const std::string& name, const std::string& model_svm) {
  const std::string d = dir() + "/" + name;
  std::filesystem::create_directories(d);
  test::writeFile(
      d, "features.txt",
      "haf_grasp_features 1\nwindow 14\nhaf 1 0 0 13 13 -1 4 4 9 9\nhaf 1 0 0 6 13 -1 7 0 13 13\n");
  test::writeFile(d, "range.txt", "x\n-1 1\n1 -1 2.5\n2 -3 1\n");
  test::writeFile(d, "model.svm", model_svm);
  return d;
}

}  // namespace

TEST(IoFuzzRegression, AsciiWordsAreNotPoints) {
  const std::string path = write("words.pcd", header("F", 4, "ascii") + "1 2 3\nfoo bar baz\n");
  EXPECT_EQ(refusal(path), path + ": point 2: 'foo' is not a number (field 'x')");
  // A float in an integer field, an integer out of its field's range, a hex float.
  EXPECT_NE(refusal(write("frac.pcd", header("I", 2, "ascii") + "1 2 3\n1.5 2 3\n"))
                .find("'1.5' is not a integer"),
            std::string::npos);
  EXPECT_NE(refusal(write("range.pcd", header("U", 1, "ascii") + "1 2 3\n256 2 3\n")).find("'256'"),
            std::string::npos);
  EXPECT_NE(
      refusal(write("hex.pcd", header("F", 4, "ascii") + "0x1p3 2 3\n1 2 3\n")).find("'0x1p3'"),
      std::string::npos);
  // Still fine: nan, inf, exponents, signs.
  const auto c =
      loadCloud(write("ok.pcd", header("F", 4, "ascii") + "nan -inf 1e-2\n+2.5 -3 4E1\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(std::isnan(c[0].x));
  EXPECT_FLOAT_EQ(c[0].z, 0.01f);
  EXPECT_FLOAT_EQ(c[1].x, 2.5f);
  EXPECT_FLOAT_EQ(c[1].z, 40.0f);
}

TEST(IoFuzzRegression, IntegerAndDoubleFieldsAreConverted) {
  // ASCII: I 2 and U 1 x values are read as their value, not as 0.
  const auto a = loadCloud(write("i2.pcd", header("I", 2, "ascii") + "-300 2 3\n7 5 6\n"));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_FLOAT_EQ(a[0].x, -300.0f);
  EXPECT_FLOAT_EQ(a[1].x, 7.0f);
  EXPECT_FLOAT_EQ(a[1].y, 5.0f);
  const auto u = loadCloud(write("u1.pcd", header("U", 1, "ascii") + "255 2 3\n0 5 6\n"));
  EXPECT_FLOAT_EQ(u[0].x, 255.0f);
  // Binary: the same in little-endian bytes, and F 8 (double).
  const std::string yz = bytes(2.0f) + bytes(3.0f);
  const auto b =
      loadCloud(write("i2.bin.pcd", header("I", 2, "binary") + bytes<std::int16_t>(-300) + yz +
                                        bytes<std::int16_t>(12) + yz));
  ASSERT_EQ(b.size(), 2u);
  EXPECT_FLOAT_EQ(b[0].x, -300.0f);
  EXPECT_FLOAT_EQ(b[1].x, 12.0f);
  EXPECT_FLOAT_EQ(b[1].z, 3.0f);
  const auto ub =
      loadCloud(write("u1.bin.pcd", header("U", 1, "binary") + bytes<std::uint8_t>(200) + yz +
                                        bytes<std::uint8_t>(1) + yz));
  EXPECT_FLOAT_EQ(ub[0].x, 200.0f);
  EXPECT_FLOAT_EQ(ub[1].x, 1.0f);
  const auto d = loadCloud(
      write("f8.bin.pcd", header("F", 8, "binary") + bytes(0.25) + yz + bytes(-1.5) + yz));
  EXPECT_FLOAT_EQ(d[0].x, 0.25f);
  EXPECT_FLOAT_EQ(d[1].x, -1.5f);
}

TEST(IoFuzzRegression, XyzNeedCountOneAndValidSizes) {
  const std::string count = write("count.pcd",
                                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 2 1 "
                                  "1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 1 2 3\n");
  EXPECT_EQ(refusal(count), count + ": field 'x' has COUNT 2; x, y and z need COUNT 1");
  const std::string f2 = write("f2.pcd", header("F", 2, "ascii") + "1 2 3\n1 2 3\n");
  EXPECT_EQ(refusal(f2), f2 + ": field 'x': TYPE F with SIZE 2");
}

TEST(IoFuzzRegression, HugeCloudIsRefusedFromItsHeader) {
  // 5 000 000 declared points: refused before any data is read (the file holds none).
  const std::string path = write("huge.pcd",
                                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 "
                                 "1\nWIDTH 5000000\nHEIGHT 1\nPOINTS 5000000\nDATA binary\n");
  EXPECT_EQ(refusal(path, CloudReadError::Code::kTooLarge),
            path + ": 5000000 points, more than the limit of 4000000");
  const std::string wide = write("overflow.pcd",
                                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 "
                                 "1\nWIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n");
  EXPECT_EQ(refusal(wide), wide + ": WIDTH * HEIGHT overflows");
}

TEST(IoFuzzRegression, CameraPoseDirectoryOrGarbageIsAPoseError) {
  const std::string d = dir() + "/pose_dir";
  std::filesystem::create_directories(d);
  auto message = [](const std::string& path) -> std::string {
    try {
      loadCameraPose(path);
    } catch (const CameraPoseError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " was accepted";
    return "";
  };
  EXPECT_EQ(message(d), d + ": camera pose file is not a regular file");
  EXPECT_EQ(message(d + "/none.json"), d + "/none.json: no such camera pose file");
  const std::string shear =
      write("shear.json", R"({"world_T_camera": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]})");
  EXPECT_EQ(message(shear), shear + ": world_T_camera is not a rigid transform");
  const std::string ok =
      write("ok.json", R"({"world_T_camera": [1,0,0,0.5, 0,1,0,0, 0,0,1,2, 0,0,0,1]})");
  EXPECT_DOUBLE_EQ(loadCameraPose(ok).translation().z(), 2.0);
}

TEST(IoFuzzRegression, HafDetectExitCodes) {
  const std::string cloud =
      write("cli_words.pcd", header("F", 4, "ascii") + "0 0 0\nfoo bar baz\n");
  const auto words = detect(cloud);
  EXPECT_EQ(words.code, 4) << words.err;
  EXPECT_EQ(words.out, "");
  EXPECT_EQ(words.err, "haf_detect: " + cloud + ": point 2: 'foo' is not a number (field 'x')\n");
  const std::string good = std::string(HAF_SOURCE_DIR) + "/data/demo/synthetic_scene.pcd";
  std::filesystem::create_directories(dir() + "/pose_dir");
  const auto pose = detect(good + " " + dir() + "/pose_dir");
  EXPECT_EQ(pose.code, 10) << pose.err;
  EXPECT_EQ(pose.err,
            "haf_detect: " + dir() + "/pose_dir: camera pose file is not a regular file\n");
  const auto huge = detect(write("cli_huge.pcd",
                                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 "
                                 "1\nWIDTH 5000000\nHEIGHT 1\nDATA binary\n"));
  EXPECT_EQ(huge.code, 4) << huge.err;
}

TEST(IoFuzzRegression, WideCloudsStayBounded) {
  // A 100 m x 100 m floor with a small box scene in its middle: the automatic search area is
  // capped (max_auto_search_size), an explicit one is refused beyond kMaxSearchSize.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (float x = -50.0f; x <= 50.0f; x += 0.5f)
    for (float y = -50.0f; y <= 50.0f; y += 0.5f) cloud.push_back({x, y, 0.0f});
  for (float x = -0.15f; x <= 0.15f; x += 0.005f)
    for (float y = -0.15f; y <= 0.15f; y += 0.005f)
      cloud.push_back({x, y, std::abs(x) <= 0.02f && std::abs(y) <= 0.06f ? 0.06f : 0.0f});
  const std::string path = dir() + "/wide.pcd";
  saveCloud(path, cloud);
  // Just over the limit (were the check missing, 11 m would still fit in memory: ~250 MB).
  const auto refused = detect(path + " --search-size 11 11");
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_EQ(refused.err.substr(0, refused.err.find('\n')),
            "haf_detect: search_size must be <= 10 m per side");
  const auto automatic = detect(path + " --top 1");
  EXPECT_EQ(automatic.code, 0) << automatic.err;
}

TEST(IoFuzzRegression, CarriageReturnHeaderLineIsRefusedNotACrash) {
  // Found by the pcd harness: PCL's reader dereferences null on a header line that is only
  // "\r" (a SEGV in pcl::PCDReader::read).
  const std::string path =
      write("cr_line.pcd",
            "\r\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n" +
                bytes(1.0f) + bytes(2.0f) + bytes(3.0f));
  EXPECT_EQ(refusal(path), path + ": blank header line with a carriage return");
  // CRLF line ends are still fine.
  const auto c =
      loadCloud(write("crlf.pcd",
                      "VERSION 0.7\r\nFIELDS x y z\r\nSIZE 4 4 4\r\nTYPE F F F\r\nCOUNT 1 1 1\r\n"
                      "WIDTH 1\r\nHEIGHT 1\r\nPOINTS 1\r\nDATA ascii\r\n1 2 3\r\n"));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FLOAT_EQ(c[0].z, 3.0f);
}

TEST(IoFuzzRegression, ModelWithoutPositiveClassIsRefusedWithoutLeaking) {
  // Found by the model harness: libsvm loads a model labelled "2 -1", SvmClassifier's
  // constructor then throws and (its destructor not running) leaked the svm_model; under
  // ASan (make test-sanitize) LeakSanitizer checks this test.
  const std::string d =
      modelFolder("model_no_plus_one",
                  "svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 2\ntotal_sv 2\nrho 0.1\n"
                  "label 2 -1\nnr_sv 1 1\nSV\n1 1:0.5 2:-0.25\n-1 1:-0.5 2:0.75\n");
  try {
    GraspDetector::fromModelDir(d, DetectorParameters::top());
    FAIL() << "a model without a +1 class was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no class labelled +1"), std::string::npos) << e.what();
  }
}

TEST(IoFuzzRegression, NegativeRangeFileIndexIsRefusedWithoutUndefinedBehaviour) {
  // Found by the model harness (UBSan): a feature index of -3 was cast to std::size_t.
  const std::string path = write("negative_index_range.txt", "x\n-1 1\n-3 -1 2.5\n");
  try {
    RangeScaler::load(path);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("feature index -3 out of order (expected 1)"),
              std::string::npos)
        << e.what();
  }
}

TEST(IoFuzzRegression, SupportVectorIndexPastTheFeaturesIsRefused) {
  // Found by the model harness: a support-vector index that libsvm read differently from the
  // file check (libsvm reads "0x2" as 0 with strtol, the check as 2 with strtod) reached the
  // support-vector matrix at column -1. The model is now read by one parser only.
  struct Case {
    const char* sv;
    const char* expect;
  };
  for (const Case& c :
       {Case{"1 0x1:0.5 2:-0.25\n", "line 10: support vector 1: index '0x1' is not an integer"},
        Case{"1 1:0.5 3:-0.25\n", "uses feature 3 but the feature file has only 2"},
        Case{"1 1:0.5 9999999:1\n", "uses feature 9999999"}}) {
    const std::string d = modelFolder(
        "model_sv_index", std::string("svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 2\n"
                                      "total_sv 2\nrho 0.1\nlabel 1 -1\nnr_sv 1 1\nSV\n") +
                              c.sv + "-1 1:-0.5 2:0.75\n");
    try {
      GraspDetector::fromModelDir(d, DetectorParameters::top());
      ADD_FAILURE() << "accepted: " << c.sv;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

TEST(IoFuzzRegression, ModelFilesNeverReachLibsvmsLoader) {
  // Found by the model harness with a fresh corpus (CI): libsvm's svm_load_model called strtod
  // on a null pointer for a support-vector line starting with NUL bytes (a SEGV), and leaked its
  // probA array on "probA 2 2". The model file is now read by readSvmModelFile alone.
  const std::string header =
      "svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 2\ntotal_sv 2\nrho 0.1\n"
      "label 1 -1\n";
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : {
           Case{header + "nr_sv 1 1\nSV\n1 1:0.5 2:-0.25\n" + std::string("\0\0\0\0", 4) +
                    "-1 1:-0.5 2:0.75\n",
                "model.svm: line 11: NUL byte (not a text file?)"},
           Case{header + "probA 2 2\nnr_sv 1 1\nSV\n1 1:0.5\n-1 2:0.75\n",
                "model.svm: line 8: 'probA' takes 1 value(s), found 2"},
       }) {
    const std::string d = modelFolder("model_libsvm_loader", c.text);
    try {
      GraspDetector::fromModelDir(d, DetectorParameters::top());
      ADD_FAILURE() << "accepted: " << c.expect;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  // probA and probB with one value each (svm-train -b 1) are read and ignored.
  const std::string d = modelFolder(
      "model_prob", header + "probA -1.5\nprobB 0.1\nnr_sv 1 1\nSV\n1 1:0.5\n-1 2:0.75\n");
  EXPECT_NO_THROW(GraspDetector::fromModelDir(d, DetectorParameters::top()));
}

TEST(IoFuzzRegression, HugeNumbersAndRepeatedKeysInTheModelHeaderAreRefused) {
  // Found by the model harness (UBSan): "nr_class 2.7e77" was cast to int. Under
  // make test-sanitize a cast of an out-of-range double aborts this test.
  struct Case {
    std::string header, sv, expect;
  };
  const std::string sv_ok = "1 1:0.5 2:-0.25\n-1 1:-0.5 2:0.75\n";
  for (const Case& c :
       {Case{"nr_class 2.7e77\ntotal_sv 2\n", sv_ok, "nr_class must be 2, not '2.7e77'"},
        Case{"nr_class 2\ntotal_sv 1e300\n", sv_ok, "'1e300' is not an integer"},
        Case{"nr_class 2\ntotal_sv 2\n", "1 1e300:0.5\n-1 1:-0.5 2:0.75\n",
             "index '1e300' is not an integer"},
        // Found by the model harness (LeakSanitizer): libsvm leaked the
        // first 'rho' array.
        Case{"nr_class 2\ntotal_sv 2\nrho 0.5\n", sv_ok, "'rho' appears twice in the header"}}) {
    const std::string d = modelFolder("model_huge_numbers",
                                      "svm_type c_svc\nkernel_type rbf\ngamma 0.5\n" + c.header +
                                          "rho 0.1\nlabel 1 -1\nnr_sv 1 1\nSV\n" + c.sv);
    try {
      GraspDetector::fromModelDir(d, DetectorParameters::top());
      ADD_FAILURE() << "accepted: " << c.header;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}
