// Runs the haf_detect executable: exit codes, one-line errors and the JSON it prints.
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string dir() {
  static const std::string d = haf_grasp::test::scratchDir("haf_cli_test");
  return d;
}

CliRun run(const std::string& args) {
  const std::string err_file = dir() + "/stderr.txt";
  const std::string cmd = std::string(HAF_DETECT_BIN) + " " + args + " 2>" + err_file + " </dev/null";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::getline(in, r.err, '\0');
  return r;
}

std::string write(const std::string& name, const std::string& text) {
  return haf_grasp::test::writeFile(dir(), name, text);
}

std::string pcd(const std::vector<std::array<float, 3>>& pts) {
  std::string s = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
                  std::to_string(pts.size()) + "\nHEIGHT 1\nPOINTS " + std::to_string(pts.size()) +
                  "\nDATA ascii\n";
  for (const auto& p : pts) s += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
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

TEST(HafDetectCli, BadInputGivesOneLineAndDistinctExitCode) {
  struct Case {
    std::string args;
    int code;
  };
  const std::string box = boxCloud();
  const std::vector<Case> cases = {
      {dir() + "/missing.pcd", 3},
      {write("garbage.pcd", "\x01\x02\x03 garbage\n"), 4},
      {write("trunc.pcd", [] { const std::string t = pcd({{0, 0, 0}, {1, 1, 1}}); return t.substr(0, t.size() - 12); }()), 4},
      {write("empty.pcd", pcd({})), 5},
      {write("nan.pcd", pcd({{NAN, NAN, NAN}, {NAN, NAN, NAN}})), 5},
      {box + " --search-center 5 5 0 --search-size 0.1 0.1", 6},
      {box + " --model " + dir(), 7},
      {write("flat.pcd", pcd({{0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}})), 8},
      {box + " --top 0", 2},
      {box + " --profile sideways", 2},
      {box + " --max-time 0", 2},
      {box + " --search-size -1 2", 2},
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
