#include "haf_grasp/sim/benchmark.hpp"

#include "haf_grasp/sim/parallel.hpp"

#include "haf_grasp/io/rgb_image.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/world_task.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <thread>

namespace haf_grasp {
namespace sim {

namespace {

// Report pictures: I/O failures become SimError(kIo) like every other output of the harness.
void writePngOrThrow(const RgbImage& img, const std::string& path) {
  try {
    img.writePng(path);
  } catch (const std::runtime_error& e) {
    throw SimError(SimErrorCode::kIo, e.what());
  }
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  Rng r(a * 0x9E3779B97F4A7C15ull + b);
  return r.next();
}

std::string safeName(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out.substr(0, 40);
}

/// The benchmark's names of the task's stop reasons (results.json keeps its historic names).
std::string benchmarkStopName(StopReason reason) {
  switch (reason) {
    case StopReason::kEmpty:
      return "cleared";
    case StopReason::kAttemptLimit:
      return "max_attempts";
    case StopReason::kFailureLimit:
      return "consecutive_failures";
    default:
      return toString(reason);
  }
}

/// A round's scene, generated once and shared by every method.
struct RoundScene {
  Scene scene;
  std::string error;  ///< non-empty: the scene could not be generated
  double generate_ms = 0.0;
};

RoundScene makeRoundScene(const ObjectSet& objects, const BenchmarkParameters& params, int round) {
  const auto t = std::chrono::steady_clock::now();
  RoundScene out;
  try {
    out.scene = generateScene(objects, params.scene, roundSeed(params.seed, round));
  } catch (const SimError& e) {
    out.error = e.what();
  }
  out.generate_ms = msSince(t);
  return out;
}

// The first grasp of the method's list in the clear_table task's order: not near a failed one
// first (radius 0: the first grasp).
std::size_t demotedFailures(const std::vector<Grasp>& grasps, const FailedGrasps& failed) {
  if (failed.size() == 0) return 0;
  std::vector<Eigen::Vector3d> centers, closings;
  for (const Grasp& g : grasps) {
    centers.push_back(g.center);
    closings.push_back(g.closing);
  }
  return failed.order(centers, closings).front();
}

RoundRecord runRound(const RoundScene& start, const GraspMethod& method, const GraspJudge& judge,
                     const DepthSensor& sensor, const BenchmarkParameters& params, int round,
                     int worker) {
  const auto t_round = std::chrono::steady_clock::now();
  RoundRecord rec;
  rec.method = method.name();
  rec.round = round;
  rec.scene_seed = roundSeed(params.seed, round);
  rec.generate_ms = start.generate_ms;
  if (!start.error.empty()) {
    rec.stop_reason = "scene_error";
    rec.error = start.error;
    rec.total_ms = rec.generate_ms;
    return rec;
  }
  Scene scene = start.scene;
  rec.objects_placed = static_cast<int>(scene.objects.size());
  for (const SceneObject& o : scene.objects) {
    if (o.id >= static_cast<int>(rec.objects.size())) rec.objects.resize(o.id + 1);
    rec.objects[o.id] = o.model->name;
  }
  rec.camera = cameraPose(params.camera, 0);
  const Eigen::Isometry3d cam0_T_cam1 = rec.camera.inverse() * cameraPose(params.camera, 1);
  View view;
  view.world_T_camera = rec.camera;
  view.width = sensor.intrinsics().width;
  view.height = sensor.intrinsics().height * params.views;
  view.views = params.views;
  view.search_half =
      params.scene.type == SceneType::kBasket ? params.scene.workspace_half + 0.01 : 0.3;
  TaskLimits limits;
  limits.max_attempts = std::max(1, 2 * rec.objects_placed + params.extra_attempts);
  limits.max_consecutive_failures = params.max_consecutive_failures;
  TaskLoop loop(limits);                      // the stop rules of the clear_table task
  FailedGrasps failed(params.failed_grasps);  // and its demotion of failed grasps
  for (int attempt = 0;; ++attempt) {
    if (const auto stop = loop.beforeAttempt(static_cast<int>(scene.objects.size()), false)) {
      rec.stop_reason = benchmarkStopName(*stop);
      break;
    }
    AttemptRecord a;
    a.index = attempt;
    for (const SceneObject& o : scene.objects) a.object_poses.emplace_back(o.id, o.pose);
    auto t = std::chrono::steady_clock::now();
    const DepthImage image = sensor.render(scene, rec.camera, mix(rec.scene_seed, 1000 + attempt));
    view.cloud = sensor.toCloud(image);
    if (params.views == 2)
      appendView(view.cloud,
                 sensor.toCloud(sensor.render(scene, rec.camera * cam0_T_cam1,
                                              mix(rec.scene_seed, 3000 + attempt))),
                 cam0_T_cam1);
    if (method.needsFiles()) {
      const std::string stem = params.work_dir + "/view_w" + std::to_string(worker) + "_" +
                               safeName(method.name()) + "_r" + std::to_string(round) + "_a" +
                               std::to_string(attempt);
      view.pcd_path = stem + ".pcd";
      view.pose_path = stem + "_camera.json";
      writePcd(view.pcd_path, view.cloud, view.width, view.height);
      std::ofstream(view.pose_path) << cameraPoseJson(rec.camera, sensor.intrinsics());
    }
    a.render_ms = msSince(t);
    if (attempt == 0 && round < params.scene_images) rec.first_view = image;
    t = std::chrono::steady_clock::now();
    Rng rng(mix(rec.scene_seed, 5000 + attempt));
    const Proposal proposal = method.propose(view, rng);
    a.detect_ms = msSince(t);
    if (method.needsFiles() && !params.keep_views) {
      std::remove(view.pcd_path.c_str());
      std::remove(view.pose_path.c_str());
    }
    if (!proposal.error.empty()) {
      rec.stop_reason = "detector_error";
      rec.error = proposal.error;
      break;
    }
    if (proposal.grasps.empty()) {
      rec.stop_reason = "no_grasp";
      break;
    }
    a.grasps_proposed = static_cast<int>(proposal.grasps.size());
    a.rank = static_cast<int>(demotedFailures(proposal.grasps, failed));
    a.grasp = proposal.grasps[static_cast<std::size_t>(a.rank)];
    t = std::chrono::steady_clock::now();
    Scene after;  // pushed stays pushed: the next attempt sees the scene as physics left it
    try {
      a.judged = judge.judge(scene, a.grasp, &after);
    } catch (const SimError& e) {
      const bool resettle = e.code() == SimErrorCode::kUnsettleable;
      rec.stop_reason = resettle ? "resettle_error" : "detector_error";
      rec.error = resettle ? std::string(e.what()) : std::string("invalid grasp: ") + e.what();
      break;
    }
    a.judge_ms = msSince(t);
    rec.attempts.push_back(a);
    scene = std::move(after);  // held objects removed, the others settled where they were pushed
    const int held = static_cast<int>(a.judged.held_ids.size());
    rec.objects_removed += held;
    if (held > 0)
      failed.clear();  // the scene has changed
    else
      failed.remember(a.grasp.center, a.grasp.closing);
    if (const auto stop = loop.afterAttempt(attemptOutcome(a.judged.outcome), held)) {
      rec.stop_reason = benchmarkStopName(*stop);
      break;
    }
  }
  rec.total_ms = rec.generate_ms + msSince(t_round);
  return rec;
}

nlohmann::json vecJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

int RoundRecord::successes() const {
  int n = 0;
  for (const auto& a : attempts) n += a.judged.outcome == GraspOutcome::kSuccess;
  return n;
}

void appendView(std::vector<Eigen::Vector3f>& cloud, const std::vector<Eigen::Vector3f>& other,
                const Eigen::Isometry3d& cam0_T_other) {
  const Eigen::Isometry3f t = cam0_T_other.cast<float>();
  cloud.reserve(cloud.size() + other.size());
  for (const auto& p : other) cloud.push_back(p.allFinite() ? Eigen::Vector3f(t * p) : p);
}

std::uint64_t roundSeed(std::uint64_t seed, int round) {
  return mix(seed, static_cast<std::uint64_t>(round)) % 1000000000000ull;
}

BenchmarkResult runBenchmark(const ObjectSet& objects,
                             const std::vector<std::shared_ptr<const GraspMethod>>& methods,
                             const GraspJudge& judge, const DepthSensor& sensor,
                             const BenchmarkParameters& params) {
  if (params.rounds <= 0)
    throw SimError(SimErrorCode::kBadInput, "the benchmark needs at least one round");
  if (methods.empty())
    throw SimError(SimErrorCode::kBadInput, "the benchmark needs at least one method");
  if (params.views != 1 && params.views != 2)
    throw SimError(SimErrorCode::kBadInput, "the benchmark shows the methods 1 or 2 views (got " +
                                                std::to_string(params.views) + ")");
  if (params.max_consecutive_failures <= 0)
    throw SimError(SimErrorCode::kBadInput, "the stop rule needs at least 1 consecutive failure");
  if (!(params.failed_grasps.radius >= 0.0 && params.failed_grasps.angle >= 0.0))
    throw SimError(SimErrorCode::kBadInput, "the failed-grasp radius and angle must be >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  BenchmarkResult result;
  // Every method sees the same scenes: each is generated (and settled) once.
  std::vector<RoundScene> scenes(params.rounds);
  parallelFor(params.rounds, params.threads,
              [&](int r, int) { scenes[r] = makeRoundScene(objects, params, r); });
  const int tasks = static_cast<int>(methods.size()) * params.rounds;
  result.rounds.resize(tasks);
  parallelFor(tasks, params.threads, [&](int task, int id) {
    const int m = task / params.rounds, r = task % params.rounds;
    try {
      result.rounds[task] = runRound(scenes[r], *methods[m], judge, sensor, params, r, id);
    } catch (const std::exception& e) {  // e.g. a view file that cannot be written
      RoundRecord failed;
      failed.method = methods[m]->name();
      failed.round = r;
      failed.scene_seed = roundSeed(params.seed, r);
      failed.stop_reason = "error";
      failed.error = e.what();
      result.rounds[task] = failed;
    }
  });

  for (std::size_t m = 0; m < methods.size(); ++m) {
    MethodSummary s;
    s.method = methods[m]->name();
    double detect = 0, round_ms = 0;
    std::vector<double> judge_ms;
    for (int r = 0; r < params.rounds; ++r) {
      const RoundRecord& rec = result.rounds[m * params.rounds + r];
      ++s.rounds;
      s.failed_rounds += !rec.error.empty();
      s.placed += rec.objects_placed;
      s.removed += rec.objects_removed;
      round_ms += rec.total_ms;
      for (const auto& a : rec.attempts) {
        ++s.attempts;
        detect += a.detect_ms;
        judge_ms.push_back(a.judge_ms);
        countOutcome(a.judged.outcome, s);
      }
    }
    s.gsr = s.attempts ? static_cast<double>(s.successes) / s.attempts : 0.0;
    s.dr = s.placed ? static_cast<double>(s.removed) / s.placed : 0.0;
    s.mean_detect_ms = s.attempts ? detect / s.attempts : 0.0;
    s.mean_round_ms = round_ms / s.rounds;
    if (!judge_ms.empty()) {
      std::nth_element(judge_ms.begin(), judge_ms.begin() + judge_ms.size() / 2, judge_ms.end());
      s.median_judge_ms = judge_ms[judge_ms.size() / 2];
    }
    result.summaries.push_back(s);
  }
  result.wall_ms = msSince(t0);
  return result;
}

std::string benchmarkJson(const BenchmarkResult& result, const BenchmarkParameters& params,
                          const std::string& gripper) {
  nlohmann::json j;
  j["parameters"] = {{"scene", toString(params.scene.type)},
                     {"objects_per_scene", params.scene.num_objects},
                     {"rounds", params.rounds},
                     {"seed", params.seed},
                     {"threads", params.threads},
                     {"gripper", gripper},
                     {"max_consecutive_failures", params.max_consecutive_failures},
                     {"failed_grasp_radius", params.failed_grasps.radius},
                     {"failed_grasp_angle_deg", params.failed_grasps.angle * 180.0 / kPi},
                     {"views", params.views},
                     {"camera", toString(params.camera)}};
  for (int v = 0; v < params.views; ++v) {
    const Eigen::Isometry3d c = cameraPose(params.camera, v);
    j["parameters"]["camera_poses"].push_back(
        {{"eye", vecJson(c.translation())}, {"forward", vecJson(c.linear().col(2))}});
  }
  j["wall_time_s"] = result.wall_ms / 1000.0;
  j["methods"] = nlohmann::json::array();
  for (const auto& s : result.summaries)
    j["methods"].push_back({{"method", s.method},
                            {"gsr", s.gsr},
                            {"dr", s.dr},
                            {"attempts", s.attempts},
                            {"successes", s.successes},
                            {"objects_placed", s.placed},
                            {"objects_removed", s.removed},
                            {"rounds", s.rounds},
                            {"failed_rounds", s.failed_rounds},
                            {"failures",
                             {{"approach_collision", s.approach_collisions},
                              {"empty", s.empties},
                              {"slipped", s.slips}}},
                            {"mean_detection_ms", s.mean_detect_ms},
                            {"mean_round_ms", s.mean_round_ms},
                            {"median_judge_ms", s.median_judge_ms}});
  j["rounds"] = nlohmann::json::array();
  for (const auto& r : result.rounds) {
    nlohmann::json jr = {
        {"method", r.method},
        {"round", r.round},
        {"scene_seed", r.scene_seed},
        {"objects_placed", r.objects_placed},
        {"objects_removed", r.objects_removed},
        {"objects", r.objects},
        {"attempts", r.attempts.size()},
        {"successes", r.successes()},
        {"gsr", r.attempts.empty() ? 0.0 : static_cast<double>(r.successes()) / r.attempts.size()},
        {"dr", r.objects_placed ? static_cast<double>(r.objects_removed) / r.objects_placed : 0.0},
        {"stop_reason", r.stop_reason},
        {"error", r.error},
        {"generate_ms", r.generate_ms},
        {"total_ms", r.total_ms}};
    jr["grasps"] = nlohmann::json::array();
    for (const auto& a : r.attempts) {
      nlohmann::json poses = nlohmann::json::array();
      for (const auto& [id, pose] : a.object_poses) {
        const Eigen::Quaterniond q(pose.rotation());
        poses.push_back({{"id", id},
                         {"position", vecJson(pose.translation())},
                         {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}}});
      }
      jr["grasps"].push_back({{"attempt", a.index},
                              {"result", toString(a.judged.outcome)},
                              {"held_ids", a.judged.held_ids},
                              {"collision_with", a.judged.collision_with},
                              {"center", vecJson(a.grasp.center)},
                              {"approach", vecJson(a.grasp.approach)},
                              {"closing", vecJson(a.grasp.closing)},
                              {"opening_width", a.grasp.opening_width},
                              {"score", a.grasp.score},
                              {"grasps_proposed", a.grasps_proposed},
                              {"rank", a.rank},
                              {"render_ms", a.render_ms},
                              {"detection_ms", a.detect_ms},
                              {"judge_ms", a.judge_ms},
                              {"objects", poses}});
    }
    j["rounds"].push_back(jr);
  }
  return j.dump(1);
}

namespace {

Rgb outcomeColour(GraspOutcome o) {
  switch (o) {
    case GraspOutcome::kSuccess:
      return {30, 200, 60};
    case GraspOutcome::kApproachCollision:
      return {230, 30, 30};
    case GraspOutcome::kEmpty:
      return {200, 200, 200};
    case GraspOutcome::kSlipped:
      return {255, 140, 0};
  }
  return {255, 255, 255};
}

void drawScene(const RoundRecord& rec, const DepthSensor& sensor, const std::string& path) {
  const DepthImage& img = rec.first_view;
  RgbImage out(img.width, img.height, {0, 0, 0});
  float lo = std::numeric_limits<float>::infinity(), hi = 0;
  for (float z : img.depth)
    if (std::isfinite(z)) lo = std::min(lo, z), hi = std::max(hi, z);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const float z = img.at(u, v);
      if (std::isfinite(z)) out.set(u, v, colourRamp(1.0 - (z - lo) / std::max(1e-6f, hi - lo)));
    }
  if (!rec.attempts.empty()) {
    const AttemptRecord& a = rec.attempts.front();
    const Eigen::Isometry3d cam_T_world = rec.camera.inverse();
    const auto& k = sensor.intrinsics();
    auto project = [&](const Eigen::Vector3d& w, double* u, double* v) {
      const Eigen::Vector3d c = cam_T_world * w;
      *u = k.fx * c.x() / c.z() + k.cx;
      *v = k.fy * c.y() / c.z() + k.cy;
    };
    const Rgb colour = outcomeColour(a.judged.outcome);
    const Eigen::Vector3d closing = a.grasp.closing.normalized();
    const Eigen::Vector3d approach = a.grasp.approach.normalized();
    const Eigen::Vector3d f0 = a.grasp.center - closing * a.grasp.opening_width / 2;
    const Eigen::Vector3d f1 = a.grasp.center + closing * a.grasp.opening_width / 2;
    double u0, v0, u1, v1, ub0, vb0, ub1, vb1, uc, vc;
    project(f0, &u0, &v0);
    project(f1, &u1, &v1);
    project(f0 - approach * 0.04, &ub0, &vb0);  // fingers drawn 4 cm back along the approach
    project(f1 - approach * 0.04, &ub1, &vb1);
    project(a.grasp.center, &uc, &vc);
    out.line(ub0, vb0, ub1, vb1, colour, 3);
    out.line(u0, v0, ub0, vb0, colour, 3);
    out.line(u1, v1, ub1, vb1, colour, 3);
    out.disc(uc, vc, 4, {255, 255, 255});
  }
  writePngOrThrow(out, path);
}

void drawBars(const std::vector<MethodSummary>& summaries, const std::string& path) {
  const int group = 90, bar = 30, left = 40, bottom = 20, top = 20, height = 260;
  const int width = left + group * static_cast<int>(summaries.size()) + 20;
  RgbImage img(width, height + top + bottom);
  const Rgb grid{220, 220, 220}, axis{0, 0, 0}, gsr{31, 119, 180}, dr{255, 127, 14};
  for (int q = 0; q <= 4; ++q) {
    const int y = top + height - q * height / 4;
    img.line(left, y, width - 10, y, q == 0 ? axis : grid, 1);
    img.line(left - 6, y, left, y, axis, 1);  // tick every 25 %
  }
  img.line(left, top, left, top + height, axis, 1);
  for (std::size_t m = 0; m < summaries.size(); ++m) {
    const int x = left + 15 + static_cast<int>(m) * group;
    img.fillRect(x, top + height - static_cast<int>(std::lround(summaries[m].gsr * height)),
                 x + bar - 1, top + height - 1, gsr);
    img.fillRect(x + bar, top + height - static_cast<int>(std::lround(summaries[m].dr * height)),
                 x + 2 * bar - 1, top + height - 1, dr);
  }
  writePngOrThrow(img, path);
}

std::string pct(double x) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * x << " %";
  return s.str();
}

}  // namespace

void writeBenchmarkReport(const BenchmarkResult& result, const BenchmarkParameters& params,
                          const DepthSensor& sensor, const std::string& gripper,
                          const std::string& out_dir) {
  {
    std::ofstream out(out_dir + "/results.json");
    if (!out) throw SimError(SimErrorCode::kIo, "cannot write '" + out_dir + "/results.json'");
    out << benchmarkJson(result, params, gripper) << "\n";
  }
  drawBars(result.summaries, out_dir + "/gsr_dr.png");
  std::vector<std::string> images;
  for (const auto& r : result.rounds) {
    if (r.first_view.depth.empty()) continue;
    const std::string name =
        "scene_" + safeName(r.method) + "_r" + std::to_string(r.round) + ".png";
    drawScene(r, sensor, out_dir + "/" + name);
    images.push_back(name + "|" + r.method + ", round " + std::to_string(r.round) + ": " +
                     (r.attempts.empty() ? std::string("no attempt")
                                         : toString(r.attempts.front().judged.outcome)));
  }
  std::ofstream md(out_dir + "/report.md");
  if (!md) throw SimError(SimErrorCode::kIo, "cannot write '" + out_dir + "/report.md'");
  md << "# Clutter-removal benchmark\n\n"
     << "Scene `" << toString(params.scene.type) << "`, " << params.scene.num_objects
     << " objects per scene, " << params.rounds << " rounds, seed " << params.seed << ", gripper `"
     << gripper << "`, " << params.threads << " threads, wall time " << std::fixed
     << std::setprecision(1) << result.wall_ms / 1000.0 << " s.\n\n"
     << "Protocol: render (" << params.views << (params.views == 1 ? " view" : " views fused")
     << ", camera `" << toString(params.camera)
     << "`) -> detect -> judge the best grasp -> remove the held objects -> repeat until the table "
        "is "
        "clear, no grasp is found, or "
     << params.max_consecutive_failures << " consecutive failures.";
  if (params.failed_grasps.radius > 0.0)
    md << " As in the clear_table task, until an object is removed a method's grasps within "
       << params.failed_grasps.radius * 100.0 << " cm of a failed one (closing axis within "
       << params.failed_grasps.angle * 180.0 / kPi << " deg) are tried after its others.";
  md << "\n\n"
     << "| method | GSR | DR | attempts | approach collision | empty | slipped | failed rounds | "
        "detection [ms] | judge, median [ms] | round [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : result.summaries)
    md << "| `" << s.method << "` | " << pct(s.gsr) << " (" << s.successes << "/" << s.attempts
       << ") | " << pct(s.dr) << " (" << s.removed << "/" << s.placed << ") | " << s.attempts
       << " | " << s.approach_collisions << " | " << s.empties << " | " << s.slips << " | "
       << s.failed_rounds << " | " << std::setprecision(1) << s.mean_detect_ms << " | "
       << s.median_judge_ms << " | " << std::setprecision(2) << s.mean_round_ms / 1000.0 << " |\n";
  md << "\nGSR = successes / attempts, DR = objects removed / objects placed.\n\n"
     << "![GSR and DR per method](gsr_dr.png)\n\n"
     << "Bars per method, in table order: blue = GSR, orange = DR; grid lines every 25 %.\n\n";
  if (!images.empty()) {
    md << "## Rendered scenes with the first chosen grasp\n\n"
       << "Depth (yellow = near, black = missing); the gripper drawn green = success, red = "
          "approach collision, "
          "orange = slipped, grey = empty; white dot = grasp centre.\n\n";
    for (const auto& entry : images) {
      const auto bar = entry.find('|');
      md << "![" << entry.substr(bar + 1) << "](" << entry.substr(0, bar) << ")\n"
         << entry.substr(bar + 1) << "\n\n";
    }
  }
  md << "## Rounds\n\n| method | round | placed | removed | attempts | successes | stop | error "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : result.rounds)
    md << "| `" << r.method << "` | " << r.round << " | " << r.objects_placed << " | "
       << r.objects_removed << " | " << r.attempts.size() << " | " << r.successes() << " | "
       << r.stop_reason << " | " << r.error << " |\n";
}

}  // namespace sim
}  // namespace haf_grasp
