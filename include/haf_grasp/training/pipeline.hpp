// The judge-labelled training pipeline and the paper's evaluations on its data:
//
//   simulated scenes -> virtual sensor -> detector windows -> physics judge labels
//   -> augmentation -> >= 70,000 candidate features -> F-score -> top N -> svm-scale range
//   -> RBF SVM (C, gamma by k-fold CV) -> test split from other seeds and other objects
//   -> report: HAF vs raw heights (Table 2), accuracy vs top-k (Tables 3/4), top 20 features
//      (Table 5 / Figure 11), HAF vs HAF+SHAF (section 5.2), clutter-removal benchmark.
#pragma once

#include "haf_grasp/sim/scene.hpp"
#include "haf_grasp/training/augmentation.hpp"
#include "haf_grasp/training/boosting.hpp"
#include "haf_grasp/training/feature_selection.hpp"
#include "haf_grasp/training/first_model.hpp"
#include "haf_grasp/training/judged_dataset.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace haf_grasp {
namespace training {

struct PipelineParameters {
  std::string profile = "full";
  std::uint64_t seed = 1;
  JudgedDatasetParameters train_data;  ///< training scenes (seeds derived from seed)
  JudgedDatasetParameters test_data;   ///< test scenes (seeds derived from seed + 1000003)
  /// The search model (model folder's search/, the detector's classifier of the tilted and
  /// narrowed hypotheses): trained like the shipped model on the training windows plus these
  /// extra training scenes judged at hypotheses of the `full` search (seeds derived from
  /// seed + 2000003, training meshes), so it sees tilted and narrowed grids. scenes = 0: no
  /// search model (the shipped model classifies every hypothesis).
  JudgedDatasetParameters search_data = noSearchData();
  /// Held-out full-search windows (test meshes, seeds from seed + 3000005): both models'
  /// accuracy on them in the report. scenes = 0: none.
  JudgedDatasetParameters search_test_data = noSearchData();
  std::string mesh_dir;      ///< optional object folder (YCB); empty = procedural only
  int mesh_test_every = 4;   ///< every k-th mesh object (by name) is used for testing only
  std::string gripper_path;  ///< for the MANIFEST (the gripper itself is in train_data)
  /// Training windows whose perturbed votes are split (train_data.votes > 1): dropped, or kept
  /// with each of their augmented copies drawn with probability split_weight (a weight in
  /// expectation; libsvm has no per-example weights). The test split always has both: the
  /// unanimous windows (test accuracy) and all of them (test_all).
  enum class SplitVotes { kDrop, kDownWeight };
  SplitVotes split_votes = SplitVotes::kDrop;
  double split_weight = 0.25;
  AugmentParameters augment;
  CandidateParameters candidates;
  double max_correlation =
      1.0;  ///< redundancy removal in the selection (1 = off: plain top-N, the paper)
  double max_shaf_fraction = 1.0;  ///< cap on the share of SHAF among the selected (1 = none)
  int selection_pool = 3000;       ///< best-scored candidates considered by it
  int selection_rows = 3000;       ///< training rows used for the correlations
  int features = 100;              ///< top-N F-score features in the shipped model
  std::vector<int> feature_counts{2, 3, 5, 6, 10, 12, 20, 50, 100, 300};
  /// Table 2 repeated on this many balanced training windows (before augmentation); {} = skip.
  std::vector<int> curve_sizes{100, 300, 1000};
  TrainParameters train;  ///< the HAF+SHAF SVM (and the raw-heights baseline)
  /// Every run also boosts trees (model.trees) on the selected HAF+SHAF features followed by
  /// the 14 x 14 raw heights. The shipped classifier, in the model folder itself: kSvm, the
  /// paper's SVM, with the trees in its trees/ subfolder (selectable: --model DIR/trees); or
  /// kTrees, the trees, with the SVM in svm/ (full(), i.e. data/model; quick() keeps kSvm).
  enum class Shipped { kSvm, kTrees };
  Shipped shipped = Shipped::kSvm;
  BoostingParameters boosting;
  /// > 0 [m]: the trees also train on a copy of each row with the cells below this height
  /// set to 0 (withFlatTableCopies), so that a noise-free table is a table to them. 0: off
  /// (full(): 3 mm).
  double trees_flat_table = 0.0;
  /// true: the trees train on every judged training window the split-vote rule keeps, weighted
  /// so that both classes weigh the same (allWindowRows), instead of the SVM's balanced
  /// subsample, which leaves out about half of the negatives (full(): true).
  bool trees_all_windows = false;
  /// true: the trees' features also have the window-shape features (windowShapeFeatures:
  /// highest cells of the finger and column bands, their differences, heights relative to the
  /// centre), which a tree cannot build from sums of cells (full(): true).
  bool trees_shape_features = false;
  /// The same for the search model's trees (search/). Off in full(): the `full` search runs
  /// the search model on 14 of every 15 of its windows, and with the shape features it took
  /// table1_kinect's `full` search past its 400 ms (420 against 354 ms).
  bool search_trees_shape_features = false;
  int eval_max_train = 4000;  ///< training examples of the Table 3/4 and 5.2 SVMs
  /// The detector's first stage (prefilter.svm, CascadeClassifier): fitted to the shipped
  /// model's decisions on windows of this many training scenes (0 = no prefilter), at this many
  /// random hypotheses of the `full` search each, keeping this share of their windows.
  int prefilter_scenes = 40;
  int prefilter_hypotheses = 8;
  double prefilter_window_share = 0.5;
  PrefilterParameters prefilter;
  int bench_rounds = 20;  ///< clutter-removal rounds per scene type; 0 = skip
  int bench_objects = 5;
  /// Scene types of the clutter-removal benchmark, on the held-out objects (the test meshes
  /// when mesh_dir is given, otherwise procedural objects of other seeds).
  std::vector<sim::SceneType> bench_scenes{sim::SceneType::kPile, sim::SceneType::kPacked};
  /// Detector profiles run as benchmark methods ("top" -> haf-top, "full" -> haf-full).
  std::vector<std::string> bench_profiles{"top"};
  /// Baseline methods beside them: "raw_heights_svm" (the Table 2 baseline), "highest", "random".
  std::vector<std::string> bench_baselines{"raw_heights_svm", "highest", "random"};
  /// Other model folders run as `top`-profile methods in the same benchmark (name, folder),
  /// e.g. the previously shipped model, to compare on the same held-out rounds.
  std::vector<std::pair<std::string, std::string>> bench_models;
  int threads = 0;
  /// Reuse judged examples cached in the work folder (file name = fingerprint of every
  /// parameter that determines them); off for the shipped model's from-scratch run.
  bool use_cache = false;

