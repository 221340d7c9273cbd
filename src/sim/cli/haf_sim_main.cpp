// haf_sim: scenes, rendering, grasp judging and the clutter-removal benchmark from the shell.
// Exit codes: 0 ok, 1 unexpected error, 2 usage, 3..9 haf_grasp::sim::SimErrorCode.
#include "haf_grasp/sim/benchmark.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/haf_method.hpp"
#include "haf_grasp/sim/oracle.hpp"

#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

using namespace haf_grasp;
using namespace haf_grasp::sim;

namespace {

const char* kUsage =
    "usage:\n"
    "  haf_sim scene  --type single|pile|packed|basket|stacked --objects DIR|procedural[:kind,...] "
    "[--n N] [--seed S] --out SCENE.json\n"
    "  haf_sim render --scene SCENE.json --out DIR [--seed S] [--views 1|2] [--no-noise]\n"
    "  haf_sim judge  --scene SCENE.json [--gripper YAML] (--grasp JSON | --grasps FILE [--camera "
    "POSE.json] [--index I])\n"
    "  haf_sim bench  --scene TYPE --objects DIR|procedural --objects-per-scene N --rounds R "
    "--seed S\n"
    "                 --method haf|haf-top|haf-full|random|highest|cmd:\"COMMAND\" [--method ...] "
    "[--model DIR (default data/model)]\n"
    "                 [--held-out-every K (mesh folders: only every K-th object by name, the "
    "training pipeline's test objects for K = 4)]\n"
    "                 [--training-objects K (the other objects: the pipeline's training "
    "objects, to tune on)]\n"
    "                 [--center-shift M (haf methods' grasp centring, m, default 0.02; 0 = off)] "
    "[--center-drop M (default 0.005)]\n"
    "                 [--min-reach M (haf methods: the open fingers must reach this far below "
    "the grasp centre, m, default 0.03; 0 = off)]\n"
    "                 [--no-sensor-origin (haf methods: empty finger zones count as free, not "
    "only zones the camera sees)] [--min-seen M (default 0.015)]\n"
    "                 [--max-cross-slope S (haf methods: steepest grasped surface across the "
    "closing line, rise/run, default 1; 0 = off)]\n"
    "                 [--max-moment V (haf methods: largest volume moment about the closing "
    "line, m^4, default 2.5e-5; 0 = off)] [--balance-radius R (m, default 0.16)] "
    "[--balance-half-width W (default 0.06)]\n"
    "                 [--max-tilt-fraction F (haf methods: farthest the grasped surface's "
    "centroid may lie from the grasp along the closing axis, as a fraction of the opening, "
    "default 0.5; 0 = off)]\n"
    "                 [--search-score-offset V (haf-full: added to tilted and narrowed grasps' "
    "scores for the ranking, default -20; 0 = one ranking of the raw scores)]\n"
    "                 [--gripper YAML (default config/grippers/generic_8cm.yaml)]\n"
    "                 [--views 1|2 (default 1)] [--camera side|head (default side)] "
    "[--max-failures N (default 2)]\n"
    "                 [--failed-radius R (m, default 0.02: grasps near a failed one go last; 0 = "
    "off)]\n"
    "                 [--threads T] [--keep-views] --out DIR\n"
    "  haf_sim oracle --objects DIR|procedural[:kind,...] [--poses K (default 3)] [--gripper "
    "YAML|NAME] [--seed S]\n"
    "                 [--force-scale F (default 1)] [--per-kind N (default 3)] [--threads T] "
    "[--out FILE.json]\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::map<std::string, std::string> values;
  std::vector<std::string> methods;
  std::map<std::string, bool> flags;

  bool has(const std::string& k) const { return values.count(k) > 0; }
  std::string get(const std::string& k) const {
    const auto it = values.find(k);
    if (it == values.end()) throw UsageError("missing --" + k);
    return it->second;
  }
  std::string get(const std::string& k, const std::string& fallback) const {
    return has(k) ? values.at(k) : fallback;
  }
  long number(const std::string& k, long fallback) const {
    if (!has(k)) return fallback;
    char* end = nullptr;
    const long v = std::strtol(values.at(k).c_str(), &end, 10);
    if (end == values.at(k).c_str() || *end)
      throw UsageError("--" + k + " must be an integer, got '" + values.at(k) + "'");
    return v;
  }
  double real(const std::string& k, double fallback) const {
    if (!has(k)) return fallback;
    char* end = nullptr;
    const double v = std::strtod(values.at(k).c_str(), &end);
    if (end == values.at(k).c_str() || *end || !std::isfinite(v))
      throw UsageError("--" + k + " must be a number, got '" + values.at(k) + "'");
    return v;
  }
};

