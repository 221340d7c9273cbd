// haf_train: builds grasp classifiers from data the project generates itself.
//
//   haf_train first-model --out DIR [--seed S] [--train-scenes N] [--test-scenes N]
//                         [--candidates N] [--features K] [--max-train N] [--threads N]
//   haf_train demo-scene --out FILE.pcd [--seed S]
//   haf_train model --out DIR [--quick] [--seed S] [--objects MESH_DIR] [--gripper YAML]
//                   [--train-scenes N] [--test-scenes N] [--bench-rounds N] [--work DIR] [--threads
//                   N]
//                   [--search-scenes N] [--search-test-scenes N]  (scenes judged at full-search
//                   hypotheses, for the search model and its test; 0 = no search model)
//                   [--reuse-examples]  (judged examples cached in --work by an earlier run)
//                   [--features N] [--max-correlation PERCENT] [--max-shaf PERCENT]
//                   [--selection-pool N]
//                       (feature selection)   [--max-train N]  (examples for the final SVM)
//                   [--focused PERCENT]  (share of judged windows drawn among protruding ones)
//                   [--prefilter-scenes N]  (scenes the detector's first stage is fitted on; 0 =
//                   none)
//                   [--votes N] (judgements per window, odd) [--split-votes drop|weight]
//                   [--hard-cases PERCENT] (share of hard-case scenes)
//                   [--mesh-scale PERCENT] (training meshes stretched per axis by up to
//                   +-PERCENT; default 20, with --quick 0)
//                   [--camera side|head] [--views N] (the clouds of the judged scenes)
//                   [--labels window|centred] (judge the window's grasp, or it centred as
//                   detect() returns it)
//                   [--bench-model NAME=DIR ...] (other model folders in the same benchmark)
//                   [--classifier svm|trees] (shipped: the SVM, boosted trees in trees/; or the
//                   trees, the SVM in svm/; default trees, with --quick svm) [--trees N]
//                   [--tree-depth D] [--trees-flat-table MM] (trees: also train on copies with
//                   the cells below MM millimetres set to 0, a noise-free table; default 3, with
//                   --quick 0 = off) [--tree-windows all|balanced] (trees: every kept judged
//                   window, class-weighted, or the SVM's balanced subsample; default all, with
//                   --quick balanced) [--tree-features PERCENT] (share of the features each
//                   tree may split on, redrawn per tree; default 100) [--tree-shape on|off]
//                   (trees: also the window-shape features, highest cells of the finger
//                   bands and their differences; default on, with --quick off)
//                   [--search-tree-shape on|off] (the same for the search model's trees;
//                   default off)
//       the judge-labelled pipeline (src/training/pipeline.cpp): writes the model folder,
//       MANIFEST.md and report.md with the paper's evaluations.
//
// Exit codes: 0 ok, 2 bad arguments, 3 bad simulation input (objects, gripper), 1 anything else
// (the message names the stage and file).
#include "cli_args.hpp"
#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/gripper.hpp"
#include "haf_grasp/training/first_model.hpp"
#include "haf_grasp/training/pipeline.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace haf_grasp;
using namespace haf_grasp::training;

using cli::UsageError;

