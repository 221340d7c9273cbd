// Runs the haf_detect executable: exit codes, one-line errors and the JSON it prints.
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace {

using CliRun = haf_grasp::test::CommandResult;

std::string dir() {
  static const std::string d = haf_grasp::test::scratchDir("haf_cli_test");
  return d;
}

CliRun run(const std::string& args) {
  return haf_grasp::test::runCommand(std::string(HAF_DETECT_BIN) + " " + args, dir());
}

std::string write(const std::string& name, const std::string& text) {
  return haf_grasp::test::writeFile(dir(), name, text);
}

std::string pcd(const std::vector<std::array<float, 3>>& pts) {
  std::string s = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
                  std::to_string(pts.size()) + "\nHEIGHT 1\nPOINTS " + std::to_string(pts.size()) +
                  "\nDATA ascii\n";
  for (const auto& p : pts)
    s += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  return s;
}

// A 4 cm x 12 cm x 6 cm box on a table.
std::string boxCloud() {
  std::vector<std::array<float, 3>> pts;
  for (float x = -0.15f; x <= 0.15f; x += 0.005f)
    for (float y = -0.15f; y <= 0.15f; y += 0.005f) {
      const bool on_box = std::abs(x) <= 0.02f && std::abs(y) <= 0.06f;
      pts.push_back({x, y, on_box ? 0.06f : 0.0f});
    }
  return write("box.pcd", pcd(pts));
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST(HafDetectCli, PrintsJsonGraspsForAGoodCloud) {
  const CliRun r = run(boxCloud() + " --top 3 --png " + dir() + "/out.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["grasps"].empty());
  EXPECT_LE(j["grasps"].size(), 3u);
  const auto& g = j["grasps"][0];
  for (const char* key : {"score", "center", "finger_points", "approach", "closing", "roll", "tilt",
                          "width_fraction", "opening_width"})
    EXPECT_TRUE(g.contains(key)) << key;
  EXPECT_NEAR(g["center"][2].template get<double>(), 0.06, 0.01);
  // On the box, closing horizontally (the roll itself is covered by grasp_detector_test).
  EXPECT_LE(std::abs(g["center"][0].template get<double>()), 0.025);
  EXPECT_LE(std::abs(g["center"][1].template get<double>()), 0.065);
  EXPECT_NEAR(g["closing"][2].template get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(g["approach"][2].template get<double>(), -1.0, 1e-9);
  EXPECT_TRUE(j["timing_ms"].contains("total"));
  EXPECT_GT(std::filesystem::file_size(dir() + "/out.png"), 1000u);
}

// The simulator's protocol: camera-frame cloud plus its camera pose file; grasps come back in
// the camera frame and map to the box in the world.
TEST(HafDetectCli, CameraPoseFileGivesTheTableFrame) {
  const Eigen::Vector3d x(1, 0, 0), z = Eigen::Vector3d(0, 0.7071067811865476, -0.7071067811865476);
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r << x, y, z;
  const Eigen::Vector3d t(0.02, -0.5, 0.55);
  std::vector<std::array<float, 3>> pts;
  for (float px = -0.15f; px <= 0.15f; px += 0.005f)
    for (float py = -0.15f; py <= 0.15f; py += 0.005f) {
      const bool on_box = std::abs(px) <= 0.02f && std::abs(py) <= 0.06f;
      const Eigen::Vector3d c = r.transpose() * (Eigen::Vector3d(px, py, on_box ? 0.06 : 0.0) - t);
      pts.push_back(
          {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
    }
  nlohmann::json pose;
  pose["world_T_camera"] = {r(0, 0), r(0, 1), r(0, 2), t.x(), r(1, 0), r(1, 1), r(1, 2), t.y(),
                            r(2, 0), r(2, 1), r(2, 2), t.z(), 0,       0,       0,       1};
  const std::string cloud = write("camera.pcd", pcd(pts));
  const CliRun r1 = run(cloud + " " + write("pose.json", pose.dump()));
  ASSERT_EQ(r1.code, 0) << r1.err;
  const auto g = nlohmann::json::parse(r1.out)["grasps"][0];
  const Eigen::Vector3d c(g["center"][0].get<double>(), g["center"][1].get<double>(),
                          g["center"][2].get<double>());
  const Eigen::Vector3d a(g["approach"][0].get<double>(), g["approach"][1].get<double>(),
                          g["approach"][2].get<double>());
  const Eigen::Vector3d w = r * c + t;
  EXPECT_NEAR(w.z(), 0.06, 0.01);
  EXPECT_LE(std::abs(w.x()), 0.025);
  EXPECT_LE(std::abs(w.y()), 0.065);
  EXPECT_NEAR((r * a).z(), -1.0, 1e-6);
  EXPECT_EQ(run(cloud + " " + write("bad_pose.json", "{\"world_T_camera\": [1, 2, 3]}")).code, 10);
  EXPECT_EQ(run(cloud + " " + dir() + "/no_pose.json").code, 10);
  EXPECT_EQ(run(cloud + " " + write("p2.json", pose.dump()) + " --fit-table").code, 2);
}

TEST(HafDetectCli, BadInputGivesOneLineAndDistinctExitCode) {
  struct Case {
    std::string args;
    int code;
  };
  const std::string box = boxCloud();
  const std::vector<Case> cases = {
      {dir() + "/missing.pcd", 3},
      {write("garbage.pcd", "\x01\x02\x03 garbage\n"), 4},
      {write("trunc.pcd",
             [] {
               const std::string t = pcd({{0, 0, 0}, {1, 1, 1}});
               return t.substr(0, t.size() - 12);
             }()),
       4},
      {write("empty.pcd", pcd({})), 5},
      {write("nan.pcd", pcd({{NAN, NAN, NAN}, {NAN, NAN, NAN}})), 5},
      {box + " --search-center 5 5 0 --search-size 0.1 0.1", 6},
      {box + " --model " + dir(), 7},
      {write("flat.pcd", pcd({{0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}})), 8},
      {box + " --top 0", 2},
      {box + " --profile sideways", 2},
      {box + " --max-time 0", 2},
      {box + " --search-size -1 2", 2},
      {box + " --center-shift -0.01", 2},
      {box + " --center-drop 0", 2},
      {box + " --center-shift x", 2},
      {box + " --min-reach -0.01", 2},
      {box + " --min-reach", 2},
      {box + " --max-moment -1e-5", 2},
      {box + " --max-moment nan", 2},
      {box + " --max-moment", 2},
      {box + " --max-tilt-fraction -0.01", 2},
      {box + " --max-tilt-fraction inf", 2},
      {box + " --max-tilt-fraction", 2},
      {box + " --search-score-offset nan", 2},
      {box + " --search-score-offset", 2},
      {box + " --sensor-origin 0 0", 2},
      {box + " --sensor-origin 0 0 x", 2},
      {box + " --sensor-origin 0 0 inf", 2},
      {box + " --sensor-origin 0 0 1 --no-sensor-origin", 2},
      {box + " --bogus", 2},
      {"", 2},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    ASSERT_FALSE(r.err.empty()) << c.args;
    EXPECT_EQ(r.err.rfind("haf_detect: ", 0), 0u) << r.err;
    if (c.code != 2) {
      EXPECT_EQ(lines(r.err), 1) << r.err;  // usage errors add the usage text
    }
    if (c.code != 8) {
      EXPECT_TRUE(r.out.empty()) << r.out;  // no invented result
    }
  }
}
