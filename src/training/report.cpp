#include "haf_grasp/training/report.hpp"

#include "haf_grasp/io/rgb_image.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace haf_grasp {
namespace training {
namespace {

std::string pct(double x) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * x << " %";
  return s.str();
}

std::string fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

std::string ratio(int k, int n) { return n > 0 ? pct(k / double(n)) : std::string("–"); }

// ---- pictures -------------------------------------------------------------------------------

void drawFeature(RgbImage& img, const Feature& f, int x0, int y0, int cell, int window) {
  const Rgb grid{225, 225, 225}, frame{90, 90, 90};
  for (int r = 0; r < window; ++r)
    for (int c = 0; c < window; ++c)
      img.fillRect(x0 + c * cell + 1, y0 + r * cell + 1, x0 + (c + 1) * cell - 1,
                   y0 + (r + 1) * cell - 1, grid);
  auto fill = [&](const Rect& rc, Rgb col, int inset) {
    img.fillRect(x0 + rc.c0 * cell + inset, y0 + rc.r0 * cell + inset,
                 x0 + (rc.c1 + 1) * cell - inset, y0 + (rc.r1 + 1) * cell - inset, col);
  };
  if (f.type == Feature::Type::kShaf) {
    fill(f.regions[0], {210, 60, 60}, 1);
    fill(f.regions[2], {210, 60, 60}, 1);
    fill(f.regions[1], {60, 170, 60}, 1);
  } else {
    // Largest region first so nested ones stay visible; colour by the sign of the weight.
    std::vector<std::size_t> order(f.regions.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return f.regions[a].cells() > f.regions[b].cells();
    });
    int inset = 1;
    for (std::size_t i : order) {
      const double w = f.weights[i];
      const Rgb col = w > 0 ? Rgb{60, 170, 60} : (w < 0 ? Rgb{210, 60, 60} : Rgb{170, 170, 170});
      fill(f.regions[i], col, inset);
      inset = std::min(inset + 1, cell / 3);
    }
  }
  img.line(x0, y0, x0 + window * cell, y0, frame);
  img.line(x0, y0 + window * cell, x0 + window * cell, y0 + window * cell, frame);
  img.line(x0, y0, x0, y0 + window * cell, frame);
  img.line(x0 + window * cell, y0, x0 + window * cell, y0 + window * cell, frame);
  // Window centre (the grasp point) and the closing axis.
  const double cx = x0 + window / 2 * cell, cy = y0 + window / 2 * cell;
  img.line(cx - 2 * cell, cy, cx + 2 * cell, cy, {30, 30, 200}, 1);
  img.disc(cx, cy, 2.5, {30, 30, 200});
}

void writeTopFeaturesPng(const std::vector<Feature>& top, int window, const std::string& path) {
  const int cell = 10, pad = 14, cols = 5;
  const int rows = (static_cast<int>(top.size()) + cols - 1) / cols;
  const int tile = window * cell + pad;
  RgbImage img(cols * tile + pad, std::max(1, rows) * tile + pad);
  for (std::size_t i = 0; i < top.size(); ++i)
    drawFeature(img, top[i], pad + static_cast<int>(i % cols) * tile,
                pad + static_cast<int>(i / cols) * tile, cell, window);
  img.writePng(path);
}

/// Vertical bars (value in [0, 1]) in groups; a light line every 10 %.
void writeBarsPng(const std::vector<std::vector<double>>& groups, const std::vector<Rgb>& colours,
                  const std::string& path) {
  const int bar = 14, gap = 18, h = 220, pad = 10;
  int width = pad;
  for (const auto& g : groups) width += static_cast<int>(g.size()) * bar + gap;
  RgbImage img(width + pad, h + 2 * pad);
  for (int k = 0; k <= 10; ++k) {
    const int y = pad + h - k * h / 10;
    img.line(pad, y, width, y, k == 5 ? Rgb{170, 170, 170} : Rgb{225, 225, 225});
  }
  int x = pad + gap / 2;
  for (const auto& g : groups) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      const int top = pad + h - static_cast<int>(std::lround(std::clamp(g[i], 0.0, 1.0) * h));
      img.fillRect(x, top, x + bar - 2, pad + h, colours[i % colours.size()]);
      x += bar;
    }
    x += gap;
  }
  img.writePng(path);
}

