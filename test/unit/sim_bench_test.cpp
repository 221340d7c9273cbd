// Benchmark harness and haf_sim CLI: determinism, the cmd protocol, failed rounds recorded,
// exit codes and one-line messages on bad input.
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/sim/benchmark.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/haf_method.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

using namespace haf_grasp;
using namespace haf_grasp::sim;

namespace {

GripperParameters generic() {
  return loadGripper(std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml");
}

/// Drops timing fields, which are the only non-deterministic part of the results.
nlohmann::json withoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string k = it.key();
      if (k.size() > 3 && (k.substr(k.size() - 3) == "_ms" || k.substr(k.size() - 2) == "_s")) {
        it = j.erase(it);
      } else {
        *it = withoutTimes(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) e = withoutTimes(e);
  }
  return j;
}

struct CliRun {
  int status = 0;
  std::string output;
};

CliRun run(const std::string& args) {
  const test::CommandResult r = test::runCommandMerged(std::string(HAF_SIM_BIN) + " " + args);
  return {r.code, r.out};
}

std::string tempDir(const std::string& name) {
  const std::string dir = std::string(::testing::TempDir()) + "/" + name;
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kTetra =
    "solid t\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 0.05 0 0\n vertex 0 0.05 0\n "
    "endloop\nendfacet\n"
    "facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 0.05 0 0\n vertex 0 0 0.05\n "
    "endloop\nendfacet\n"
    "facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 0 0.05 0\n vertex 0 0 0.05\n "
    "endloop\nendfacet\n"
    "facet normal 0 0 1\n outer loop\n vertex 0.05 0 0\n vertex 0 0.05 0\n vertex 0 0 0.05\n "
    "endloop\nendfacet\nendsolid t\n";

/// A test method: records the clouds it is shown, and either proposes nothing or a grasp in
/// the air above the table centre (which always comes out empty).
class RecordingMethod : public GraspMethod {
 public:
  explicit RecordingMethod(bool propose_air) : propose_air_(propose_air) {}
  std::string name() const override { return propose_air_ ? "air" : "watcher"; }
  Proposal propose(const View& view, Rng&) const override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      views_.push_back(view);
    }
    Proposal p;
    if (propose_air_) {
      Grasp g;
      g.center = Eigen::Vector3d(0.25, 0.25, 0.5);
      g.opening_width = 0.08;
      p.grasps.push_back(g);
    }
    return p;
  }
  std::vector<View> views() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return views_;
  }

 private:
  bool propose_air_;
  mutable std::mutex mutex_;
  mutable std::vector<View> views_;
};

BenchmarkParameters singleObjectRounds(int rounds, std::uint64_t seed) {
  BenchmarkParameters p;
  p.scene.type = SceneType::kSingle;
  p.rounds = rounds;
  p.seed = seed;
  return p;
}

/// A test method: a grasp in the air first (always empty), then the highest-point grasp.
class AirFirstMethod : public GraspMethod {
 public:
  std::string name() const override { return "air-first"; }
  Proposal propose(const View& view, Rng& rng) const override {
    Proposal p = highest_.propose(view, rng);
    Grasp air;
    air.center = Eigen::Vector3d(0.25, 0.25, 0.5);
    air.opening_width = 0.08;
    p.grasps.insert(p.grasps.begin(), air);
    return p;
  }

 private:
  HighestTopGrasp highest_{0.08};
};

}  // namespace

