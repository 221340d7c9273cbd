// Clutter-removal benchmark (IJRR 2015 sections 8.2, 8.3, 8.5): render -> detect -> judge ->
// remove the grasped object -> repeat until the table is clear, no grasp is found, or two
// consecutive failures. Rounds are independent and run in parallel.
#pragma once

#include "haf_grasp/sim/depth_sensor.hpp"
#include "haf_grasp/sim/grasp_judge.hpp"
#include "haf_grasp/sim/grasp_method.hpp"
#include "haf_grasp/sim/scene.hpp"
#include "haf_grasp/sim/world_task.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace haf_grasp {
namespace sim {

struct BenchmarkParameters {
  SceneParameters scene;  ///< scene type and objects per scene
  int rounds = 10;
  std::uint64_t seed = 0;            ///< round r uses scene seed roundSeed(seed, r)
  int threads = 2;                   ///< worker threads over (method, round) pairs
  int max_consecutive_failures = 2;  ///< the protocol's stop rule (VGN/GIGA: 2)
  int views = 1;  ///< 1: the methods see view 0; 2: views 0 and 1 fused (the paper's two Kinects)
  CameraSetup camera =
      CameraSetup::kSideView;  ///< default: the published benchmark's single side view
  int extra_attempts = 2;      ///< at most 2 * objects + extra_attempts attempts per round
  /// The clear_table task's rule: until an object is removed, a method's grasps near one that
  /// failed are tried after the others (radius 0: off, the method's first grasp every time).
  FailedGraspParameters failed_grasps;
  int scene_images = 3;     ///< rounds whose first view is drawn in the report
  std::string work_dir;     ///< where views are written for methods that need files
  bool keep_views = false;  ///< keep those files (otherwise deleted after use)
};

struct AttemptRecord {
  int index = 0;
  Grasp grasp;  ///< world frame
  int grasps_proposed = 0;
  int rank = 0;  ///< index of the executed grasp in the method's list (> 0: failed ones demoted)
  JudgeResult judged;
  /// World poses (world_T_object, the model's recentred frame) of the objects on the table
  /// when the attempt began, by scene id: where the grasp was relative to what it missed.
  std::vector<std::pair<int, Eigen::Isometry3d>> object_poses;
  double render_ms = 0, detect_ms = 0, judge_ms = 0;  ///< wall clock
};

struct RoundRecord {
  std::string method;
  int round = 0;
  std::uint64_t scene_seed = 0;
  int objects_placed = 0;
  int objects_removed = 0;
  std::vector<std::string> objects;  ///< the placed objects' names, by scene id (held_ids)
  std::vector<AttemptRecord> attempts;
  std::string stop_reason;  ///< cleared, no_grasp, consecutive_failures, max_attempts,
                            ///< detector_error, scene_error, resettle_error, error
  std::string error;        ///< message for the *_error stop reasons
  double generate_ms = 0,
         total_ms = 0;    ///< generate_ms: the round's scene, generated once for all methods
  DepthImage first_view;  ///< kept for the report's scene images (empty otherwise)
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  int successes() const;
};

struct MethodSummary {
  std::string method;
  int rounds = 0, failed_rounds = 0;
  int attempts = 0, successes = 0, placed = 0, removed = 0;
  double gsr = 0, dr = 0;  ///< successes / attempts, removed / placed
  int approach_collisions = 0, empties = 0, slips = 0;
  double mean_detect_ms = 0, mean_round_ms = 0;
  double median_judge_ms = 0;  ///< wall time of a judged attempt (incl. the scene after it)
};

struct BenchmarkResult {
  std::vector<RoundRecord> rounds;  ///< method-major, then round order
  std::vector<MethodSummary> summaries;
  double wall_ms = 0;
};

std::uint64_t roundSeed(std::uint64_t seed, int round);

/// Appends @p other (an organised cloud in its camera frame) to @p cloud (in view 0's camera
/// frame), transformed by @p cam0_T_other: the fused cloud is organised as the views stacked
/// vertically (width W, height 2H), NaN where a view has no return.
void appendView(std::vector<Eigen::Vector3f>& cloud, const std::vector<Eigen::Vector3f>& other,
                const Eigen::Isometry3d& cam0_T_other);

/// Runs the protocol for every method on the same scenes. A round whose scene cannot be
/// generated or whose detector fails is recorded with its error, never dropped.
/// @throw SimError(kBadInput) for rounds <= 0, no method, views not 1 or 2,
/// max_consecutive_failures <= 0.
BenchmarkResult runBenchmark(const ObjectSet& objects,
                             const std::vector<std::shared_ptr<const GraspMethod>>& methods,
                             const GraspJudge& judge, const DepthSensor& sensor,
                             const BenchmarkParameters& params);

std::string benchmarkJson(const BenchmarkResult& result, const BenchmarkParameters& params,
                          const std::string& gripper);
/// Writes results.json, report.md, gsr_dr.png and scene_*.png into @p out_dir.
/// @throw SimError(kIo) naming the file.
void writeBenchmarkReport(const BenchmarkResult& result, const BenchmarkParameters& params,
                          const DepthSensor& sensor, const std::string& gripper,
                          const std::string& out_dir);

}  // namespace sim
}  // namespace haf_grasp