std::string featureText(const Feature& f) {
  std::ostringstream s;
  s << std::setprecision(4);
  for (std::size_t i = 0; i < f.regions.size(); ++i) {
    const Rect& r = f.regions[i];
    if (i) s << "; ";
    if (f.type != Feature::Type::kShaf) s << f.weights[i] << "·";
    s << "[" << r.r0 << "," << r.c0 << "–" << r.r1 << "," << r.c1 << "]";
  }
  return s.str();
}

void writePictures(const PipelineReport& rep, const std::string& out_dir) {
  writeTopFeaturesPng(rep.selection.top20, rep.params.candidates.window,
                      out_dir + "/report_top20_features.png");
  std::vector<std::vector<double>> g;
  for (const auto& s : rep.by_feature_count) g.push_back({s.test.accuracy()});
  writeBarsPng(g, {{60, 120, 200}}, out_dir + "/report_accuracy_vs_features.png");
  if (rep.bench.empty()) return;
  g.clear();
  std::string scene;
  for (const auto& b : rep.bench) {
    if (b.scene != scene) g.emplace_back(), scene = b.scene;
    g.back().push_back(b.gsr);
  }
  writeBarsPng(g, {{60, 170, 60}, {40, 120, 40}, {230, 150, 40}, {120, 120, 200}, {170, 170, 170}},
               out_dir + "/report_bench_gsr.png");
}

const char* kOutcomeNames[] = {"success", "approach_collision", "empty", "slipped"};
const char* kSceneNames[] = {"single", "pile", "packed", "basket", "stacked"};

void writeLabels(std::ostream& md, const PipelineReport& rep) {
  const PipelineParameters& p = rep.params;
  const JudgedDatasetParameters& d = p.train_data;
  md << (d.centred_labels
             ? "The grasp judged for a window is its grasp centred on the object between the "
               "fingers, as the detector returns it (centerGrasp(), at most " +
                   fixed(d.centering.max_shift * 100, 0) + " cm along the closing axis). "
             : std::string("The grasp judged for a window is the window's own, uncentred. "));
  if (d.votes <= 1)
    md << "Each window's grasp is judged once. ";
  else
    md << "Each window's grasp is judged " << d.votes << " times: as the detector outputs it and "
       << d.votes - 1 << " times perturbed (centre ±" << fixed(d.vote_shift * 1000, 0)
       << " mm per axis, roll and approach tilt ±" << fixed(d.vote_angle * 180 / kPi, 0)
       << "°, uniform); the label is the majority. Training windows with split votes are "
       << (p.split_votes == PipelineParameters::SplitVotes::kDrop
               ? std::string("dropped")
               : "kept, each augmented copy with probability " + fixed(p.split_weight, 2) +
                     " (down-weighted)")
       << " (" << rep.train_split_windows << " of the judged training windows are split); the "
       << "test accuracy is on the unanimous test windows, the last column of Table 2 on all. ";
  md << "Unanimous: " << rep.train_data.unanimous << " of " << rep.train_data.judged
     << " training, " << rep.test_data.unanimous << " of " << rep.test_data.judged
     << " test windows. Clouds: " << d.views << " view(s) of the `"
     << (d.camera == sim::CameraSetup::kSideView ? "side" : "head") << "` camera setup.\n\n"
     << "Scenes that failed to settle: " << rep.scenes_failed
     << ". Judged grasps (with votes): " << rep.train_data.judge_calls + rep.test_data.judge_calls
     << ", judge CPU time "
     << fixed((rep.train_data.judge_seconds + rep.test_data.judge_seconds) / 60.0, 1)
     << " min.\n\nOutcomes of the judged training grasps (unperturbed):";
  for (int o = 0; o < 4; ++o)
    md << " " << kOutcomeNames[o] << " " << rep.train_data.outcomes[static_cast<std::size_t>(o)]
       << (o < 3 ? "," : ".");
  md << " Windows per scene type (training):";
  for (int t = 0; t < 5; ++t)
    md << " " << kSceneNames[t] << " "
       << rep.train_data.scene_type_windows[static_cast<std::size_t>(t)];
  md << ".\n\n";
  if (rep.search_data.judged > 0) {
    const JudgedDatasetParameters& sd = p.search_data;
    md << "Full-search windows: " << rep.search_data.judged << " windows ("
       << rep.search_data.successes << " successes, " << rep.search_data.unanimous
       << " unanimous) of " << rep.search_data.scenes
       << " further training scenes, judged at hypotheses of the detector's `full` search in "
       << pct(sd.search_fraction) << " of their rolls (tilt and width fraction drawn among";
    for (double t : sd.search_tilts) md << " " << fixed(t * 180 / kPi, 0) << "°";
    md << " ×";
    for (double w : sd.search_widths) md << " " << fixed(w, 2);
    md << ", without the vertical fully open one): the grid of that hypothesis, the grasp the "
          "detector outputs for it (tilted approach, narrowed opening). They train the search "
          "model (below), not the shipped one; held out: "
       << rep.search_test_data.judged << " windows (" << rep.search_test_data.successes
       << " successes) of " << rep.search_test_data.scenes << " test scenes.\n\n";
  }
}