// The clear_table task's rule in the benchmark: after the air grasp fails, the next attempt
// takes the method's second grasp; with the rule off (radius 0) the air grasp is repeated.
TEST(SimBench, FailedGraspsAreTriedLastAsInTheClearTableTask) {
  BenchmarkParameters p = singleObjectRounds(3, 1);
  const ObjectSet set = ObjectSet::fromSpec("procedural:box");
  const auto method = std::make_shared<AirFirstMethod>();
  const BenchmarkResult on = runBenchmark(set, {method}, GraspJudge(generic()), DepthSensor(), p);
  for (const RoundRecord& r : on.rounds) {
    ASSERT_EQ(r.attempts.size(), 2u) << r.stop_reason;  // air, then cleared or 2 failures
    EXPECT_EQ(r.attempts[0].rank, 0);
    EXPECT_EQ(r.attempts[0].judged.outcome, GraspOutcome::kEmpty);
    EXPECT_EQ(r.attempts[1].rank, 1);
    EXPECT_LT(r.attempts[1].grasp.center.z(), 0.3);  // on the box, not the air grasp again
  }
  EXPECT_GE(on.summaries[0].successes, 1);  // seed 1: a box narrow enough is lifted
  const nlohmann::json j = nlohmann::json::parse(benchmarkJson(on, p, "g"));
  EXPECT_EQ(j["rounds"][0]["grasps"][1]["rank"], 1);
  EXPECT_DOUBLE_EQ(j["parameters"]["failed_grasp_radius"].get<double>(), 0.02);
  p.failed_grasps.radius = 0.0;
  const BenchmarkResult off = runBenchmark(set, {method}, GraspJudge(generic()), DepthSensor(), p);
  for (const RoundRecord& r : off.rounds) {
    ASSERT_EQ(r.attempts.size(), 2u);
    for (const AttemptRecord& a : r.attempts) {
      EXPECT_EQ(a.rank, 0);
      EXPECT_EQ(a.judged.outcome, GraspOutcome::kEmpty);
    }
  }
  EXPECT_EQ(off.summaries[0].successes, 0);
}

TEST(SimBench, DefaultProtocolIsTheSideViewBenchmark) {
  const BenchmarkParameters p;
  EXPECT_EQ(p.views, 1);
  EXPECT_EQ(p.camera, CameraSetup::kSideView);
  EXPECT_EQ(p.max_consecutive_failures, 2);
  // GIGA's side view: radius 0.6 m around (0, 0, 0.05), 60 deg from the vertical, on -y.
  const Eigen::Isometry3d c0 = cameraPose(CameraSetup::kSideView, 0);
  EXPECT_TRUE(
      c0.translation().isApprox(Eigen::Vector3d(0, -0.6 * std::sin(kPi / 3), 0.05 + 0.3), 1e-12))
      << c0.translation().transpose();
  const Eigen::Vector3d forward = c0.linear().col(2);
  EXPECT_TRUE(
      forward.isApprox((Eigen::Vector3d(0, 0, 0.05) - c0.translation()).normalized(), 1e-12));
  EXPECT_GT((c0.linear().col(1)).dot(Eigen::Vector3d(0, 0, -1)),
            0.0);  // image down = world down-ish
  const Eigen::Isometry3d c1 = cameraPose(CameraSetup::kSideView, 1);
  EXPECT_TRUE(c1.translation().isApprox(Eigen::Vector3d(0, 0.6 * std::sin(kPi / 3), 0.35), 1e-12));
  EXPECT_TRUE(cameraPose(CameraSetup::kRobotHead, 1).isApprox(defaultCameraPose(1)));
  EXPECT_EQ(cameraSetupFromString("side"), CameraSetup::kSideView);
  EXPECT_THROW(cameraSetupFromString("top"), SimError);
}

TEST(SimBench, TwoViewsShowTheFarSide) {
  // A sphere alone: its lower far half (as seen from the -y camera) is visible only to view 1.
  BenchmarkParameters p = singleObjectRounds(1, 8);
  const ObjectSet set = ObjectSet::fromSpec("procedural:sphere");
  const Scene scene = generateScene(set, p.scene, roundSeed(p.seed, 0));
  const Eigen::Vector3d c = scene.objects[0].pose.translation();
  const double r = scene.objects[0].model->halfExtents().x();
  DepthNoiseParameters noise;
  noise.enabled = false;
  const DepthSensor sensor({}, noise);
  auto farSidePoints = [&](int views) {
    p.views = views;
    auto method = std::make_shared<RecordingMethod>(false);
    const BenchmarkResult res = runBenchmark(set, {method}, GraspJudge(generic()), sensor, p);
    EXPECT_EQ(res.rounds[0].stop_reason, "no_grasp");
    const auto seen = method->views();
    EXPECT_EQ(seen.size(), 1u);
    if (seen.empty()) return -1;
    EXPECT_EQ(seen[0].height, 480 * views);
    EXPECT_EQ(seen[0].cloud.size(), static_cast<std::size_t>(640 * 480 * views));
    EXPECT_TRUE(seen[0].world_T_camera.isApprox(cameraPose(CameraSetup::kSideView, 0)));
    int far = 0, table_error = 0;
    for (const auto& w : observedPoints(seen[0], -1.0)) {
      if ((w - c).norm() < r + 0.003 && w.y() > c.y() + 0.5 * r && w.z() < c.z() + 0.2 * r) ++far;
      if ((w - c).norm() > r + 0.02 && std::abs(w.z()) > 0.002)
        ++table_error;  // table points land at z = 0
    }
    EXPECT_EQ(table_error, 0);
    return far;
  };
  EXPECT_EQ(farSidePoints(1), 0);
  EXPECT_GT(farSidePoints(2), 50);
  p.views = 3;
  EXPECT_THROW(runBenchmark(set, {std::make_shared<RecordingMethod>(false)}, GraspJudge(generic()),
                            sensor, p),
               SimError);
}