Args parse(int argc, char** argv, int first) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string k = argv[i];
    if (k.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + k + "'");
    k = k.substr(2);
    if (k == "no-noise" || k == "keep-views" || k == "no-sensor-origin") {
      a.flags[k] = true;
      continue;
    }
    if (i + 1 >= argc) throw UsageError("--" + k + " needs a value");
    const std::string v = argv[++i];
    if (k == "method")
      a.methods.push_back(v);
    else
      a.values[k] = v;
  }
  return a;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError(SimErrorCode::kIo, "cannot read '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SimError(SimErrorCode::kIo, "cannot write '" + path + "'");
  out << text;
}

void makeDir(const std::string& dir) {
  std::string partial;
  std::stringstream ss(dir);
  std::string item;
  if (!dir.empty() && dir[0] == '/') partial = "/";
  while (std::getline(ss, item, '/')) {
    if (item.empty()) continue;
    partial += item + "/";
    ::mkdir(partial.c_str(), 0755);
  }
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw SimError(SimErrorCode::kIo, "cannot create folder '" + dir + "'");
}

std::string defaultGripper() {
  return std::string(HAF_SOURCE_DIR) + "/config/grippers/generic_8cm.yaml";
}

/// --gripper takes a YAML path or the name of a file in config/grippers (pr2, generic_8cm, ...).
std::string gripperPath(const std::string& value) {
  const bool is_path = value.find('/') != std::string::npos ||
                       (value.size() > 5 && value.substr(value.size() - 5) == ".yaml");
  if (is_path) return value;
  const std::string path = std::string(HAF_SOURCE_DIR) + "/config/grippers/" + value + ".yaml";
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw SimError(
        SimErrorCode::kBadInput,
        "unknown gripper '" + value +
            "' (a YAML path, or a name in config/grippers: generic_8cm, pr2, hand_prosthesis)");
  return path;
}

int cmdScene(const Args& a) {
  SceneParameters p;
  p.type = sceneTypeFromString(a.get("type"));
  p.num_objects = static_cast<int>(a.number("n", 5));
  const Scene scene = generateScene(ObjectSet::fromSpec(a.get("objects")), p,
                                    static_cast<std::uint64_t>(a.number("seed", 0)));
  writeText(a.get("out"), sceneToJson(scene) + "\n");
  std::cout << "scene " << toString(scene.type) << " with " << scene.objects.size()
            << " objects -> " << a.get("out") << "\n";
  return 0;
}

int cmdRender(const Args& a) {
  const Scene scene = sceneFromJson(readText(a.get("scene")));
  const std::string out = a.get("out");
  makeDir(out);
  DepthNoiseParameters noise;
  noise.enabled = !a.flags.count("no-noise");
  const DepthSensor sensor({}, noise);
  const int views = static_cast<int>(a.number("views", 1));
  if (views < 1 || views > 2) throw UsageError("--views must be 1 or 2");
  const auto seed = static_cast<std::uint64_t>(a.number("seed", 0));
  for (int v = 0; v < views; ++v) {
    const Eigen::Isometry3d pose = defaultCameraPose(v);
    const DepthImage img = sensor.render(scene, pose, seed * 2 + v);
    const std::string stem = out + "/view" + std::to_string(v);
    writePcd(stem + ".pcd", sensor.toCloud(img), img.width, img.height);
    writeText(stem + "_camera.json", cameraPoseJson(pose, sensor.intrinsics()) + "\n");
    std::cout << stem << ".pcd " << stem << "_camera.json\n";
  }
  writeText(out + "/scene.json", sceneToJson(scene) + "\n");
  return 0;
}

int cmdJudge(const Args& a) {
  const Scene scene = sceneFromJson(readText(a.get("scene")));
  const GraspJudge judge(
      loadGripper(a.has("gripper") ? gripperPath(a.get("gripper")) : defaultGripper()));
  std::vector<Grasp> grasps;
  if (a.has("grasp")) {
    grasps = parseDetectorJson("{\"frame\": \"world\", \"grasps\": [" + a.get("grasp") + "]}",
                               Eigen::Isometry3d::Identity(), judge.gripper().max_opening);
  } else {
    const Eigen::Isometry3d T = a.has("camera") ? cameraPoseFromJson(readText(a.get("camera")))
                                                : Eigen::Isometry3d::Identity();
    grasps = parseDetectorJson(readText(a.get("grasps")), T, judge.gripper().max_opening);
  }
  const long index = a.number("index", 0);
  if (index < 0 || index >= static_cast<long>(grasps.size()))
    throw SimError(SimErrorCode::kBadInput, "grasp index " + std::to_string(index) +
                                                " out of range (" + std::to_string(grasps.size()) +
                                                " grasps)");
  const JudgeResult r = judge.judge(scene, grasps[index]);
  nlohmann::json j = {{"result", toString(r.outcome)}, {"held_ids", r.held_ids},
                      {"touched_ids", r.touched_ids},  {"collision_with", r.collision_with},
                      {"insertion", r.insertion},      {"final_opening", r.final_opening},
                      {"sim_steps", r.sim_steps},      {"gripper", judge.gripper().name}};
  std::cout << j.dump() << "\n";
  return 0;
}