void writeHardCases(std::ostream& md, const PipelineReport& rep) {
  md << "### Hard cases\n\nA share of " << pct(rep.params.train_data.hard_case_fraction)
     << " of the scenes is one of the paper's hard cases (drawn uniformly; judged windows, "
        "majority-label successes, and the shipped model's accuracy on the test windows of "
        "that case):\n\n"
     << "| case | training windows (success) | test windows (success) | test accuracy "
        "|\n|---|---|---|---|\n";
  for (int k = 1; k < kHardCaseCount; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const SubsetScore& s = rep.by_hard_case[i];
    md << "| " << toString(static_cast<HardCase>(k)) << " | " << rep.train_data.hard_case_windows[i]
       << " (" << rep.train_data.hard_case_successes[i] << ") | "
       << rep.test_data.hard_case_windows[i] << " (" << rep.test_data.hard_case_successes[i]
       << ") | " << ratio(s.right, s.examples) << " (" << s.examples << ") |\n";
  }
  md << "\n";
}

void writeData(std::ostream& md, const PipelineReport& rep) {
  const PipelineParameters& p = rep.params;
  md << "## Data\n\n"
     << "| | training | test |\n|---|---|---|\n"
     << "| scenes (generated / failed to settle) | " << rep.train_scenes << " | " << rep.test_scenes
     << " |\n"
     << "| objects | procedural"
     << (p.mesh_dir.empty() ? "" : " + " + std::to_string(rep.train_data.mesh_objects) + " meshes")
     << (p.mesh_dir.empty() || !(p.train_data.mesh_scale > 0)
             ? ""
             : " (each stretched per axis by a factor in " + fixed(1 - p.train_data.mesh_scale, 2) +
                   " .. " + fixed(1 + p.train_data.mesh_scale, 2) + " per scene)")
     << " | procedural (other seeds)"
     << (p.mesh_dir.empty() ? ""
                            : " + " + std::to_string(rep.test_data.mesh_objects) + " other meshes")
     << " |\n"
     << "| judged windows | " << rep.train_data.judged << " (" << rep.train_data.successes
     << " success) | " << rep.test_data.judged << " (" << rep.test_data.successes << " success) |\n"
     << "| judged grasps (windows × votes) | " << rep.train_data.judge_calls << " | "
     << rep.test_data.judge_calls << " |\n"
     << "| balanced | " << rep.train_examples_balanced << " | " << rep.test_examples
     << " (unanimous), " << rep.test_all_examples << " (all) |\n"
     << "| after augmentation | " << rep.train_examples_augmented << " | – |\n\n";
  writeLabels(md, rep);
  writeHardCases(md, rep);
}

bool shipsTrees(const PipelineReport& rep) {
  return rep.params.shipped == PipelineParameters::Shipped::kTrees;
}