TEST(SimBench, StopRuleAndCounts) {
  BenchmarkParameters p;
  p.scene.type = SceneType::kPile;
  p.scene.num_objects = 3;
  p.rounds = 2;
  p.seed = 2;
  const ObjectSet set = ObjectSet::fromSpec("procedural:box");
  for (int stop : {2, 3}) {
    p.max_consecutive_failures = stop;
    const BenchmarkResult r = runBenchmark(set, {std::make_shared<RecordingMethod>(true)},
                                           GraspJudge(generic()), DepthSensor(), p);
    for (const auto& round : r.rounds) {
      EXPECT_EQ(round.stop_reason, "consecutive_failures");
      EXPECT_EQ(static_cast<int>(round.attempts.size()), stop);
    }
    const MethodSummary& s = r.summaries[0];
    EXPECT_EQ(s.attempts, 2 * stop);
    EXPECT_EQ(s.empties, 2 * stop);
    EXPECT_EQ(s.successes, 0);
    EXPECT_DOUBLE_EQ(s.gsr, 0.0);
    EXPECT_DOUBLE_EQ(s.dr, 0.0);
  }
}

TEST(SimBench, GsrDrAndFailureCountsInResultsJson) {
  BenchmarkParameters p;
  p.scene.type = SceneType::kPile;
  p.scene.num_objects = 3;
  p.rounds = 3;
  p.seed = 6;
  p.views = 2;
  const BenchmarkResult r = runBenchmark(ObjectSet::fromSpec("procedural:box,cylinder,sphere"),
                                         {std::make_shared<HighestTopGrasp>(0.08)},
                                         GraspJudge(generic()), DepthSensor(), p);
  const nlohmann::json j = nlohmann::json::parse(benchmarkJson(r, p, "g"));
  EXPECT_EQ(j["parameters"]["views"], 2);
  EXPECT_EQ(j["parameters"]["camera"], "side");
  EXPECT_EQ(j["parameters"]["camera_poses"].size(), 2u);
  EXPECT_EQ(j["parameters"]["max_consecutive_failures"], 2);
  int attempts = 0, successes = 0, placed = 0, removed = 0, collisions = 0, empties = 0, slips = 0;
  for (const auto& round : j["rounds"]) {
    placed += round["objects_placed"].get<int>();
    removed += round["objects_removed"].get<int>();
    // The placed objects by scene id: 3 procedural kinds, each named "<kind>_<seed>".
    ASSERT_EQ(round["objects"].size(), 3u);
    for (const auto& name : round["objects"]) {
      const std::string n = name;
      EXPECT_TRUE(n.rfind("box_", 0) == 0 || n.rfind("cylinder_", 0) == 0 ||
                  n.rfind("sphere_", 0) == 0)
          << n;
    }
    std::set<int> on_table{0, 1, 2};
    for (const auto& g : round["grasps"]) {
      for (const auto& id : g["held_ids"])
        EXPECT_LT(id.get<std::size_t>(), round["objects"].size());  // names every held object
      // The poses of the objects on the table when the attempt began: every one not yet
      // lifted (a pile object may also have fallen off the table), each a unit quaternion.
      std::set<int> posed;
      for (const auto& o : g["objects"]) {
        posed.insert(o["id"].get<int>());
        ASSERT_EQ(o["position"].size(), 3u);
        double q2 = 0.0;
        for (const auto& q : o["orientation_wxyz"]) q2 += q.get<double>() * q.get<double>();
        EXPECT_NEAR(q2, 1.0, 1e-9);
      }
      for (int id : posed) EXPECT_TRUE(on_table.count(id)) << id;
      for (const auto& id : g["held_ids"]) {
        EXPECT_TRUE(posed.count(id.get<int>())) << "lifted object " << id << " had no pose";
        on_table.erase(id.get<int>());
      }
      ++attempts;
      const std::string res = g["result"];
      successes += res == "success";
      collisions += res == "approach_collision";
      empties += res == "empty";
      slips += res == "slipped";
    }
  }
  const auto& m = j["methods"][0];
  ASSERT_GT(attempts, 0);
  EXPECT_EQ(m["attempts"], attempts);
  EXPECT_EQ(m["successes"], successes);
  EXPECT_DOUBLE_EQ(m["gsr"].get<double>(), static_cast<double>(successes) / attempts);
  EXPECT_DOUBLE_EQ(m["dr"].get<double>(), static_cast<double>(removed) / placed);
  EXPECT_EQ(m["failures"]["approach_collision"], collisions);
  EXPECT_EQ(m["failures"]["empty"], empties);
  EXPECT_EQ(m["failures"]["slipped"], slips);
  EXPECT_EQ(successes + collisions + empties + slips, attempts);
}

