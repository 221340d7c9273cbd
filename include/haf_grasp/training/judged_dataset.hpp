// Training examples labelled by the physics grasp judge (the first step of the pipeline).
//
// For every simulated scene: render it with the virtual depth sensor, transform the cloud to
// the table (world) frame, build the detector's own height grid for several rolls
// (buildWindowGrid, so training sees exactly what detection sees), pick candidate windows,
// turn each into the grasp the detector would output for it (centre = window centre on the
// top surface, vertical approach, closing axis = roll, fully open; or, for search_fraction of
// the rolls, a tilted and/or narrowed hypothesis of the `full` search) and let GraspJudge execute
// it in MuJoCo. success => +1, anything else (approach collision, empty, slipped) => -1.
// With votes > 1 the grasp is judged again under small perturbations (centre, roll, tilt) and
// the label is the majority; a window whose votes are split is marked (not unanimous).
#pragma once

#include "haf_grasp/core/grasp_centering.hpp"
#include "haf_grasp/core/window_grid.hpp"
#include "haf_grasp/sim/depth_sensor.hpp"
#include "haf_grasp/sim/grasp_judge.hpp"
#include "haf_grasp/sim/scene.hpp"
#include "haf_grasp/training/first_model.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace haf_grasp {
namespace training {

/// The paper's hard cases, each as a dedicated kind of training scene (hard_case_fraction of
/// the scenes, the six drawn uniformly): a procedural bowl alone (its rim), a procedural box
/// alone (windows over its edges), a flat object (book, pad, sheet) lying on the table, the
/// `stacked` scene (a small object on a box), the `basket` scene (objects next to its wall),
/// and a box wider than the gripper opens in both directions (negatives).
enum class HardCase : std::uint8_t {
  kNone = 0,
  kBowlRim,
  kBoxEdge,
  kFlatOnTable,
  kSmallOnBox,
  kBasketWall,
  kWiderThanOpening
};
constexpr int kHardCaseCount = 7;
const char* toString(HardCase c);

/// Share of each scene type among the generated scenes (normalised internally).
struct SceneMix {
  double single = 0.15, pile = 0.35, packed = 0.2, basket = 0.15, stacked = 0.15;
};

/// The training pipeline's window grid: the detector's, flat-object windows off.
inline WindowGridParameters trainingGrid() {
  WindowGridParameters g;
  g.flat_object_height = g.min_center_height;
  return g;
}

struct JudgedDatasetParameters {
  int scenes = 200;
  SceneMix mix;
  int min_objects = 3;  ///< objects per non-single scene, uniform in [min, max]
  int max_objects = 6;
  double mesh_fraction = 0.5;  ///< share of scenes built from the mesh set (if one is given)
  /// > 0: in every mesh scene each mesh is stretched along its x, y and z by factors drawn
  /// uniformly in [1 - mesh_scale, 1 + mesh_scale] (sim::scaledModel), so that the training
  /// sees shapes between and beyond the meshes it has. 0 = the meshes as they are.
  double mesh_scale = 0.0;
  int rolls_per_scene = 4;         ///< rolls judged per scene, random in [0, pi)
  int judged_per_roll = 6;         ///< windows judged per (scene, roll)
  double focused_fraction = 0.75;  ///< share of them drawn among "protruding" windows
  double protrusion = 0.02;  ///< [m] "protruding": centre higher than where both open fingers land
  int views = 2;             ///< fused views 0 .. views-1 of the camera setup
  /// kRobotHead: the paper's two Kinects (views 0 and 1 on both sides of the table);
  /// kSideView: the clutter-removal benchmark's camera (what `haf_sim bench` shows the methods).
  sim::CameraSetup camera = sim::CameraSetup::kRobotHead;
  /// Judgements per window (odd): the grasp itself and votes - 1 perturbed copies; the label
  /// is the majority. 1 = judged once.
  int votes = 1;
  double vote_shift = 0.002;        ///< [m] perturbation of the centre, uniform in [-s, s] per axis
  double vote_angle = 0.0524;       ///< [rad] (3 deg) of the roll and the approach tilt, uniform
  double hard_case_fraction = 0.0;  ///< share of scenes that are one of the six HardCase scenes
  /// Share of the (scene, roll) draws that judge a hypothesis of the detector's `full` search
  /// instead of the vertical, fully open one: a (tilt, width fraction) drawn uniformly among
  /// search_tilts x search_widths without (0, 1), a roll in [0, 2 pi) when tilted. The grid is
  /// built for that hypothesis (buildWindowGrid) and the judge executes the grasp the detector
  /// would output for it (tilted approach, narrowed opening). 0 = vertical and fully open only.
  double search_fraction = 0.0;
  std::vector<double> search_tilts{0.0, 0.3490658503988659, 0.6981317007977318};  ///< [rad]
  std::vector<double> search_widths{1.0, 0.5, 1.0 / 3.0};  ///< of the maximum opening
  double search_half = 0.25;  ///< [m] windows inside [-h, h]^2 of the table
  /// The detector's grid (1 cm cells, 14 x 14 windows), without its flat-object windows: the
  /// model retrained with them was worse in clutter (README, doc/training.md), so the shipped
  /// model is trained on windows >= 2 cm and the rule acts at detection only.
  WindowGridParameters grid = trainingGrid();
  /// Judge each window's grasp as detect() returns it: centred on the object between the
  /// fingers (centerGrasp() with `centering`). A grasp whose fingers cannot reach down
  /// (checkFingers()) is still judged as centred; detect() would leave it out. false = the
  /// window's own grasp, as before issue 14's hollow-object session.
  bool centred_labels = false;
  CenteringParameters centering;
  sim::GripperParameters gripper;  ///< the hand that executes the grasps (fully open)
  sim::JudgeParameters judge;
  int threads = 0;  ///< 0 = hardware concurrency; the result does not depend on it
};

/// Judge labels with what happened, for the report.
struct JudgedDataset {
  Dataset data;                             ///< 14 x 14 heights per example, +1 / -1
  std::vector<std::uint8_t> scene_type;     ///< sim::SceneType per example
  std::vector<std::uint8_t> outcome;        ///< sim::GraspOutcome per example
  std::vector<std::uint8_t> consistent;     ///< 1: all votes agreed (unanimous)
  std::vector<std::uint8_t> success_votes;  ///< successes among the window's votes
  std::vector<std::uint8_t> hard_case;      ///< HardCase of the example's scene
  int votes = 1;                            ///< judgements per window
  int scenes_ok = 0,
      scenes_failed = 0;       ///< scenes that could not be generated are skipped and counted
  double judge_seconds = 0.0;  ///< summed CPU time in the judge
  void append(const JudgedDataset& other);
};

/// A window's votes: the grasp as given and votes - 1 perturbed copies.
struct VoteResult {
  sim::GraspOutcome nominal = sim::GraspOutcome::kEmpty;  ///< outcome of the grasp as given
  int successes = 0, votes = 1;
  int label() const { return 2 * successes > votes ? 1 : -1; }  ///< the majority
  bool unanimous() const { return successes == 0 || successes == votes; }
};

/// The hypotheses search_fraction draws from: search_tilts x search_widths without the
/// vertical, fully open one (roll 0; the roll is drawn per use).
std::vector<Hypothesis> searchHypotheses(const JudgedDatasetParameters& params);

/// The grasp the detector outputs for window @p win of @p grid, built for hypothesis @p h
/// (GraspDetector's choice): the window centre, approach = grasp-frame -z and closing axis =
/// grasp-frame x in the table frame, opening = h.width_fraction x @p max_opening.
Grasp windowGrasp(const WindowGrid& grid, const Window& win, const Hypothesis& h,
                  double max_opening);

/// @p g moved uniformly by up to +-@p shift per axis, its closing axis turned by up to
/// +-@p angle about the vertical and its approach tilted by up to +-@p angle about a random
/// horizontal axis (approach and closing turned together, so they stay perpendicular).
Grasp perturbed(const Grasp& g, double shift, double angle, sim::Rng& rng);

/// Judges @p g and params.votes - 1 perturbed copies (vote_shift, vote_angle) on @p scene.
VoteResult judgeWithVotes(const sim::Scene& scene, const Grasp& g,
                          const JudgedDatasetParameters& params, const sim::GraspJudge& judge,
                          sim::Rng& rng);

/// Scene s uses seed mix(seed, s). Objects come from @p procedural, or from @p meshes for a
/// mesh_fraction share of the scenes when @p meshes is non-null and non-empty.
/// @p progress (optional) is called after each scene with (done, total), never concurrently.
JudgedDataset generateJudgedDataset(const sim::ObjectSet& procedural, const sim::ObjectSet* meshes,
                                    const JudgedDatasetParameters& params, std::uint64_t seed,
                                    const std::function<void(int, int)>& progress = {});

/// The fused clouds (table frame, cropped to the search square) of scenes [first, first + count)
/// of generateJudgedDataset(procedural, meshes, params, seed): the same scenes, as the detector
/// would see them, without judging. Scenes that cannot be generated give an empty cloud.
std::vector<std::vector<Eigen::Vector3f>> sceneClouds(const sim::ObjectSet& procedural,
                                                      const sim::ObjectSet* meshes,
                                                      const JudgedDatasetParameters& params,
                                                      std::uint64_t seed, int first, int count);

/// Seeded class balance: keeps every example of the smaller class and as many of the larger;
/// with @p consistent_only, examples whose votes were split are left out.
JudgedDataset balanced(const JudgedDataset& in, std::uint64_t seed, bool consistent_only);

/// How well the window determines the judge's label: for every test window, the nearest
/// training window (RMS height difference over the window, training windows also mirrored
/// about both axes, which keeps a parallel gripper's label) and whether its label agrees.
/// Binned by that distance; near-identical windows with different labels bound the accuracy
/// any classifier of the window can reach. The last bin is open-ended.
struct NeighbourAgreement {
  std::vector<double>
      upper_edges;            ///< [m] RMS distance bins: [0, e0), [e0, e1), ..., [e_last, inf)
  std::vector<int> windows;   ///< test windows per bin (size upper_edges + 1)
  std::vector<int> agreeing;  ///< of them, with the nearest neighbour's label
  double accuracy() const;    ///< 1-NN accuracy over all bins
};
NeighbourAgreement neighbourAgreement(const Dataset& train, const Dataset& test,
                                      std::vector<double> upper_edges, int threads = 0);

/// Splits a loaded mesh set into two disjoint sets by name (every k-th object, sorted by name,
/// goes to the second set), so that training and test scenes use different objects.
void splitObjects(const sim::ObjectSet& all, int every_kth, sim::ObjectSet& first,
                  sim::ObjectSet& second);

}  // namespace training
}  // namespace haf_grasp