void writeTrees(std::ostream& md, const PipelineReport& rep) {
  const BoostingParameters& b = rep.params.boosting;
  const TreeScore& t = rep.trees;
  const bool shipped = shipsTrees(rep);
  md << (shipped ? "## Model (shipped in this folder): gradient-boosted trees\n\n"
                 : "## Gradient-boosted trees (trees/, selectable: `--model data/model/trees`)\n\n")
     << (shipped ? "The detector's classifier" : "The classifier of the model folder trees/")
     << " (`model.trees`) is a sum of " << t.trees
     << " regression trees on the selected HAF+SHAF features below followed by the 196 raw "
        "window heights"
     << (rep.params.trees_shape_features
             ? " and the window-shape features (highest cells of the finger, column and row "
               "bands, their differences, the heights relative to the centre)"
             : "")
     << " (" << t.features
     << " features, `features.txt`), boosted on the logistic loss (Newton leaf values, "
        "histogram splits) "
     << (rep.params.trees_all_windows
             ? (rep.params.split_votes == PipelineParameters::SplitVotes::kDrop
                    ? "from every unanimous judged training window (" +
                          std::to_string(rep.train_data.unanimous) + ")"
                    : "from every judged training window (" +
                          std::to_string(rep.train_data.judged) + ", split-vote ones at weight " +
                          fixed(rep.params.split_weight, 2) + ")") +
                   ", not only the SVM's balanced subsample, augmented like the SVM's, the rows "
                   "of each class weighted so that both classes weigh the same"
             : std::string("from the same augmented training rows as the SVM, all of them"))
     << (rep.params.trees_flat_table > 0
             ? ", each also with its cells below " + fixed(rep.params.trees_flat_table * 1000, 1) +
                   " mm set to 0 (a noise-free table)"
             : std::string())
     << ". "
     << (shipped ? "The paper's SVM on the selected features alone is in `svm/` (`--model "
                   "data/model/svm`)."
                 : "The shipped classifier is the paper's SVM below.")
     << "\n\n"
     << "| item | value |\n|---|---|\n"
     << "| trees | " << t.trees << ", depth <= " << b.max_depth << ", learning rate "
     << b.learning_rate << ", <= " << b.max_bins << " bins per feature, >= " << b.min_leaf
     << " rows per leaf, L2 " << b.l2
     << (b.feature_fraction < 1 ? ", each tree splits on a seeded " +
                                      fixed(100 * b.feature_fraction, 0) + " % of the features"
                                : std::string())
     << (b.row_fraction < 1
             ? ", each tree grown on a seeded " + fixed(100 * b.row_fraction, 0) + " % of the rows"
             : std::string())
     << " |\n"
     << "| nodes | " << t.nodes << " |\n"
     << "| training rows | " << t.train_examples << " (" << fixed(t.train_seconds, 0) << " s) |\n"
     << "| test accuracy / precision / recall / F1 | " << pct(t.test.accuracy()) << " / "
     << pct(t.test.precision()) << " / " << pct(t.test.recall()) << " / " << pct(t.test.f1())
     << " |\n"
     << "| the HAF+SHAF SVM" << (shipped ? " (svm/)" : " (shipped)")
     << " on the same test windows | " << pct(rep.model.test.accuracy()) << " |\n\n";
}

void writeModel(std::ostream& md, const PipelineReport& rep) {
  const PipelineParameters& p = rep.params;
  const SelectionSummary& s = rep.selection;
  if (shipsTrees(rep)) writeTrees(md, rep);
  md << (shipsTrees(rep) ? "## The paper's model: HAF+SHAF SVM (svm/)\n\n"
                         : "## Model (shipped in this folder): HAF+SHAF SVM\n\n")
     << "| item | value |\n|---|---|\n"
     << "| candidates | " << rep.candidates << " (" << p.candidates.shaf_fraction * 100
     << " % requested SHAF) |\n"
     << "| selection | top F-score, skipping candidates correlated by more than "
     << p.max_correlation << " with a kept one (among the best " << p.selection_pool
     << "), at most " << pct(p.max_shaf_fraction) << " SHAF in the ranked list |\n"
     << "| selected | " << s.selected << " (" << s.shaf << " SHAF), F-score " << fixed(s.f_min, 3)
     << " .. " << fixed(s.f_max, 3) << " |\n"
     << "| SVM | RBF, C = " << rep.model.c << ", gamma = " << rep.model.gamma << " ("
     << p.train.folds << "-fold CV accuracy " << pct(rep.model.cv_accuracy) << ", "
     << rep.model.train_examples << " training rows) |\n"
     << "| support vectors | " << rep.model.support_vectors << " |\n"
     << "| test accuracy / precision / recall / F1 | " << pct(rep.model.test.accuracy()) << " / "
     << pct(rep.model.test.precision()) << " / " << pct(rep.model.test.recall()) << " / "
     << pct(rep.model.test.f1()) << " |\n";
  if (rep.prefilter.calibration_windows > 0)
    md << "| detector's first stage (prefilter.svm) | linear in the same features, fitted to this "
          "model's decisions on "
       << rep.prefilter.train_rows << " windows of the `full` search on " << rep.prefilter_scenes
       << " training scenes; on " << rep.prefilter.calibration_windows
       << " other windows it passes " << pct(rep.prefilter.recall) << " of the "
       << rep.prefilter.calibration_positives << " graspable ones and rejects "
       << pct(rep.prefilter.rejected) << " of all |\n";
  md << "\nThe shipped " << (shipsTrees(rep) ? "trees'" : "model's")
     << " test accuracy by scene type:";
  for (const SubsetScore& t : rep.by_scene_type)
    if (t.examples)
      md << " " << t.name << " " << ratio(t.right, t.examples) << " (" << t.examples << ")";
  md << ". Recall of negatives by outcome:";
  for (const SubsetScore& t : rep.by_outcome)
    if (t.examples)
      md << " " << t.name << " " << ratio(t.right, t.examples) << " (" << t.examples << ")";
  md << ".\n\n";
  if (!shipsTrees(rep)) writeTrees(md, rep);
}