// Every k-th object of a mesh folder (sorted by name, the (k-1)-th, (2k-1)-th, ...): the
// training pipeline's held-out test objects (training::splitObjects) for k = mesh_test_every;
// with @p training, the others (the pipeline's training objects).
ObjectSet heldOut(ObjectSet all, int every_kth, bool training, const std::string& flag) {
  if (every_kth == 0) return all;
  if (every_kth < 2) throw UsageError(flag + " must be >= 2");
  if (all.models.empty()) throw UsageError(flag + " needs a mesh folder as --objects");
  std::sort(all.models.begin(), all.models.end(),
            [](const auto& x, const auto& y) { return x->name < y->name; });
  ObjectSet out;
  const auto k = static_cast<std::size_t>(every_kth);
  for (std::size_t i = 0; i < all.models.size(); ++i)
    if (((i + 1) % k == 0) != training) out.models.push_back(all.models[i]);
  return out;
}

int cmdBench(const Args& a) {
  BenchmarkParameters p;
  p.scene.type = sceneTypeFromString(a.get("scene"));
  p.scene.num_objects = static_cast<int>(a.number("objects-per-scene", 5));
  p.rounds = static_cast<int>(a.number("rounds", 10));
  p.seed = static_cast<std::uint64_t>(a.number("seed", 0));
  p.threads = static_cast<int>(a.number("threads", 2));
  p.keep_views = a.flags.count("keep-views") > 0;
  p.views = static_cast<int>(a.number("views", 1));
  p.camera = cameraSetupFromString(a.get("camera", "side"));
  p.max_consecutive_failures = static_cast<int>(a.number("max-failures", 2));
  if (p.rounds <= 0) throw UsageError("--rounds must be positive");
  if (p.views != 1 && p.views != 2) throw UsageError("--views must be 1 or 2");
  if (p.max_consecutive_failures <= 0) throw UsageError("--max-failures must be positive");
  p.failed_grasps.radius = a.real("failed-radius", p.failed_grasps.radius);
  if (!(p.failed_grasps.radius >= 0.0)) throw UsageError("--failed-radius must be >= 0 m");
  if (p.scene.num_objects <= 0)
    throw SimError(SimErrorCode::kNoObjects, "--objects-per-scene must be positive (zero objects)");
  const std::string out = a.get("out");
  makeDir(out);
  p.work_dir = out + "/views";
  const std::string gripper_path =
      a.has("gripper") ? gripperPath(a.get("gripper")) : defaultGripper();
  const GraspJudge judge(loadGripper(gripper_path));
  if (a.has("held-out-every") && a.has("training-objects"))
    throw UsageError("--held-out-every and --training-objects exclude each other");
  const bool training = a.has("training-objects");
  const std::string split_flag = training ? "--training-objects" : "--held-out-every";
  const ObjectSet objects =
      heldOut(ObjectSet::fromSpec(a.get("objects")),
              static_cast<int>(a.number(split_flag.substr(2), 0)), training, split_flag);
  if (a.methods.empty()) throw UsageError("missing --method");
  CenteringParameters centering;  // the detector's grasp centring, for the haf methods
  centering.max_shift = a.real("center-shift", centering.max_shift);
  centering.drop = a.real("center-drop", centering.drop);
  centering.min_reach = a.real("min-reach", centering.min_reach);
  if (!(centering.min_reach >= 0.0)) throw UsageError("--min-reach must be >= 0 m");
  centering.max_cross_slope = a.real("max-cross-slope", centering.max_cross_slope);
  if (!(centering.max_cross_slope >= 0.0)) throw UsageError("--max-cross-slope must be >= 0");
  centering.min_seen = a.real("min-seen", centering.min_seen);
  if (!(centering.min_seen >= 0.0)) throw UsageError("--min-seen must be >= 0 m");
  if (!(centering.max_shift >= 0.0)) throw UsageError("--center-shift must be >= 0 m");
  if (!(centering.drop > 0.0)) throw UsageError("--center-drop must be > 0 m");
  BalanceParameters balance;  // the detector's balance check, for the haf methods
  balance.max_moment = a.real("max-moment", balance.max_moment);
  if (!(balance.max_moment >= 0.0)) throw UsageError("--max-moment must be >= 0 m^4");
  balance.radius = a.real("balance-radius", balance.radius);
  if (!(balance.radius > 0.0 && balance.radius <= 1.0))
    throw UsageError("--balance-radius must be in (0, 1] m");
  balance.half_width = a.real("balance-half-width", balance.half_width);
  if (!(balance.half_width >= 0.0)) throw UsageError("--balance-half-width must be >= 0 m");
  balance.max_tilt_fraction = a.real("max-tilt-fraction", balance.max_tilt_fraction);
  if (!(balance.max_tilt_fraction >= 0.0)) throw UsageError("--max-tilt-fraction must be >= 0");
  std::optional<double> search_offset;  // haf methods: the detector's default unless given
  if (a.has("search-score-offset")) search_offset = a.real("search-score-offset", 0.0);
  std::vector<std::shared_ptr<const GraspMethod>> methods;
  bool files = false;
  for (const auto& m : a.methods) {
    if (m == "random") {
      methods.push_back(std::make_shared<RandomTopGrasp>(judge.gripper().max_opening));
    } else if (m == "highest") {
      methods.push_back(std::make_shared<HighestTopGrasp>(judge.gripper().max_opening));
    } else if (m.rfind("cmd:", 0) == 0 && m.size() > 4) {
      methods.push_back(std::make_shared<CommandMethod>(m.substr(4), judge.gripper().max_opening));
      files = true;
    } else if (m == "haf" || m == "haf-top" || m == "haf-full") {
      // haf: the `top` profile under its old name; haf-top / haf-full: the detector profiles.
      try {
        methods.push_back(std::make_shared<HafMethod>(
            a.get("model", std::string(HAF_SOURCE_DIR) + "/data/model"), m,
            m == "haf-full" ? "full" : "top", judge.gripper().max_opening, centering,
            a.flags.count("no-sensor-origin") == 0, balance, search_offset));
      } catch (const std::exception& e) {
        throw SimError(SimErrorCode::kDetector,
                       std::string("cannot load the HAF model: ") + e.what());
      }
    } else {
      throw UsageError("unknown method '" + m +
                       "' (haf, haf-top, haf-full, random, highest, cmd:\"COMMAND\")");
    }
  }
  if (files) makeDir(p.work_dir);
  const DepthSensor sensor;
  const BenchmarkResult result = runBenchmark(objects, methods, judge, sensor, p);
  writeBenchmarkReport(result, p, sensor, judge.gripper().name, out);
  for (const auto& s : result.summaries)
    std::cout << s.method << ": GSR " << s.successes << "/" << s.attempts << " = " << s.gsr
              << ", DR " << s.removed << "/" << s.placed << " = " << s.dr << ", failed rounds "
              << s.failed_rounds << ", mean round " << s.mean_round_ms / 1000.0
              << " s, median judged attempt " << s.median_judge_ms / 1000.0 << " s\n";
  std::cout << "wall time " << result.wall_ms / 1000.0 << " s -> " << out << "/results.json, "
            << out << "/report.md\n";
  return 0;
}