long parseInt(const std::string& flag, const std::string& v, long lo, long hi) {
  std::size_t used = 0;
  long x = 0;
  try {
    x = std::stol(v, &used);
  } catch (...) {
    used = 0;
  }
  if (used != v.size() || x < lo || x > hi)
    throw UsageError(flag + " expects an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + v + "'");
  return x;
}

// Walks "--flag [value]" command-line arguments.
class ArgWalker {
 public:
  explicit ArgWalker(const std::vector<std::string>& args) : args_(args) {}
  bool done() const { return i_ >= args_.size(); }
  void next() { ++i_; }
  const std::string& flag() const { return args_[i_]; }
  /// The value after the current flag. @throw UsageError if there is none.
  const std::string& value() {
    if (i_ + 1 >= args_.size()) throw UsageError(args_[i_] + " needs a value");
    return args_[++i_];
  }

 private:
  const std::vector<std::string>& args_;
  std::size_t i_ = 0;
};

int firstModel(const std::vector<std::string>& args, const std::string& command_line) {
  std::string out;
  std::uint64_t seed = 1;
  int train_scenes = 240, test_scenes = 60, candidates = 3000, top = 80, threads = 0;
  int max_train = 6000;
  for (ArgWalker w(args); !w.done(); w.next()) {
    auto value = [&w]() { return w.value(); };
    const std::string& a = w.flag();
    if (a == "--out")
      out = value();
    else if (a == "--seed")
      seed = static_cast<std::uint64_t>(parseInt(a, value(), 0, 1L << 40));
    else if (a == "--train-scenes")
      train_scenes = static_cast<int>(parseInt(a, value(), 2, 100000));
    else if (a == "--test-scenes")
      test_scenes = static_cast<int>(parseInt(a, value(), 2, 100000));
    else if (a == "--candidates")
      candidates = static_cast<int>(parseInt(a, value(), 2, 200000));
    else if (a == "--features")
      top = static_cast<int>(parseInt(a, value(), 1, 5000));
    else if (a == "--max-train")
      max_train = static_cast<int>(parseInt(a, value(), 10, 10000000));
    else if (a == "--threads")
      threads = static_cast<int>(parseInt(a, value(), 0, 256));
    else
      throw UsageError("unknown option '" + a + "'");
  }
  if (out.empty()) throw UsageError("--out DIR is required");
  std::filesystem::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();

  DatasetParameters dp;
  dp.threads = threads;
  dp.scenes = train_scenes;
  std::cerr << "haf_train: generating " << train_scenes << " training scenes\n";
  const Dataset train = generateDataset(seed, dp);
  dp.scenes = test_scenes;
  std::cerr << "haf_train: generating " << test_scenes << " test scenes (other seeds)\n";
  const Dataset test = generateDataset(seed + 1000003, dp);
  if (train.positives() < 10 || test.positives() < 10)
    throw std::runtime_error("too few positive examples; use more scenes");

  CandidateParameters cp;
  cp.count = candidates;
  const std::vector<Feature> cand = generateCandidates(cp, seed);
  std::cerr << "haf_train: " << cand.size() << " candidates, F-score on " << train.size()
            << " examples\n";
  const FeatureSet cand_set(cp.window, cand);
  const FeatureMatrix xc = computeFeatures(train, cand_set);
  const std::vector<double> f = fScores(xc, train.labels);
  const std::vector<int> best = topK(f, top);
  std::vector<Feature> chosen;
  for (int i : best) chosen.push_back(cand[static_cast<std::size_t>(i)]);
  const FeatureSet selected(cp.window, chosen);
  const ModelFiles files = ModelFiles::inFolder(out);
  selected.save(files.features);

  const FeatureMatrix x = xc(Eigen::all, best);
  TrainParameters tp;
  tp.seed = seed;
  tp.max_train = max_train;
  std::cerr << "haf_train: training RBF SVM on " << x.rows() << " x " << x.cols() << "\n";
  const TrainReport rep = trainSvm(x, train.labels, tp, files.model, files.range);

  const SvmClassifier svm(files.model, files.range, selected.size());
  const Metrics m = evaluate(svm, computeFeatures(test, selected), test.labels);
  const double minutes =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
  int n_shaf = 0;
  for (const auto& ft : chosen) n_shaf += ft.type == Feature::Type::kShaf;

  std::ofstream man(out + "/MANIFEST.md");
  man << std::fixed << std::setprecision(4);
  man << "# First HAF/SHAF model (synthetic primitives, geometric labels)\n\n"
      << "Produced by:\n\n```\n"
      << command_line << "\n```\n\n"
      << "| item | value |\n|---|---|\n"
      << "| seed | " << seed << " |\n"
      << "| training scenes / windows (balanced) | " << train_scenes << " / " << train.size()
      << " (" << train.positives() << " positive) |\n"
      << "| test scenes (seeds " << seed + 1000003 << "..) / windows | " << test_scenes << " / "
      << test.size() << " (" << test.positives() << " positive) |\n"
      << "| candidate features | " << cand.size() << " |\n"
      << "| selected features (top F-score) | " << selected.size() << " (" << n_shaf
      << " SHAF), F-score range " << f[static_cast<std::size_t>(best.back())] << " .. "
      << f[static_cast<std::size_t>(best.front())] << " |\n"
      << "| SVM | C-SVC, RBF, C = " << rep.c << ", gamma = " << rep.gamma << " |\n"
      << "| " << tp.folds << "-fold CV accuracy (grid search, " << tp.cv_examples << " examples) | "
      << rep.cv_accuracy << " |\n"
      << "| training examples / support vectors | " << rep.train_examples << " / "
      << rep.support_vectors << " |\n"
      << "| test accuracy / precision / recall / F1 | " << m.accuracy() << " / " << m.precision()
      << " / " << m.recall() << " / " << m.f1() << " |\n"
      << "| wall time | " << std::setprecision(1) << minutes << " min |\n\n"
      << "Labels come from `training::GeometricRule` (src/training/label_rule.cpp): a parallel "
         "gripper of 10 cm opening descending until its fingers or palm touch, closing until "
         "contact; positive if both fingers touch the object under the centre at least 1.2 cm "
         "below its top, the contacts are within 2.5 cm of centred and the contact faces are "
         "within 12 deg of perpendicular to the closing axis.\n";
  if (!man) throw std::runtime_error(out + "/MANIFEST.md: cannot write");
  std::cout << "test accuracy " << m.accuracy() << ", " << rep.support_vectors
            << " support vectors, written to " << out << "\n";
  return 0;
}

int judgedModel(const std::vector<std::string>& args, const std::string& command_line) {
  std::string out, work = "/tmp/haf_train_work", objects;
  const std::string default_gripper = "config/grippers/generic_8cm.yaml";
  std::string gripper = std::string(HAF_SOURCE_DIR) + "/" + default_gripper;
  bool quick = false, reuse = false;
  double focused = -1, max_corr = -1, max_shaf = -1;
  long features = -1, pool = -1, max_train = -1;
  long seed = 1, train_scenes = -1, test_scenes = -1, search_scenes = -1, search_test_scenes = -1,
       bench_rounds = -1, threads = 0, prefilter_scenes = -1, votes = -1, hard = -1, views = -1,
       mesh_scale = -1, tree_features = -1;
  std::string split, camera, labels, classifier, tree_windows, tree_shape, search_tree_shape;
  long trees = -1, tree_depth = -1, flat_mm = -1;
  std::vector<std::pair<std::string, std::string>> bench_models;
  for (ArgWalker w(args); !w.done(); w.next()) {
    auto value = [&w]() { return w.value(); };
    const std::string& a = w.flag();
    if (a == "--out")
      out = value();
    else if (a == "--quick")
      quick = true;
    else if (a == "--reuse-examples")
      reuse = true;
    else if (a == "--work")
      work = value();
    else if (a == "--objects")
      objects = value();
    else if (a == "--gripper")
      gripper = value();
    else if (a == "--seed")
      seed = parseInt(a, value(), 0, 1L << 40);
    else if (a == "--train-scenes")
      train_scenes = parseInt(a, value(), 2, 1000000);
    else if (a == "--test-scenes")
      test_scenes = parseInt(a, value(), 2, 1000000);
    else if (a == "--search-scenes")
      search_scenes = parseInt(a, value(), 0, 1000000);
    else if (a == "--search-test-scenes")
      search_test_scenes = parseInt(a, value(), 0, 1000000);
    else if (a == "--bench-rounds")
      bench_rounds = parseInt(a, value(), 0, 100000);
    else if (a == "--prefilter-scenes")
      prefilter_scenes = parseInt(a, value(), 0, 100000);
    else if (a == "--threads")
      threads = parseInt(a, value(), 0, 256);
    else if (a == "--focused")
      focused = parseInt(a, value(), 0, 100) / 100.0;
    else if (a == "--max-correlation")
      max_corr = parseInt(a, value(), 1, 100) / 100.0;
    else if (a == "--max-shaf")
      max_shaf = parseInt(a, value(), 0, 100) / 100.0;
    else if (a == "--features")
      features = parseInt(a, value(), 1, 5000);
    else if (a == "--selection-pool")
      pool = parseInt(a, value(), 1, 1000000);
    else if (a == "--max-train")
      max_train = parseInt(a, value(), 10, 10000000);
    else if (a == "--votes")
      votes = parseInt(a, value(), 1, 255);
    else if (a == "--split-votes")
      split = value();
    else if (a == "--hard-cases")
      hard = parseInt(a, value(), 0, 100);
    else if (a == "--mesh-scale")
      mesh_scale = parseInt(a, value(), 0, 90);
    else if (a == "--camera")
      camera = value();
    else if (a == "--labels")
      labels = value();
    else if (a == "--views")
      views = parseInt(a, value(), 1, 2);
    else if (a == "--classifier")
      classifier = value();
    else if (a == "--trees")
      trees = parseInt(a, value(), 1, 100000);
    else if (a == "--tree-depth")
      tree_depth = parseInt(a, value(), 1, 30);
    else if (a == "--trees-flat-table")
      flat_mm = parseInt(a, value(), 0, 50);
    else if (a == "--tree-features")
      tree_features = parseInt(a, value(), 1, 100);
    else if (a == "--tree-windows")
      tree_windows = value();
    else if (a == "--tree-shape")
      tree_shape = value();
    else if (a == "--search-tree-shape")
      search_tree_shape = value();
    else if (a == "--bench-model") {
      const std::string v = value();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
        throw UsageError("--bench-model needs NAME=DIR (got '" + v + "')");
      bench_models.emplace_back(v.substr(0, eq), v.substr(eq + 1));
    } else
      throw UsageError("unknown option '" + a + "'");
  }
  if (out.empty()) throw UsageError("--out DIR is required");
  PipelineParameters p = quick ? PipelineParameters::quick() : PipelineParameters::full();
  p.seed = static_cast<std::uint64_t>(seed);
  p.threads = static_cast<int>(threads);
  p.mesh_dir = objects;
  p.use_cache = reuse;
  p.gripper_path =
      gripper == std::string(HAF_SOURCE_DIR) + "/" + default_gripper ? default_gripper : gripper;
  p.train_data.gripper = p.test_data.gripper = p.search_data.gripper = p.search_test_data.gripper =
      sim::loadGripper(gripper);
  if (train_scenes > 0) p.train_data.scenes = static_cast<int>(train_scenes);
  if (test_scenes > 0) p.test_data.scenes = static_cast<int>(test_scenes);
  if (search_scenes >= 0) p.search_data.scenes = static_cast<int>(search_scenes);
  if (search_test_scenes >= 0) p.search_test_data.scenes = static_cast<int>(search_test_scenes);
  if (max_corr > 0) p.max_correlation = max_corr;
  if (max_shaf >= 0) p.max_shaf_fraction = max_shaf;
  if (features > 0) p.features = static_cast<int>(features);
  if (pool > 0) p.selection_pool = static_cast<int>(pool);
  if (max_train > 0) p.train.max_train = static_cast<int>(max_train);
  if (focused >= 0)
    p.train_data.focused_fraction = p.test_data.focused_fraction = p.search_data.focused_fraction =
        p.search_test_data.focused_fraction = focused;
  if (bench_rounds >= 0) p.bench_rounds = static_cast<int>(bench_rounds);
  if (prefilter_scenes >= 0) p.prefilter_scenes = static_cast<int>(prefilter_scenes);
  if (votes > 0 && votes % 2 == 0) throw UsageError("--votes must be odd");
  if (!split.empty() && split != "drop" && split != "weight")
    throw UsageError("--split-votes must be drop or weight");
  if (!labels.empty() && labels != "window" && labels != "centred")
    throw UsageError("--labels must be window or centred");
  if (!classifier.empty() && classifier != "trees" && classifier != "svm")
    throw UsageError("--classifier must be trees or svm");
  if (!classifier.empty())
    p.shipped = classifier == "trees" ? PipelineParameters::Shipped::kTrees
                                      : PipelineParameters::Shipped::kSvm;
  if (trees > 0) p.boosting.trees = static_cast<int>(trees);
  if (tree_depth > 0) p.boosting.max_depth = static_cast<int>(tree_depth);
  if (flat_mm >= 0) p.trees_flat_table = flat_mm / 1000.0;
  if (mesh_scale >= 0) p.train_data.mesh_scale = mesh_scale / 100.0;
  if (tree_features > 0) p.boosting.feature_fraction = tree_features / 100.0;
  if (!tree_windows.empty() && tree_windows != "all" && tree_windows != "balanced")
    throw UsageError("--tree-windows must be all or balanced");
  if (!tree_windows.empty()) p.trees_all_windows = tree_windows == "all";
  if (!tree_shape.empty() && tree_shape != "on" && tree_shape != "off")
    throw UsageError("--tree-shape must be on or off");
  if (!tree_shape.empty()) p.trees_shape_features = tree_shape == "on";
  if (!search_tree_shape.empty() && search_tree_shape != "on" && search_tree_shape != "off")
    throw UsageError("--search-tree-shape must be on or off");
  if (!search_tree_shape.empty()) p.search_trees_shape_features = search_tree_shape == "on";
  if (!split.empty())
    p.split_votes = split == "drop" ? PipelineParameters::SplitVotes::kDrop
                                    : PipelineParameters::SplitVotes::kDownWeight;
  for (JudgedDatasetParameters* d :
       {&p.train_data, &p.test_data, &p.search_data, &p.search_test_data}) {
    if (votes > 0) d->votes = static_cast<int>(votes);
    if (hard >= 0) d->hard_case_fraction = hard / 100.0;
    if (views > 0) d->views = static_cast<int>(views);
    if (!camera.empty()) d->camera = sim::cameraSetupFromString(camera);
    if (!labels.empty()) d->centred_labels = labels == "centred";
  }
  p.bench_models = bench_models;
  const PipelineReport r = runPipeline(p, out, work, command_line, std::cerr);
  std::cout << std::fixed << std::setprecision(4);
  if (p.shipped == PipelineParameters::Shipped::kTrees)
    std::cout << "test accuracy " << r.trees.test.accuracy() << " (trees, " << r.trees.nodes
              << " nodes; the SVM " << r.model.test.accuracy() << "), ";
  else
    std::cout << "test accuracy " << r.model.test.accuracy() << " (SVM; the trees in trees/ "
              << r.trees.test.accuracy() << "), ";
  std::cout << "raw-heights SVM " << r.raw_heights.test.accuracy() << ", "
            << r.model.support_vectors << " support vectors, " << r.test_examples
            << " test examples, written to " << out << "\n";
  return 0;
}

int demoScene(const std::vector<std::string>& args) {
  std::string out;
  std::uint64_t seed = 7;
  for (ArgWalker w(args); !w.done(); w.next()) {
    const std::string flag = w.flag();
    if (flag == "--out")
      out = w.value();
    else if (flag == "--seed")
      seed = static_cast<std::uint64_t>(parseInt(flag, w.value(), 0, 1L << 40));
    else
      throw UsageError("unknown option '" + flag + "'");
  }
  if (out.empty()) throw UsageError("--out FILE.pcd is required");
  SceneParameters sp;
  sp.min_objects = 4;
  sp.max_objects = 6;
  const SyntheticScene scene = generateScene(seed, sp);
  std::mt19937_64 rng(seed);
  SensorParameters sensor;
  sensor.table_keep = 1.0;
  saveCloud(out, sampleCloud(scene, sensor, rng));
  std::cout << "wrote " << out << " (" << scene.objects.size() << " objects, seed " << seed
            << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string command_line = "haf_train";
  for (const auto& a : args) command_line += " " + a;
  try {
    if (args.empty())
      throw UsageError("usage: haf_train model|first-model|demo-scene --out PATH [options]");
    const std::string cmd = args.front();
    args.erase(args.begin());
    if (cmd == "first-model") return firstModel(args, command_line);
    if (cmd == "demo-scene") return demoScene(args);
    if (cmd == "model") return judgedModel(args, command_line);
    throw UsageError("unknown command '" + cmd + "' (model, first-model, demo-scene)");
  } catch (const sim::SimError& e) {
    std::cerr << "haf_train: " << e.what() << "\n";
    return 3;
  } catch (const UsageError& e) {
    std::cerr << "haf_train: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "haf_train: " << e.what() << "\n";
    return 1;
  }
}