void writeTable2(std::ostream& md, const PipelineReport& rep) {
  md << "## Table 2: HAF against an SVM on the raw 14×14 heights\n\n"
     << "| features | test accuracy | precision | recall | support vectors | accuracy incl. "
        "split-vote labels |\n"
        "|---|---|---|---|---|---|\n";
  for (const ModelScore* s : {&rep.raw_heights, &rep.model})
    md << "| " << s->name << " (" << s->features << ") | " << pct(s->test.accuracy()) << " | "
       << pct(s->test.precision()) << " | " << pct(s->test.recall()) << " | " << s->support_vectors
       << " | " << pct(s->test_all.accuracy()) << " (" << rep.test_all_examples << ") |\n";
  if (rep.trees.nodes > 0)
    for (const TreeScore* s : {&rep.trees_raw, &rep.trees_haf, &rep.trees_no_shape, &rep.trees})
      if (!s->name.empty())
        md << "| " << s->name << " (" << s->features << ") | " << pct(s->test.accuracy()) << " | "
           << pct(s->test.precision()) << " | " << pct(s->test.recall()) << " | – (" << s->nodes
           << " tree nodes) | " << pct(s->test_all.accuracy()) << " (" << rep.test_all_examples
           << ") |\n";
  md << "\nPaper: 64.05 % (grid heights) against 85.74 % (HAF). Both SVMs here get the same "
        "examples and the same C/gamma grid search"
     << (rep.trees.nodes > 0 ? "; the trees get every augmented row and the same boosting settings"
                             : "")
     << ".\n\n";
  if (!rep.curve.empty()) {
    md << "Against the number of judged training windows (seeded subsets of the balanced set, "
          "augmented as above, each SVM with its own C and gamma from the full-size search; the "
          "last row is the full set):\n\n"
          "| training windows (augmented) | HAF+SHAF | raw heights | HAF − raw "
          "|\n|---|---|---|---|\n";
    for (const CurvePoint& c : rep.curve)
      md << "| " << c.windows << " (" << c.haf.train_examples << ") | "
         << pct(c.haf.test.accuracy()) << " | " << pct(c.raw.test.accuracy()) << " | "
         << fixed(100.0 * (c.haf.test.accuracy() - c.raw.test.accuracy()), 1) << " points |\n";
    md << "| " << rep.train_examples_balanced << " (" << rep.train_examples_augmented << ", "
       << rep.model.train_examples << " used) | " << pct(rep.model.test.accuracy()) << " | "
       << pct(rep.raw_heights.test.accuracy()) << " | "
       << fixed(100.0 * (rep.model.test.accuracy() - rep.raw_heights.test.accuracy()), 1)
       << " points |\n\n";
  }
  const NeighbourAgreement& nb = rep.neighbours;
  md << "**How far does the window determine the label?** For each test window, the nearest of "
        "the "
     << rep.train_examples_balanced
     << " balanced training windows (and their mirror images), by RMS height difference over "
        "the 14×14 cells, and whether its label is the same. Near-identical windows that "
        "the judge labels differently bound what any classifier of the window can reach; far "
        "ones show where training data is thin. 1-NN accuracy overall: "
     << pct(nb.accuracy())
     << ".\n\n| RMS distance to the nearest training window | test windows | same label "
        "|\n|---|---|---|\n";
  double lo = 0.0;
  for (std::size_t b = 0; b < nb.windows.size(); ++b) {
    md << "| " << fixed(lo * 1000, 0)
       << (b < nb.upper_edges.size() ? "–" + fixed(nb.upper_edges[b] * 1000, 0) + " mm"
                                     : " mm and more")
       << " | " << nb.windows[b] << " | " << ratio(nb.agreeing[b], nb.windows[b]) << " |\n";
    if (b < nb.upper_edges.size()) lo = nb.upper_edges[b];
  }
  md << "\n";
}