int cmdOracle(const Args& a) {
  OracleParameters p;
  p.poses = static_cast<int>(a.number("poses", 3));
  p.seed = static_cast<std::uint64_t>(a.number("seed", 0));
  p.threads = static_cast<int>(a.number("threads", 2));
  p.force_scale = a.real("force-scale", 1.0);
  p.procedural_per_kind = static_cast<int>(a.number("per-kind", 3));
  if (p.poses <= 0)
    throw UsageError("--poses must be a positive integer (got " + a.get("poses") + ")");
  if (!(p.force_scale > 0))
    throw UsageError("--force-scale must be positive (got " + a.get("force-scale") + ")");
  if (p.procedural_per_kind <= 0) throw UsageError("--per-kind must be a positive integer");
  if (p.threads <= 0) throw UsageError("--threads must be a positive integer");
  const GripperParameters gripper =
      loadGripper(a.has("gripper") ? gripperPath(a.get("gripper")) : defaultGripper());
  const auto objects = oracleObjects(a.get("objects"), p.procedural_per_kind, p.seed);
  const OracleReport report = runOracle(objects, gripper, p);
  std::cout << oracleSummaryText(report);
  if (a.has("out")) {
    writeText(a.get("out"), oracleJson(report) + "\n");
    std::cout << "-> " << a.get("out") << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    const Args args = parse(argc, argv, 2);
    if (command == "scene") return cmdScene(args);
    if (command == "render") return cmdRender(args);
    if (command == "judge") return cmdJudge(args);
    if (command == "bench") return cmdBench(args);
    if (command == "oracle") return cmdOracle(args);
    throw UsageError("unknown command '" + command + "'");
  } catch (const UsageError& e) {
    std::cerr << "haf_sim: " << e.what() << " (haf_sim --help for usage)\n";
    return 2;
  } catch (const SimError& e) {
    std::cerr << "haf_sim: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "haf_sim: unexpected error: " << e.what() << "\n";
    return 1;
  }
}