TEST(SimBench, SameSeedSameResults) {
  BenchmarkParameters p;
  p.scene.type = SceneType::kPile;
  p.scene.num_objects = 3;
  p.rounds = 2;
  p.seed = 4;
  p.threads = 2;
  const ObjectSet set = ObjectSet::fromSpec("procedural:box,cylinder");
  const std::vector<std::shared_ptr<const GraspMethod>> methods = {
      std::make_shared<HighestTopGrasp>(0.08), std::make_shared<RandomTopGrasp>(0.08)};
  const GraspJudge judge(generic());
  const DepthSensor sensor;
  const BenchmarkResult a = runBenchmark(set, methods, judge, sensor, p);
  p.threads = 1;  // the schedule must not change the outcome
  const BenchmarkResult b = runBenchmark(set, methods, judge, sensor, p);
  const auto ja = withoutTimes(nlohmann::json::parse(benchmarkJson(a, p, "g")));
  const auto jb = withoutTimes(nlohmann::json::parse(benchmarkJson(b, p, "g")));
  EXPECT_EQ(ja["rounds"], jb["rounds"]);
  EXPECT_EQ(ja["methods"], jb["methods"]);
  ASSERT_EQ(a.rounds.size(), 4u);
  for (const auto& r : a.rounds) {
    EXPECT_GE(r.objects_placed, 2) << r.method;
    EXPECT_FALSE(r.stop_reason.empty());
    EXPECT_GE(static_cast<int>(r.attempts.size()), 1);
  }
  // The same scene seeds for both methods.
  EXPECT_EQ(a.rounds[0].scene_seed, a.rounds[2].scene_seed);
}

TEST(SimBench, HighestClearsASingleSmallBox) {
  BenchmarkParameters p;
  p.scene.type = SceneType::kSingle;
  p.rounds = 3;
  p.seed = 1;
  // Boxes of 3-12 cm: those under the 8 cm opening in some horizontal direction are graspable.
  const BenchmarkResult r =
      runBenchmark(ObjectSet::fromSpec("procedural:box"), {std::make_shared<HighestTopGrasp>(0.08)},
                   GraspJudge(generic()), DepthSensor(), p);
  const MethodSummary& m = r.summaries[0];
  std::cout << "[ measured ] highest on procedural:box, 3 rounds, seed 1: " << m.successes << " of "
            << m.attempts << " attempts, " << m.removed << " of " << m.placed << " removed, "
            << m.approach_collisions << " approach collisions, " << m.empties << " empty, "
            << m.slips << " slips\n";
  // The outcome of seed 1 (deterministic; measured with this test): of the three boxes, one is
  // narrow enough and is lifted; every other attempt closes on nothing.
  EXPECT_EQ(3, m.placed);
  EXPECT_EQ(1, m.removed);
  EXPECT_EQ(5, m.attempts);
  EXPECT_EQ(1, m.successes);
  EXPECT_EQ(4, m.empties);
  EXPECT_EQ(0, m.approach_collisions);
  EXPECT_EQ(0, m.slips);
  EXPECT_DOUBLE_EQ(static_cast<double>(m.successes) / m.attempts, m.gsr);
  EXPECT_DOUBLE_EQ(static_cast<double>(m.removed) / m.placed, m.dr);
}