void writeTables345(std::ostream& md, const PipelineReport& rep) {
  const PipelineParameters& p = rep.params;
  const SelectionSummary& s = rep.selection;
  const int needed =
      std::max(p.features, *std::max_element(p.feature_counts.begin(), p.feature_counts.end()));
  md << "## Tables 3/4: accuracy against the number of top features\n\n"
     << (s.decorrelated >= 0 && s.decorrelated < needed
             ? "The first " + std::to_string(s.decorrelated) +
                   " features passed the redundancy filter; the list continues in plain F-score "
                   "order. "
             : std::string())
     << "Same SVM settings for all (C = " << rep.model.c << ", gamma = " << fixed(s.gamma_factor, 3)
     << " / features), " << p.eval_max_train << " training examples.\n\n"
     << "| top features | test accuracy | support vectors |\n|---|---|---|\n";
  for (const auto& m : rep.by_feature_count)
    md << "| " << m.features << " | " << pct(m.test.accuracy()) << " | " << m.support_vectors
       << " |\n";
  md << "\n![accuracy against feature count](report_accuracy_vs_features.png)\n\n"
     << "## Table 5 / Figure 11: top 20 features\n\n"
     << "Regions as [row0,col0–row1,col1] in the 14×14 window (columns = closing axis), HAF "
        "weights before them. Picture (row-major, rank 1 top left): green = positive weight / "
        "SHAF centre, red = negative weight / SHAF sides, grey = weight 0; blue = grasp point "
        "and closing axis.\n\n"
     << "| rank | type | regions | F-score |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.top20.size(); ++i)
    md << "| " << i + 1 << " | " << (s.top20[i].type == Feature::Type::kShaf ? "SHAF" : "HAF")
       << " " << s.top20[i].regions.size() << " regions | " << featureText(s.top20[i]) << " | "
       << fixed(s.top20_f[i], 4) << " |\n";
  md << "\n![top 20 features](report_top20_features.png)\n\n"
     << "## Section 5.2: HAF only against HAF + SHAF\n\n"
     << "| features | test accuracy | precision | recall | positives right | negatives right "
        "|\n|---|---|---|---|---|---|\n";
  for (const ModelScore* m : {&rep.haf_only, &rep.haf_shaf_fixed}) {
    const Metrics& t = m->test;
    md << "| " << m->name << " (" << m->features << ") | " << pct(t.accuracy()) << " | "
       << pct(t.precision()) << " | " << pct(t.recall()) << " | "
       << pct(t.tp / std::max(1.0, double(t.tp + t.fn))) << " | "
       << pct(t.tn / std::max(1.0, double(t.tn + t.fp))) << " |\n";
  }
}

void writeBench(std::ostream& md, const PipelineReport& rep) {
  if (rep.bench.empty()) return;
  const PipelineParameters& p = rep.params;
  md << "\n## End to end: clutter removal (" << p.bench_objects << " "
     << (p.mesh_dir.empty()
             ? "procedural objects of other seeds"
             : "held-out test meshes (" + std::to_string(rep.test_data.mesh_objects) +
                   ", never in training)")
     << " per round, single: 1, " << p.bench_rounds << " rounds per scene type, seed "
     << p.seed + 7000001 << ", gripper " << p.train_data.gripper.name << ", one side view)\n\n"
     << "| scene | method | GSR (successes / attempts) | DR (removed / placed) | detection "
        "|\n|---|---|---|---|---|\n";
  for (const auto& b : rep.bench)
    md << "| " << b.scene << " | " << b.method << " | " << pct(b.gsr) << " (" << b.successes << "/"
       << b.attempts << ") | " << pct(b.dr) << " (" << b.removed << "/" << b.placed << ") | "
       << fixed(b.detect_ms, 0) << " ms |\n";
  md << "\n![GSR per scene type and method (table order)](report_bench_gsr.png)\n";
}