  static JudgedDatasetParameters noSearchData() {
    JudgedDatasetParameters d;
    d.scenes = 0;
    return d;
  }
  /// <= 60 min on 2 cores: the shipped model.
  static PipelineParameters full();
  /// <= 3 min on 2 cores: the whole pipeline at small scale (what the tests run).
  static PipelineParameters quick();
};

struct ModelScore {
  std::string name;
  int features = 0;
  int support_vectors = 0;
  double c = 0, gamma = 0, cv_accuracy = 0;
  int train_examples = 0;  ///< rows the final SVM was trained on
  Metrics test;            ///< balanced test split (consistent labels when consistent_only)
  Metrics test_all;        ///< balanced test split including inconsistent labels (where computed)
};

/// Table 2 at one training-set size: HAF+SHAF and raw heights on the same judged windows.
struct CurvePoint {
  int windows = 0;  ///< balanced judged windows, before augmentation
  ModelScore haf, raw;
};

/// A gradient-boosted tree model on the test split.
struct TreeScore {
  std::string name;
  int features = 0, trees = 0, nodes = 0;
  double train_seconds = 0;
  int train_examples = 0;
  Metrics test, test_all;  ///< as ModelScore's
};

struct BenchScore {
  std::string scene, method;
  int attempts = 0, successes = 0, placed = 0, removed = 0;
  double gsr = 0, dr = 0;
  double detect_ms = 0;  ///< mean detection time per attempt (wall)
};

/// What the judged examples of one split contain (for the report).
struct DataSummary {
  int scenes = 0, scenes_failed = 0, mesh_objects = 0;
  int judged = 0, successes = 0, unanimous = 0, votes = 1;
  int judge_calls = 0;  ///< judged grasps including the perturbed votes
  double judge_seconds = 0;
  std::vector<int> outcomes;                                ///< per sim::GraspOutcome (nominal)
  std::vector<int> hard_case_windows, hard_case_successes;  ///< per HardCase
  std::vector<int> scene_type_windows;                      ///< per sim::SceneType
};

/// Accuracy of the shipped model on a subset of the test split.
struct SubsetScore {
  std::string name;
  int examples = 0, right = 0;
};

/// The selected features and what the selection did.
struct SelectionSummary {
  int selected = 0, shaf = 0;
  double f_min = 0, f_max = 0;  ///< F-scores of the selected features
  int decorrelated = -1;        ///< features that passed the redundancy filter (-1: off)
  std::vector<Feature> top20;
  std::vector<double> top20_f;
  double gamma_factor = 0;  ///< gamma x features of the shipped SVM (Tables 3/4, 5.2)
};

struct PipelineReport {
  PipelineParameters params;
  std::string command_line;
  DataSummary train_data, test_data;
  DataSummary search_data, search_test_data;  ///< the full-search windows (judged = 0: none)
  /// The search model (support_vectors 0: none), trained on the training and search windows;
  /// its `test` is on the vertical test split, like the shipped model's.
  ModelScore search_model;
  SelectionSummary search_selection;
  PrefilterReport search_prefilter;
  /// Balanced unanimous held-out full-search windows: the shipped model and the search model.
  Metrics search_test_shipped, search_test_search;
  int search_test_examples = 0;
  int train_examples_judged = 0, train_examples_balanced = 0, train_examples_augmented = 0;
  int train_split_windows = 0;  ///< split-vote windows among the judged training windows
  int test_examples = 0, test_positives = 0, test_all_examples = 0;
  int train_scenes = 0, test_scenes = 0, scenes_failed = 0;
  int candidates = 0;
  SelectionSummary selection;
  ModelScore model, raw_heights, haf_only, haf_shaf_fixed;  ///< SVMs
  /// Trees: on HAF+SHAF and the raw heights (trees/ or, shipped == kTrees, the model folder), on
  /// the HAF+SHAF features alone, on the raw heights alone; the search model's trees. With
  /// trees_shape_features, `trees` also has the window-shape features and trees_no_shape is
  /// the same trees without them (its name empty otherwise).
  TreeScore trees, trees_haf, trees_raw, trees_no_shape, search_trees;
  Metrics search_test_trees_shipped, search_test_trees_search;  ///< held-out full-search windows
  std::vector<SubsetScore> by_scene_type;                       ///< accuracy per scene type
  std::vector<SubsetScore> by_outcome;    ///< negatives rejected, per failure outcome
  std::vector<SubsetScore> by_hard_case;  ///< accuracy per hard case (test split)
  PrefilterReport prefilter;  ///< the detector's first stage (calibration_windows 0: none)
  int prefilter_scenes = 0;
  NeighbourAgreement neighbours;  ///< test windows against their nearest judged training window
  std::vector<CurvePoint> curve;  ///< Table 2 against training-set size
  std::vector<ModelScore> by_feature_count;
  std::vector<BenchScore> bench;
  double minutes = 0;
};

/// Runs everything and writes, into @p out_dir: the detector's model folder (features.txt and
/// model.trees, or range.txt and model.svm; see PipelineParameters::shipped), MANIFEST.md,
/// report.md and report_*.png. Baseline models go to
/// @p work_dir (raw_heights/, haf_only/). Progress lines go to @p log.
/// @throw std::runtime_error (message names the stage) on failure.
PipelineReport runPipeline(const PipelineParameters& params, const std::string& out_dir,
                           const std::string& work_dir, const std::string& command_line,
                           std::ostream& log);

}  // namespace training
}  // namespace haf_grasp