TEST(SimBench, BothDetectorProfilesAreMethods) {
  const std::string model = std::string(HAF_SOURCE_DIR) + "/data/model";
  EXPECT_EQ(HafMethod(model, "haf-top", "top").name(), "haf-top");
  EXPECT_EQ(HafMethod(model, "haf-full", "full").name(), "haf-full");
  EXPECT_THROW(HafMethod(model, "x", "sideways"), std::invalid_argument);
  const std::string out = tempDir("bench_profiles");
  const CliRun r =
      run("bench --scene single --objects procedural:box --objects-per-scene 1 "
          "--rounds 1 --seed 3 --method haf --method haf-top --method haf-full "
          "--out " +
          out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out + "/results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<std::string> names;
  for (const auto& m : j.at("methods")) names.push_back(m.at("method"));
  EXPECT_EQ(names, (std::vector<std::string>{"haf", "haf-top", "haf-full"}));
  // haf is haf-top under its old name: the same grasps, the same results.
  const auto& s = j.at("methods");
  EXPECT_EQ(s[0].at("attempts"), s[1].at("attempts"));
  EXPECT_EQ(s[0].at("successes"), s[1].at("successes"));
  EXPECT_THROW(HafMethod(model, "x", "top", -0.01), std::invalid_argument);
  // The CLI's default protocol demotes failed grasps within 2 cm (a real number, not an integer).
  EXPECT_DOUBLE_EQ(j.at("parameters").at("failed_grasp_radius").get<double>(), 0.02);
}

// The detector's openings are fractions of the judged gripper's (eq. 7): the generic 8 cm hand
// opens to 8, 4 or 2.67 cm, never to fractions of the detector's 10 cm default.
TEST(SimBench, FullProfileOpeningsAreFractionsOfTheJudgedGripper) {
  const std::string out = tempDir("bench_full_openings");
  const CliRun r =
      run("bench --scene pile --objects procedural --objects-per-scene 4 --rounds 2 --seed 5 "
          "--method haf-full --out " +
          out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out + "/results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  int grasps = 0;
  for (const auto& round : j.at("rounds"))
    for (const auto& g : round.at("grasps")) {
      ++grasps;
      const double w = g.at("opening_width");
      EXPECT_TRUE(std::abs(w - 0.08) < 1e-9 || std::abs(w - 0.04) < 1e-9 ||
                  std::abs(w - 0.08 / 3) < 1e-9)
          << w;
    }
  EXPECT_GT(grasps, 0);
}

// --held-out-every 4 keeps every 4th mesh by name (d, h of a..h), --training-objects 4 the
// others; the two exclude each other.
TEST(SimCli, TrainingObjectsAreTheMeshesHeldOutEveryLeaves) {
  tempDir("bench_split");
  const std::string meshes = tempDir("bench_split/meshes");
  std::string masses = "name\tmass_kg\n";
  for (const char* n : {"a", "b", "c", "d", "e", "f", "g", "h"}) {
    writeText(meshes + "/" + n + ".stl", kTetra);
    masses += std::string(n) + "\t0.05\n";
  }
  writeText(meshes + "/masses.tsv", masses);
  auto names = [&](const std::string& split) {
    const std::string out = tempDir("bench_split/out");
    const CliRun r = run("bench --scene pile --objects " + meshes + " --objects-per-scene 8 " +
                         "--rounds 1 --seed 3 --method highest " + split + " --out " + out);
    EXPECT_EQ(r.status, 0) << r.output;
    std::set<std::string> seen;
    std::ifstream in(out + "/results.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& round : j["rounds"])
      for (const auto& n : round["objects"]) seen.insert(n.get<std::string>());
    return seen;
  };
  // A pile draws its 8 objects from the set (repeats allowed): the names seen are a subset.
  auto subset = [](const std::set<std::string>& seen, const std::set<std::string>& of) {
    return !seen.empty() && std::includes(of.begin(), of.end(), seen.begin(), seen.end());
  };
  const std::set<std::string> held = names("--held-out-every 4");
  const std::set<std::string> train = names("--training-objects 4");
  EXPECT_TRUE(subset(held, {"d", "h"})) << held.size();
  EXPECT_TRUE(subset(train, {"a", "b", "c", "e", "f", "g"})) << train.size();
  EXPECT_GE(train.size(), 3u);
  const CliRun both = run("bench --scene single --objects " + meshes +
                          " --rounds 1 --method highest --held-out-every 4 --training-objects 4" +
                          " --out " + tempDir("bench_split/both"));
  EXPECT_EQ(both.status, 2) << both.output;
  EXPECT_NE(both.output.find("exclude each other"), std::string::npos) << both.output;
  const CliRun one =
      run("bench --scene single --objects " + meshes +
          " --rounds 1 --method highest --training-objects 1 --out " + tempDir("bench_split/one"));
  EXPECT_EQ(one.status, 2) << one.output;
  EXPECT_NE(one.output.find("--training-objects must be >= 2"), std::string::npos) << one.output;
}

TEST(SimCli, HeldOutEveryKeepsEveryKthMesh) {
  const std::string out = tempDir("bench_held_out");
  CliRun r =
      run("bench --scene single --objects procedural --rounds 1 --held-out-every 4 "
          "--method highest --out " +
          out);
  EXPECT_EQ(r.status, 2) << r.output;  // needs a mesh folder
  EXPECT_NE(r.output.find("mesh folder"), std::string::npos) << r.output;
}

TEST(SimBench, CommandProtocolAndDetectorFailures) {
  const std::string dir = tempDir("sim_bench_cmd");
  // A test detector (a shell script, not a real one): it checks that it was given a PCD and a
  // camera pose file, then prints one top grasp in haf_detect's JSON at the table centre.
  const std::string script = dir + "/detector.sh";
  writeText(script,
            "#!/bin/sh\n"
            "head -c 11 \"$1\" | grep -q '# .PCD v0.7' || exit 3\n"
            "grep -q world_T_camera \"$2\" || exit 4\n"
            "echo '{\"frame\": \"world\", \"grasps\": [{\"score\": 1, \"center\": [0, 0, 0.5], "
            "\"approach\": [0, 0, -1],"
            " \"closing\": [1, 0, 0], \"opening_width\": 0.08}]}'\n");
  ::chmod(script.c_str(), 0755);
  BenchmarkParameters p;
  p.scene.type = SceneType::kSingle;
  p.rounds = 2;
  p.work_dir = dir;
  const std::vector<std::shared_ptr<const GraspMethod>> methods = {
      std::make_shared<CommandMethod>(script, 0.08),
      std::make_shared<CommandMethod>("false", 0.08)};
  const BenchmarkResult r = runBenchmark(ObjectSet::fromSpec("procedural:sphere"), methods,
                                         GraspJudge(generic()), DepthSensor(), p);
  ASSERT_EQ(r.rounds.size(), 4u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_FALSE(r.rounds[i].attempts.empty()) << r.rounds[i].error;
    EXPECT_EQ(r.rounds[i].attempts[0].grasp.center, Eigen::Vector3d(0, 0, 0.5));
    EXPECT_EQ(r.rounds[i].stop_reason,
              "consecutive_failures");  // that grasp is in the air above the object
  }
  for (int i = 2; i < 4; ++i) {
    EXPECT_EQ(r.rounds[i].stop_reason, "detector_error");  // recorded, not dropped
    EXPECT_NE(r.rounds[i].error.find("status 1"), std::string::npos) << r.rounds[i].error;
  }
  EXPECT_EQ(r.summaries[1].rounds, 2);
}

TEST(SimBench, CameraFrameGraspsAreTransformed) {
  Eigen::Isometry3d world_T_camera = lookAt(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero());
  const auto grasps = parseDetectorJson(
      "{\"grasps\": [{\"center\": [0, 0, 0.9], \"approach\": [0, 0, 1], \"closing\": [1, 0, 0]}]}",
      world_T_camera, 0.07);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_TRUE(grasps[0].center.isApprox(Eigen::Vector3d(0, 0, 0.1), 1e-12));
  EXPECT_TRUE(grasps[0].approach.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_DOUBLE_EQ(grasps[0].opening_width, 0.07);
  EXPECT_THROW(parseDetectorJson("{\"grasps\": [{\"center\": [0, 0]}]}", world_T_camera, 0.07),
               SimError);
}

TEST(SimCli, BadInputGivesDistinctExitCodesAndOneLine) {
  const std::string dir = tempDir("sim_cli_bad");
  const std::string meshes = tempDir("sim_cli_bad/meshes");
  writeText(meshes + "/flat.obj", "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nf 1 2 3\n");
  writeText(meshes + "/masses.tsv", "name\tmass_kg\nflat\t0.1\n");
  CliRun r = run("scene --type pile --objects " + meshes + " --out " + dir + "/s.json");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kBadMesh)) << r.output;
  EXPECT_NE(r.output.find("flat.obj"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

  const std::string nomass = tempDir("sim_cli_bad/nomass");
  writeText(nomass + "/tetra.stl", kTetra);
  writeText(nomass + "/masses.tsv", "name\tmass_kg\nother\t0.1\n");
  r = run("scene --type pile --objects " + nomass + " --out " + dir + "/s.json");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kMissingMass)) << r.output;
  EXPECT_NE(r.output.find("'tetra'"), std::string::npos) << r.output;

  r = run("scene --type pile --objects procedural --n 0 --out " + dir + "/s.json");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kNoObjects)) << r.output;

  r = run("scene --type packed --objects procedural:flat --n 60 --out " + dir + "/s.json");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kUnsettleable)) << r.output;

  r = run("scene --type heap --objects procedural --out " + dir + "/s.json");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kBadInput)) << r.output;
  EXPECT_NE(r.output.find("unknown scene type 'heap'"), std::string::npos) << r.output;

  r = run("judge --scene " + dir + "/absent.json --grasp {}");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kIo)) << r.output;
  EXPECT_NE(r.output.find("absent.json"), std::string::npos) << r.output;

  r = run("bench --scene pile");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

  r = run("bench --scene pile --objects procedural --method highest --views 3 --out " + dir + "/b");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--views must be 1 or 2"), std::string::npos) << r.output;

  r = run("bench --scene pile --objects procedural --method highest --failed-radius -1 --out " +
          dir + "/b");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--failed-radius must be >= 0 m"), std::string::npos) << r.output;

  r = run("bench --scene pile --objects procedural --method highest --camera top --out " + dir +
          "/b");
  EXPECT_EQ(r.status, static_cast<int>(SimErrorCode::kBadInput)) << r.output;
  EXPECT_NE(r.output.find("unknown camera setup 'top'"), std::string::npos) << r.output;
}

TEST(SimCli, SceneRenderJudgeRoundTrip) {
  const std::string dir = tempDir("sim_cli_ok");
  CliRun r = run("scene --type single --objects procedural:box --seed 3 --out " + dir + "/s.json");
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("render --scene " + dir + "/s.json --out " + dir + "/views --views 2 --seed 1");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f :
       {"/views/view0.pcd", "/views/view1.pcd", "/views/view0_camera.json", "/views/scene.json"}) {
    struct stat st;
    EXPECT_EQ(::stat((dir + f).c_str(), &st), 0) << f;
  }
  r = run("judge --scene " + dir +
          "/s.json --grasp '{\"center\": [0.3, 0.3, 0.05], \"approach\": [0, 0, -1], \"closing\": "
          "[1, 0, 0]}'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["result"], "empty");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