void writeSearchModel(std::ostream& md, const PipelineReport& rep) {
  if (rep.search_model.support_vectors == 0) return;
  const ModelScore& m = rep.search_model;
  const SelectionSummary& s = rep.search_selection;
  md << "\n## Search model ("
     << (shipsTrees(rep) ? "search/ and svm/search/" : "search/ and trees/search/")
     << ": the tilted and narrowed hypotheses)\n\n"
     << "The detector classifies the windows of the `full` search's tilted (tilt > 0) and "
        "narrowed (width fraction < 1) hypotheses with the model in search/, the vertical, fully "
        "open ones with the shipped model above"
     << (shipsTrees(rep) ? " (with `--model DIR/svm`, the SVMs in svm/search/ and svm/)" : "")
     << ". The search model is built by the same stages "
        "(balance, augmentation, F-score, decorrelated selection, grouped CV, first stage) on "
        "the training windows plus the full-search windows.\n\n"
     << "| item | value |\n|---|---|\n"
     << "| selected | " << s.selected << " (" << s.shaf << " SHAF), F-score " << fixed(s.f_min, 3)
     << " .. " << fixed(s.f_max, 3) << " |\n"
     << "| SVM | RBF, C = " << m.c << ", gamma = " << m.gamma << " (CV accuracy "
     << pct(m.cv_accuracy) << ", " << m.train_examples << " training rows) |\n"
     << "| support vectors | " << m.support_vectors << " |\n"
     << "| accuracy on the vertical test split ("
     << (shipsTrees(rep) ? "the SVM in svm/: " : "the shipped model: ")
     << pct(rep.model.test.accuracy()) << ") | " << pct(m.test.accuracy()) << " |\n";
  if (rep.search_prefilter.calibration_windows > 0)
    md << "| its first stage | passes " << pct(rep.search_prefilter.recall) << " of "
       << rep.search_prefilter.calibration_positives << " graspable calibration windows, rejects "
       << pct(rep.search_prefilter.rejected) << " |\n";
  if (rep.search_test_examples > 0) {
    const Metrics &a = rep.search_test_shipped, &b = rep.search_test_search;
    md << "\nOn " << rep.search_test_examples
       << " balanced unanimous held-out full-search windows (test scenes and meshes):\n\n"
       << "| model | accuracy | precision | recall |\n|---|---|---|---|\n"
       << (shipsTrees(rep) ? "| the SVM (svm/, vertical windows only) | "
                           : "| shipped (vertical windows only) | ")
       << pct(a.accuracy()) << " | " << pct(a.precision()) << " | " << pct(a.recall()) << " |\n"
       << (shipsTrees(rep) ? "| the SVM's search model (svm/search/) | " : "| search model | ")
       << pct(b.accuracy()) << " | " << pct(b.precision()) << " | " << pct(b.recall()) << " |\n";
    if (rep.search_trees.nodes > 0) {
      const Metrics &c = rep.search_test_trees_shipped, &d = rep.search_test_trees_search;
      md << (shipsTrees(rep) ? "| shipped trees (vertical windows only) | "
                             : "| the trees (vertical windows only) | ")
         << pct(c.accuracy()) << " | " << pct(c.precision()) << " | " << pct(c.recall()) << " |\n"
         << "| search model's trees (" << (shipsTrees(rep) ? "search/" : "trees/search/")
         << ", what the detector uses with them) | " << pct(d.accuracy()) << " | "
         << pct(d.precision()) << " | " << pct(d.recall()) << " |\n";
    }
  }
  if (rep.search_trees.nodes > 0)
    md << "\nThe search model's trees (" << rep.search_trees.trees << " trees, "
       << rep.search_trees.nodes << " nodes, " << rep.search_trees.features
       << " features: its selection and the raw heights"
       << (rep.params.search_trees_shape_features ? " and the window-shape features" : "")
       << ") are in "
       << (shipsTrees(rep) ? "search/, the SVM above in svm/search/"
                           : "trees/search/, the SVM above in search/")
       << ". On the vertical test split the trees get " << pct(rep.search_trees.test.accuracy())
       << ".\n";
}

void writeManifest(const PipelineReport& rep, const std::string& out_dir) {
  const PipelineParameters& p = rep.params;
  std::ofstream man(out_dir + "/MANIFEST.md");
  man << "# HAF/SHAF grasp model (judge-labelled)\n\n"
      << "Produced by:\n\n```\n"
      << rep.command_line << "\n```\n\n"
      << (p.use_cache ? "The judged examples were read from the cache in the work folder, written "
                        "by an earlier run of the same command without `--reuse-examples` (the "
                        "file names fingerprint every parameter that determines the examples). "
                        "From a clean checkout, run it without that flag.\n\n"
                      : "")
      << "| item | value |\n|---|---|\n"
      << "| profile / seed | " << p.profile << " / " << p.seed << " |\n"
      << "| gripper (judge) | " << p.train_data.gripper.name << ", "
      << p.train_data.gripper.max_opening * 100 << " cm opening"
      << (p.gripper_path.empty() ? "" : " (" + p.gripper_path + ")") << " |\n"
      << "| training scenes / judged windows / judged grasps (votes) / balanced / augmented | "
      << rep.train_scenes << " / " << rep.train_examples_judged << " / "
      << rep.train_data.judge_calls << " (" << p.train_data.votes << ") / "
      << rep.train_examples_balanced << " / " << rep.train_examples_augmented << " |\n"
      << "| test scenes / examples (other seeds, other objects) | " << rep.test_scenes << " / "
      << rep.test_examples << " |\n"
      << "| candidate features / selected (SHAF) | " << rep.candidates << " / "
      << rep.selection.selected << " (" << rep.selection.shaf << ") |\n"
      << "| " << (shipsTrees(rep) ? "shipped classifier (model.trees)" : "trees/ (model.trees)")
      << " | " << rep.trees.trees << " boosted trees, " << rep.trees.nodes << " nodes, on "
      << rep.trees.features << " features (the selected ones and the raw heights); test accuracy "
      << pct(rep.trees.test.accuracy()) << " |\n"
      << "| the paper's SVM | " << (shipsTrees(rep) ? "svm/" : "this folder (shipped)") << " |\n"
      << "| SVM | C-SVC RBF, C = " << rep.model.c << ", gamma = " << rep.model.gamma << " |\n"
      << "| support vectors | " << rep.model.support_vectors << " |\n"
      << "| first stage (prefilter.svm) | "
      << (rep.prefilter.calibration_windows > 0
              ? "linear; passes " + pct(rep.prefilter.recall) + " of " +
                    std::to_string(rep.prefilter.calibration_positives) +
                    " graspable calibration windows, rejects " + pct(rep.prefilter.rejected) +
                    " of " + std::to_string(rep.prefilter.calibration_windows)
              : std::string("none"))
      << " |\n"
      << "| SVM test accuracy / precision / recall / F1 | " << pct(rep.model.test.accuracy())
      << " / " << pct(rep.model.test.precision()) << " / " << pct(rep.model.test.recall()) << " / "
      << pct(rep.model.test.f1()) << " |\n"
      << "| raw-heights SVM test accuracy | " << pct(rep.raw_heights.test.accuracy()) << " |\n"
      << (rep.search_trees.nodes > 0
              ? "| search model's trees (" +
                    std::string(shipsTrees(rep) ? "search/" : "trees/search/") + ") | " +
                    std::to_string(rep.search_trees.trees) + " trees, " +
                    std::to_string(rep.search_trees.nodes) + " nodes" +
                    (rep.search_test_examples > 0 ? ", held-out full-search accuracy " +
                                                        pct(rep.search_test_trees_search.accuracy())
                                                  : std::string()) +
                    " |\n"
              : std::string())
      << "| search model" << (shipsTrees(rep) ? "'s SVM (svm/search/" : "'s SVM (search/")
      << ": tilted and narrowed hypotheses) | "
      << (rep.search_model.support_vectors > 0
              ? std::to_string(rep.search_selection.selected) + " features, " +
                    std::to_string(rep.search_model.support_vectors) + " support vectors, " +
                    std::to_string(rep.search_data.judged) + " full-search training windows" +
                    (rep.search_test_examples > 0
                         ? ", held-out full-search accuracy " +
                               pct(rep.search_test_search.accuracy()) + " (shipped model " +
                               pct(rep.search_test_shipped.accuracy()) + ")"
                         : std::string())
              : std::string("none"))
      << " |\n"
      << "| wall time | " << fixed(rep.minutes, 1) << " min |\n\n"
      << "Labels: the physics grasp judge (MuJoCo, src/sim/grasp_judge.cpp) executes the grasp the "
         "detector would output for each window, and perturbed copies of it; majority success => "
         "+1. The full evaluation is in report.md.\n";
  if (!man) throw std::runtime_error(out_dir + "/MANIFEST.md: cannot write");
}

}  // namespace

void writeReport(const PipelineReport& rep, const std::string& out_dir) {
  writePictures(rep, out_dir);
  std::ofstream md(out_dir + "/report.md");
  md << "# Training report: judge-labelled HAF/SHAF model\n\n"
     << "Produced by `" << rep.command_line << "` (profile `" << rep.params.profile << "`, seed "
     << rep.params.seed << ", " << fixed(rep.minutes, 1)
     << " min on this machine). Every number below is recomputed by that command.\n\n";
  writeData(md, rep);
  writeModel(md, rep);
  writeTable2(md, rep);
  writeTables345(md, rep);
  writeSearchModel(md, rep);
  writeBench(md, rep);
  if (!md) throw std::runtime_error(out_dir + "/report.md: cannot write");
  writeManifest(rep, out_dir);
}

}  // namespace training
}  // namespace haf_grasp
