// Training pipeline: augmentation, candidates, streamed F-score, raw-height features, judged
// examples, the quick end-to-end profile, and refusal of corrupt model folders.
#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/sim/scene.hpp"
#include "haf_grasp/training/pipeline.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

using namespace haf_grasp;
using namespace haf_grasp::training;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// 4x4 window with distinct values 0..15 (row-major) for the transforms.
std::vector<float> ramp(int w) {
  std::vector<float> v(static_cast<std::size_t>(w * w));
  for (int i = 0; i < w * w; ++i) v[static_cast<std::size_t>(i)] = static_cast<float>(i);
  return v;
}

// Two 4x4 windows: the ramp and a flat 1 cm, with the given labels.
Dataset rampAndFlat(int first_label, int second_label) {
  Dataset d;
  d.window = 4;
  d.heights = ramp(4);
  const std::vector<float> second(16, 0.01f);
  d.heights.insert(d.heights.end(), second.begin(), second.end());
  d.labels = {first_label, second_label};
  return d;
}

// Four single-object scenes, 2 rolls x 4 windows each, all windows among the protruding ones.
JudgedDatasetParameters singleObjectScenes() {
  JudgedDatasetParameters p;
  p.scenes = 4;
  p.mix = SceneMix{1, 0, 0, 0, 0};
  p.rolls_per_scene = 2;
  p.judged_per_roll = 4;
  p.focused_fraction = 1.0;
  return p;
}

}  // namespace

TEST(Augmentation, WindowTransformsByHand) {
  const std::vector<float> x = ramp(4);
  EXPECT_EQ(mirrorColumns(x, 4),
            (std::vector<float>{3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12}));
  EXPECT_EQ(mirrorRows(x, 4),
            (std::vector<float>{12, 13, 14, 15, 8, 9, 10, 11, 4, 5, 6, 7, 0, 1, 2, 3}));
  // Window centre between rows 1 and 2: keep 1 row each side => rows 1 and 2 survive.
  EXPECT_EQ(truncateRows(x, 4, 1),
            (std::vector<float>{0, 0, 0, 0, 4, 5, 6, 7, 8, 9, 10, 11, 0, 0, 0, 0}));
  EXPECT_EQ(invertHeights({0.0f, 0.5f, 0.125f}), (std::vector<float>{0.5f, 0.0f, 0.375f}));
}

TEST(Augmentation, CountsAndLabels) {
  const Dataset d = rampAndFlat(1, -1);
  AugmentParameters p;
  p.truncate_keep_rows = 1;
  const Dataset a = augment(d, p);
  // 2 originals, 3 mirrors, 2 scales, 1 truncation each; 1 inverted positive.
  ASSERT_EQ(a.size(), 2u * (1 + 3 + 2 + 1) + 1);
  EXPECT_EQ(a.labels[0], 1);
  EXPECT_EQ(a.labels[1], -1);
  EXPECT_EQ(a.labels.back(), -1);  // the inverted positive
  EXPECT_EQ(std::count(a.labels.begin(), a.labels.end(), 1), 7);
  // First scale (0.9) of the positive: example index 2 + 6 = 8.
  EXPECT_FLOAT_EQ(a.heights[8 * 16 + 5], 5.0f * 0.9f);
  // Inverted positive: max (15) - h.
  EXPECT_FLOAT_EQ(a.heights[(a.size() - 1) * 16 + 0], 15.0f);
  EXPECT_FLOAT_EQ(a.heights[(a.size() - 1) * 16 + 15], 0.0f);
}

TEST(Augmentation, SourceNamesTheOriginalOfEveryCopy) {
  const Dataset d = rampAndFlat(-1, 1);
  AugmentParameters p;
  p.truncate_keep_rows = 1;
  std::vector<int> source;
  const Dataset a = augment(d, p, &source);
  ASSERT_EQ(source.size(), a.size());
  // Originals 0, 1; then 3 mirrors, 2 scales, 1 truncation, each for 0 then 1; then the
  // inverted positive, which is example 1.
  const std::vector<int> expected{0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1};
  EXPECT_EQ(source, expected);
}

TEST(NeighbourAgreement, BinsByDistanceAndComparesLabels) {
  // Training: a flat window at 0 (+1) and one at 5 cm (-1). Mirrors change nothing here.
  Dataset train;
  train.window = 2;
  train.heights = {0, 0, 0, 0, 0.05f, 0.05f, 0.05f, 0.05f};
  train.labels = {1, -1};
  // Test: 1 mm from the first (+1: agrees), 3 mm from the second (+1: disagrees), and a
  // window 2.5 cm from both (RMS) whose nearest is the first (tie broken by the first found).
  Dataset test;
  test.window = 2;
  test.heights = {0.001f, 0.001f, 0.001f, 0.001f, 0.047f, 0.047f,
                  0.047f, 0.047f, 0.025f, 0.025f, 0.025f, 0.025f};
  test.labels = {1, 1, -1};
  const NeighbourAgreement nb = neighbourAgreement(train, test, {0.002, 0.004}, 2);
  ASSERT_EQ(nb.windows.size(), 3u);
  EXPECT_EQ(nb.windows, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(nb.agreeing, (std::vector<int>{1, 0, 0}));
  EXPECT_NEAR(nb.accuracy(), 1.0 / 3.0, 1e-12);
  EXPECT_THROW(neighbourAgreement(train, test, {0.004, 0.002}), std::invalid_argument);
}

TEST(TrainSvm, GroupedFoldsKeepCopiesOutOfTheirOwnTestFold) {
  // Labels are noise, and every row has an exact copy. Per-row folds put most copies in the
  // other folds, so a tight RBF memorises them and CV looks far better than chance; with the
  // copies grouped, CV sees only unseen rows and stays near 50 %.
  const int n = 200;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FeatureMatrix x(2 * n, 3);
  std::vector<int> y(2 * n), groups(2 * n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) x(i, c) = x(n + i, c) = u(rng);
    y[static_cast<std::size_t>(i)] = y[static_cast<std::size_t>(n + i)] = (rng() & 1) ? 1 : -1;
    groups[static_cast<std::size_t>(i)] = groups[static_cast<std::size_t>(n + i)] = i;
  }
  TrainParameters tp;
  tp.c_grid = {1024, 2048};
  tp.gamma_factors = {300};
  tp.folds = 4;
  tp.cv_examples = 2 * n;
  tp.threads = 2;
  const std::string dir = test::scratchDir("haf_grouped_cv");
  const TrainReport leaky = trainSvm(x, y, tp, dir + "/a.svm", dir + "/a.range");
  const TrainReport grouped = trainSvm(x, y, tp, dir + "/b.svm", dir + "/b.range", groups);
  EXPECT_GT(leaky.cv_accuracy, 0.65) << leaky.cv_accuracy;
  EXPECT_LT(grouped.cv_accuracy, 0.62) << grouped.cv_accuracy;
  EXPECT_THROW(trainSvm(x, y, tp, dir + "/c.svm", dir + "/c.range", std::vector<int>(3, 0)),
               std::invalid_argument);
}

TEST(Candidates, SeventyThousandDistinctWithShaf) {
  CandidateParameters p;
  p.count = 70000;
  p.shaf_fraction = 0.05;
  const std::vector<Feature> c = generateCandidates(p, 1);
  ASSERT_GE(c.size(), 70000u);
  int shaf = 0;
  std::set<std::string> keys;
  for (const Feature& f : c) {
    shaf += f.type == Feature::Type::kShaf;
    std::ostringstream k;
    FeatureSet(14, {f}).write(k);
    keys.insert(k.str());
  }
  EXPECT_EQ(keys.size(), c.size());
  EXPECT_GT(shaf, 1000);
  int regions[5] = {0, 0, 0, 0, 0};
  for (const Feature& f : c)
    if (f.type == Feature::Type::kHaf) ++regions[f.regions.size()];
  EXPECT_GT(regions[2], 1000);
  EXPECT_GT(regions[3], 1000);
  EXPECT_GT(regions[4], 1000);
}

TEST(FScore, StreamedEqualsMatrixVersionForAnyThreadCount) {
  Dataset d;
  d.window = 14;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 0.1f);
  for (int i = 0; i < 60; ++i) {
    for (int k = 0; k < 196; ++k)
      d.heights.push_back(u(rng) + (i % 2 ? 0.02f * (k % 14 > 4 && k % 14 < 9) : 0.0f));
    d.labels.push_back(i % 2 ? 1 : -1);
  }
  CandidateParameters cp;
  cp.count = 500;
  const FeatureSet set(14, generateCandidates(cp, 3));
  const std::vector<double> ref = fScores(computeFeatures(d, set), d.labels);
  const std::vector<double> one = fScores(d, set, 1), three = fScores(d, set, 3);
  ASSERT_EQ(one.size(), ref.size());
  for (std::size_t j = 0; j < ref.size(); ++j) {
    EXPECT_NEAR(one[j], ref[j], 1e-6 * std::max(1.0, ref[j])) << j;
    EXPECT_EQ(one[j], three[j]) << j;  // bit-identical: same summation order
  }
}

TEST(RawHeights, FeatureIsTheCellHeight) {
  const FeatureSet raw = rawHeightFeatures(14);
  ASSERT_EQ(raw.size(), 196);
  GridMatrix g(14, 14);
  for (int r = 0; r < 14; ++r)
    for (int c = 0; c < 14; ++c) g(r, c) = 0.001f * (r * 14 + c);
  AccumulatedGrid ah;
  ah.compute(g);
  std::vector<double> v(196);
  raw.evaluate(ah, 0, 0, v.data());
  for (int i = 0; i < 196; ++i) EXPECT_NEAR(v[static_cast<std::size_t>(i)], 0.001 * i, 1e-6) << i;
}

// A 3 cm object across the centre rows 6-7, cols 4-9, and a 5 cm block under the right finger
// (row 6, col 11): the shape features by hand (centre C = rows 6-7 x cols 5-8, fingers
// L = rows 5-8 x cols 1-3, R = rows 5-8 x cols 10-12, band B = rows 6-7 x cols 3-10).
TEST(WindowShape, FeaturesByHand) {
  const FeatureSet shape = windowShapeFeatures(14);
  ASSERT_EQ(shape.size(), 4 * 14 + 2 * 14 + 9 + 196);
  GridMatrix g = GridMatrix::Zero(14, 14);
  g.block(6, 4, 2, 6).setConstant(0.03f);
  g(6, 11) = 0.05f;
  AccumulatedGrid ah(g);
  std::vector<double> v(static_cast<std::size_t>(shape.size()));
  shape.evaluate(ah, 0, 0, v.data());
  auto at = [&v](int i) { return v[static_cast<std::size_t>(i)]; };
  // Per column c: rows 6-7, 5-8, 4-9 (3 c .. 3 c + 2), then all rows (42 + c).
  EXPECT_NEAR(at(3 * 4), 0.03, 1e-6);     // column 4, rows 6-7
  EXPECT_NEAR(at(3 * 3 + 2), 0.0, 1e-6);  // column 3, rows 4-9
  EXPECT_NEAR(at(3 * 11), 0.05, 1e-6);    // column 11, rows 6-7
  EXPECT_NEAR(at(42 + 11), 0.05, 1e-6);   // column 11, all rows
  // Per row r: cols 3-10 (56 + 2 r), all cols (57 + 2 r).
  EXPECT_NEAR(at(56 + 2 * 6), 0.03, 1e-6);
  EXPECT_NEAR(at(57 + 2 * 6), 0.05, 1e-6);
  EXPECT_NEAR(at(57 + 2 * 5), 0.0, 1e-6);
  // L, R, C, B, max(L, R), C - max(L, R), B - max(L, R), C - L, C - R.
  const double expected[9] = {0.0, 0.05, 0.03, 0.03, 0.05, -0.02, -0.02, 0.03, -0.02};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(at(84 + i), expected[i], 1e-6) << i;
  // Heights relative to the mean of the centre 2 x 2 (0.03): cell (0, 0) and cell (6, 11).
  EXPECT_NEAR(at(93), -0.03, 1e-6);
  EXPECT_NEAR(at(93 + 6 * 14 + 11), 0.02, 1e-6);
  EXPECT_THROW(windowShapeFeatures(7), std::invalid_argument);
}

TEST(JudgedDataset, DeterministicAndThreadIndependent) {
  JudgedDatasetParameters p;
  p.scenes = 3;
  p.rolls_per_scene = 1;
  p.judged_per_roll = 3;
  p.votes = 3;
  p.threads = 1;
  const sim::ObjectSet objects = sim::ObjectSet::fromSpec("procedural:box,cylinder");
  const JudgedDataset a = generateJudgedDataset(objects, nullptr, p, 5);
  p.threads = 3;
  const JudgedDataset b = generateJudgedDataset(objects, nullptr, p, 5);
  ASSERT_GT(a.data.size(), 0u);
  EXPECT_EQ(a.data.labels, b.data.labels);
  EXPECT_EQ(a.data.heights, b.data.heights);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.consistent, b.consistent);
  EXPECT_EQ(a.success_votes, b.success_votes);
  ASSERT_EQ(a.data.heights.size(), a.data.size() * 196);
  ASSERT_EQ(a.success_votes.size(), a.data.size());
  EXPECT_EQ(a.votes, 3);
  // Majority of 3 votes; unanimous = 0 or 3 successes.
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    EXPECT_EQ(a.data.labels[i] > 0, a.success_votes[i] >= 2) << i;
    EXPECT_EQ(a.consistent[i] == 1, a.success_votes[i] == 0 || a.success_votes[i] == 3) << i;
  }
}

// Stretched meshes: a single-object scene of one 6 x 6 x 6 cm box "mesh", stretched per axis by
// factors in [0.6, 1.4]: the same cloud for the same seed, another footprint than the box's own,
// and within the stretch bounds (the box lies on a face: its top at 6 cm x [0.6, 1.4]).
TEST(JudgedDataset, MeshScaleStretchesTheMeshesOfTheScenes) {
  sim::ObjectSet meshes;
  meshes.models = {std::make_shared<const sim::ObjectModel>(
      sim::makeBoxModel("cube", Eigen::Vector3d::Constant(0.03), 0.2))};
  JudgedDatasetParameters p;
  p.mesh_fraction = 1.0;
  p.mix = SceneMix{1, 0, 0, 0, 0};
  p.threads = 1;
  const sim::ObjectSet procedural = sim::ObjectSet::fromSpec("procedural:box");
  auto top = [](const std::vector<Eigen::Vector3f>& c) {
    float z = 0;
    for (const auto& v : c) z = std::max(z, v.z());
    return z;
  };
  const auto plain = sceneClouds(procedural, &meshes, p, 9, 0, 3);
  p.mesh_scale = 0.4;
  const auto a = sceneClouds(procedural, &meshes, p, 9, 0, 3);
  const auto b = sceneClouds(procedural, &meshes, p, 9, 0, 3);
  ASSERT_EQ(a.size(), 3u);
  int differ = 0;
  for (std::size_t s = 0; s < a.size(); ++s) {
    ASSERT_FALSE(a[s].empty()) << s;
    EXPECT_EQ(a[s], b[s]) << s;
    EXPECT_NEAR(top(plain[s]), 0.06, 0.004) << s;
    EXPECT_GT(top(a[s]), 0.06 * 0.6 - 0.004) << s;
    EXPECT_LT(top(a[s]), 0.06 * 1.4 + 0.004) << s;
    differ += std::abs(top(a[s]) - top(plain[s])) > 0.004;
  }
  EXPECT_GE(differ, 2);
}

TEST(JudgedDataset, VotesAreTheMajorityOfPerturbedJudgements) {
  // A 5 x 8 x 6 cm box standing at (0.1, 0.05); closing along x across its 5 cm side, centre
  // 2 cm below its top. Opened to 7 cm (1 cm clearance per side), +-2 mm and +-3 deg cannot
  // bring a finger onto the box (3 deg turns a finger at 3.5 cm by 1.8 mm): all 9 votes lift
  // it. Opened to 5.2 cm (1 mm per side) the grasp as given still lifts it, but shifts of up to
  // 2 mm put a finger on the top in about half the copies: split votes.
  sim::Scene scene;
  sim::SceneObject box;
  box.model = std::make_shared<const sim::ObjectModel>(
      sim::makeBoxModel("box", Eigen::Vector3d(0.025, 0.04, 0.03), 0.15));
  box.pose.translation() = Eigen::Vector3d(0.1, 0.05, 0.03);
  scene.objects.push_back(box);
  JudgedDatasetParameters p;
  p.votes = 9;
  const sim::GraspJudge judge(p.gripper, p.judge);
  Grasp g;
  g.center = Eigen::Vector3d(0.1, 0.05, 0.04);
  g.closing = Eigen::Vector3d(1, 0, 0);
  g.opening_width = 0.07;
  sim::Rng rng(5);
  const VoteResult clear = judgeWithVotes(scene, g, p, judge, rng);
  EXPECT_EQ(clear.nominal, sim::GraspOutcome::kSuccess);
  EXPECT_EQ(clear.successes, 9);
  EXPECT_TRUE(clear.unanimous());
  EXPECT_EQ(clear.label(), 1);
  g.opening_width = 0.052;
  const VoteResult marginal = judgeWithVotes(scene, g, p, judge, rng);
  EXPECT_EQ(marginal.nominal, sim::GraspOutcome::kSuccess);
  EXPECT_GT(marginal.successes, 0);
  EXPECT_LT(marginal.successes, 9);
  EXPECT_FALSE(marginal.unanimous());
  EXPECT_EQ(marginal.label(), marginal.successes >= 5 ? 1 : -1);
  // The majority rule by hand.
  EXPECT_EQ((VoteResult{sim::GraspOutcome::kSuccess, 1, 3}).label(), -1);
  EXPECT_EQ((VoteResult{sim::GraspOutcome::kEmpty, 2, 3}).label(), 1);
  EXPECT_TRUE((VoteResult{sim::GraspOutcome::kEmpty, 0, 3}).unanimous());
}

TEST(JudgedDataset, PerturbationsStayWithinTheirBounds) {
  Grasp g;
  g.center = Eigen::Vector3d(0.1, 0.2, 0.3);
  g.approach = Eigen::Vector3d(0, 0, -1);
  g.closing = Eigen::Vector3d(1, 0, 0);
  sim::Rng rng(9);
  double max_shift = 0, max_angle = 0;
  for (int i = 0; i < 2000; ++i) {
    const Grasp q = perturbed(g, 0.002, 0.0524, rng);
    max_shift = std::max(max_shift, (q.center - g.center).cwiseAbs().maxCoeff());
    max_angle = std::max(max_angle, std::acos(std::clamp(q.approach.dot(g.approach), -1.0, 1.0)));
    EXPECT_NEAR(q.approach.dot(q.closing), 0.0, 1e-12);
    EXPECT_NEAR(q.closing.norm(), 1.0, 1e-12);
  }
  EXPECT_LE(max_shift, 0.002);
  EXPECT_GT(max_shift, 0.0019);         // the whole range is used
  EXPECT_LE(max_angle, 0.0524 + 1e-9);  // tilt of the approach
  EXPECT_GT(max_angle, 0.05);
}

TEST(JudgedDataset, EvenOrZeroVotesAreRefused) {
  JudgedDatasetParameters p;
  p.scenes = 1;
  const sim::ObjectSet objects = sim::ObjectSet::fromSpec("procedural:box");
  for (int v : {0, 2, 4}) {
    p.votes = v;
    EXPECT_THROW(generateJudgedDataset(objects, nullptr, p, 1), std::invalid_argument) << v;
  }
}

TEST(JudgedDataset, SearchHypothesesAreTheFullSearchWithoutTheVerticalOpenOne) {
  JudgedDatasetParameters p;  // tilts 0, 20, 40 deg x widths 1, 1/2, 1/3
  const std::vector<Hypothesis> h = searchHypotheses(p);
  ASSERT_EQ(h.size(), 8u);
  for (const Hypothesis& x : h) EXPECT_TRUE(x.tilt > 0.0 || x.width_fraction < 1.0);
  p.search_tilts = {0.0};
  p.search_widths = {1.0};
  EXPECT_TRUE(searchHypotheses(p).empty());
}

TEST(JudgedDataset, WindowGraspOfATiltedNarrowedHypothesis) {
  // A flat 30 x 30 cm plate 5 cm high; roll 90 deg (closing along table y), tilt 20 deg about
  // the closing axis, half the 8 cm opening: approach (-+sin 20, 0, -cos 20), 4 cm opening, the
  // fingers 2 cm either side of the centre along y.
  std::vector<Eigen::Vector3f> pts;
  for (int i = -60; i <= 60; ++i)
    for (int j = -60; j <= 60; ++j) pts.emplace_back(0.0025f * i, 0.0025f * j, 0.05f);
  SearchArea area;
  area.size = Eigen::Vector2d(0.3, 0.3);
  area.zmax = 0.05;
  const double deg = kPi / 180.0;
  const Hypothesis h{90 * deg, 20 * deg, 0.5};
  const WindowGrid grid = buildWindowGrid(pts, area, h, WindowGridParameters());
  ASSERT_FALSE(grid.windows.empty());
  const Window& win = grid.windows[grid.windows.size() / 2];
  const Grasp g = windowGrasp(grid, win, h, 0.08);
  EXPECT_NEAR(std::abs(g.approach.x()), std::sin(20 * deg), 1e-9);
  EXPECT_NEAR(g.approach.y(), 0.0, 1e-9);
  EXPECT_NEAR(g.approach.z(), -std::cos(20 * deg), 1e-9);
  EXPECT_NEAR(g.closing.x(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(g.closing.y()), 1.0, 1e-9);
  EXPECT_NEAR(g.closing.z(), 0.0, 1e-9);
  EXPECT_NEAR(g.opening_width, 0.04, 1e-12);
  EXPECT_NEAR(g.tilt, 20 * deg, 1e-12);
  EXPECT_DOUBLE_EQ(g.width_fraction, 0.5);
  EXPECT_TRUE(g.center.isApprox(win.center));
  EXPECT_NEAR((g.finger_points[1] - g.finger_points[0]).norm(), 0.04, 1e-12);
  // Vertical and fully open: the exact axes of the vertical-only datasets.
  const Hypothesis v{0.3, 0.0, 1.0};
  const WindowGrid vg = buildWindowGrid(pts, area, v, WindowGridParameters());
  ASSERT_FALSE(vg.windows.empty());
  const Grasp gv = windowGrasp(vg, vg.windows.front(), v, 0.08);
  EXPECT_EQ(gv.approach, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(gv.closing, Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0));
  EXPECT_DOUBLE_EQ(gv.opening_width, 0.08);
}

TEST(JudgedDataset, NarrowedSearchGraspsAreJudgedAtTheirOpening) {
  // The scene of SmallBoxCentredIsPositiveWideBoxIsNot (a 5 x 5 cm box, fully open grasps
  // succeed). Every roll at a third of the 8 cm opening (2.7 cm < 5 cm): no grasp can close
  // around the box, so no window may be a success; the narrowed grid also changes the heights.
  JudgedDatasetParameters p = singleObjectScenes();
  sim::ObjectSet small;
  small.models = {std::make_shared<const sim::ObjectModel>(
      sim::makeBoxModel("small", Eigen::Vector3d(0.025, 0.025, 0.04), 0.2))};
  const JudgedDataset open = generateJudgedDataset(small, nullptr, p, 11);
  p.search_fraction = 1.0;
  p.search_tilts = {0.0};
  p.search_widths = {1.0 / 3.0};
  const JudgedDataset narrow = generateJudgedDataset(small, nullptr, p, 11);
  ASSERT_GT(open.data.positives(), 0);
  ASSERT_GT(narrow.data.size(), 0u);
  EXPECT_EQ(narrow.data.positives(), 0);
  EXPECT_NE(narrow.data.heights, open.data.heights);
}

TEST(JudgedDataset, BadSearchParametersAreRefused) {
  const sim::ObjectSet objects = sim::ObjectSet::fromSpec("procedural:box");
  auto refused = [&](const JudgedDatasetParameters& p) {
    EXPECT_THROW(generateJudgedDataset(objects, nullptr, p, 1), std::invalid_argument);
  };
  JudgedDatasetParameters base;
  base.scenes = 1;
  JudgedDatasetParameters p = base;
  p.search_fraction = 1.5;
  refused(p);
  p = base;
  p.search_fraction = -0.1;
  refused(p);
  p = base;
  p.search_tilts = {kPi / 2};
  refused(p);
  p = base;
  p.search_widths = {0.0};
  refused(p);
  p = base;
  p.search_fraction = 0.5;  // nothing but the vertical, fully open hypothesis to draw
  p.search_tilts = {0.0};
  p.search_widths = {1.0};
  refused(p);
}

TEST(JudgedDataset, HardCaseScenesAreTaggedAndWideBoxesNeverSucceed) {
  // Every scene a hard case: each example carries its case; the case decides the scene type
  // (small object on a box: stacked; basket wall: basket; the others: a single object); a box
  // wider than the opening in both directions is never grasped.
  JudgedDatasetParameters p;
  p.scenes = 12;
  p.rolls_per_scene = 1;
  p.judged_per_roll = 2;
  p.hard_case_fraction = 1.0;
  p.min_objects = 2;
  p.max_objects = 3;
  const JudgedDataset d =
      generateJudgedDataset(sim::ObjectSet::fromSpec("procedural"), nullptr, p, 21);
  ASSERT_GT(d.data.size(), 0u);
  ASSERT_EQ(d.hard_case.size(), d.data.size());
  std::set<int> seen;
  for (std::size_t i = 0; i < d.data.size(); ++i) {
    const auto c = static_cast<HardCase>(d.hard_case[i]);
    seen.insert(d.hard_case[i]);
    EXPECT_NE(c, HardCase::kNone);
    const auto t = static_cast<sim::SceneType>(d.scene_type[i]);
    if (c == HardCase::kSmallOnBox)
      EXPECT_EQ(t, sim::SceneType::kStacked);
    else if (c == HardCase::kBasketWall)
      EXPECT_EQ(t, sim::SceneType::kBasket);
    else
      EXPECT_EQ(t, sim::SceneType::kSingle);
    if (c == HardCase::kWiderThanOpening) {
      EXPECT_LT(d.data.labels[i], 0) << i;
    }
  }
  EXPECT_GE(seen.size(), 4u);
  // Off (the default): no example is a hard case.
  p.hard_case_fraction = 0.0;
  p.scenes = 3;
  const JudgedDataset n =
      generateJudgedDataset(sim::ObjectSet::fromSpec("procedural"), nullptr, p, 21);
  for (auto c : n.hard_case) EXPECT_EQ(c, 0);
}

TEST(JudgedDataset, SmallBoxCentredIsPositiveWideBoxIsNot) {
  // A single scene of one small box: windows on its top (centre protruding, fingers clear it)
  // must include judge successes; with a box wider than the gripper everywhere, none.
  const JudgedDatasetParameters p = singleObjectScenes();
  sim::ObjectSet small, wide;
  auto box = [](const std::string& n, double hx, double hy, double hz, double m) {
    return std::make_shared<const sim::ObjectModel>(
        sim::makeBoxModel(n, Eigen::Vector3d(hx, hy, hz), m));
  };
  small.models = {box("small", 0.025, 0.025, 0.04, 0.2)};
  wide.models = {box("wide", 0.09, 0.09, 0.03, 0.3)};
  const JudgedDataset s = generateJudgedDataset(small, nullptr, p, 11);
  const JudgedDataset w = generateJudgedDataset(wide, nullptr, p, 11);
  ASSERT_GT(s.data.size(), 0u);
  ASSERT_GT(w.data.size(), 0u);
  EXPECT_GT(s.data.positives(), 0);
  EXPECT_EQ(w.data.positives(), 0);
}

// Windows on a lone 5 cm box: a window's centre is anywhere on the box's top (1 cm grid), up to
// 2 cm off its middle; more than 1.5 cm off along the closing axis and a finger (1.5 cm
// clearance per side) lands on the box. Centred, the grasp closes across the box. The same seed
// draws the same windows (the votes' draws do not depend on the outcomes), so centred labels must
// give more successes, with the same heights.
TEST(JudgedDataset, CentredLabelsJudgeTheGraspAsTheDetectorReturnsIt) {
  JudgedDatasetParameters p = singleObjectScenes();
  p.scenes = 6;
  p.judged_per_roll = 6;
  sim::ObjectSet small;
  small.models = {std::make_shared<const sim::ObjectModel>(
      sim::makeBoxModel("small", Eigen::Vector3d(0.025, 0.025, 0.04), 0.2))};
  const JudgedDataset window = generateJudgedDataset(small, nullptr, p, 11);
  p.centred_labels = true;
  const JudgedDataset centred = generateJudgedDataset(small, nullptr, p, 11);
  ASSERT_GT(window.data.size(), 0u);
  EXPECT_EQ(centred.data.heights, window.data.heights);
  EXPECT_GT(centred.data.positives(), window.data.positives());
}

TEST(Pipeline, QuickProfileBeatsChanceAndShipsALoadableModel) {
  const std::string out = test::scratchDir("haf_quick_model"),
                    work = test::scratchDir("haf_quick_work");
  PipelineParameters p = PipelineParameters::quick();
  p.seed = 3;
  p.bench_rounds = 1;
  p.trees_all_windows = true;     // full()'s trees: every unanimous window, class-weighted
  p.trees_shape_features = true;  // and the window-shape features (not the search model's)
  std::ostringstream log;
  const PipelineReport r = runPipeline(p, out, work, "training_test", log);
  EXPECT_GE(r.candidates, 70000);
  EXPECT_GT(r.test_examples, 20);
  EXPECT_GT(r.train_examples_augmented, r.train_examples_balanced);
  // Balanced test split: chance is 50 %.
  EXPECT_GT(r.model.test.accuracy(), 0.65) << log.str();
  EXPECT_EQ(static_cast<int>(r.by_feature_count.size()), static_cast<int>(p.feature_counts.size()));
  // The detector's first stage: fitted on detection windows, calibrated to pass 99.9 % of the
  // windows the model calls graspable, and rejecting some of the rest (the quick model calls
  // a quarter of them graspable and is a weak target; the shipped one is checked on real
  // clouds in grasp_detector_test).
  EXPECT_GT(r.prefilter.calibration_positives, 20);
  EXPECT_GE(r.prefilter.recall, p.prefilter.keep_recall);
  EXPECT_GT(r.prefilter.rejected, 0.05);
  // The shipped folder: the paper's SVM and its first stage; the boosted trees on the selected
  // features and the raw heights in trees/.
  for (const char* f :
       {"features.txt", "range.txt", "model.svm", "prefilter.svm", "trees/features.txt",
        "trees/model.trees", "MANIFEST.md", "report.md", "report_top20_features.png",
        "report_accuracy_vs_features.png", "report_bench_gsr.png"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(out + "/model.trees"));
  EXPECT_GT(r.trees.test.accuracy(), 0.65) << log.str();
  EXPECT_EQ(r.trees.features, p.features + 196 + 289);
  EXPECT_EQ(FeatureSet::load(out + "/trees/features.txt").size(), p.features + 196 + 289);
  EXPECT_EQ(r.trees_no_shape.features, p.features + 196);
  EXPECT_GT(r.trees_no_shape.nodes, 0);
  EXPECT_EQ(r.trees.trees, p.boosting.trees);
  // Every unanimous window, augmented (each at least 7 rows: itself, 3 mirror images, 2 height
  // scales, 1 truncation), not the SVM's balanced subsample.
  EXPECT_GE(r.trees.train_examples, 7 * r.train_data.unanimous);
  EXPECT_GT(r.trees.train_examples, r.train_examples_augmented);
  EXPECT_GT(r.trees_haf.nodes, 0);
  EXPECT_GT(r.trees_raw.nodes, 0);
  const std::string manifest = readAll(out + "/MANIFEST.md");
  EXPECT_NE(manifest.find("support vectors | " + std::to_string(r.model.support_vectors)),
            std::string::npos);
  EXPECT_NE(manifest.find(std::to_string(r.trees.trees) + " boosted trees, " +
                          std::to_string(r.trees.nodes) + " nodes"),
            std::string::npos)
      << manifest;
  // haf-top, haf-full, the trees' top, raw heights, highest, random x single, pile, packed.
  ASSERT_EQ(r.bench.size(), 18u);
  EXPECT_EQ(r.bench[0].method, "haf-top");
  EXPECT_EQ(r.bench[1].method, "haf-full");
  EXPECT_EQ(r.bench[2].method, "trees-top");
  // The report names the hard cases and the votes.
  const std::string report = readAll(out + "/report.md");
  for (const char* s : {"bowl rim", "box edge", "flat object on the table", "small object on a box",
                        "next to a basket wall", "wider than the opening", "judged 3 times",
                        "Table 2", "Tables 3/4", "Table 5", "Section 5.2", "haf-full",
                        "Gradient-boosted trees", "raw 14x14 heights, trees"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
  EXPECT_GT(r.train_data.judge_calls, r.train_data.judged);
  // The full-search scenes: judged, the search model trained on them into search/, both
  // models scored on the held-out ones, all named in the report.
  EXPECT_GT(r.search_data.judged, 0);
  EXPECT_GT(r.search_test_data.judged, 0);
  EXPECT_NE(report.find("Full-search windows: " + std::to_string(r.search_data.judged)),
            std::string::npos);
  EXPECT_GT(r.search_model.support_vectors, 0);
  EXPECT_EQ(r.search_selection.selected, p.features);
  for (const char* f : {"search/features.txt", "search/range.txt", "search/model.svm",
                        "trees/search/features.txt", "trees/search/model.trees"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_GT(r.search_trees.nodes, 0);
  EXPECT_EQ(r.search_trees.features, p.features + 196);
  EXPECT_EQ(r.search_test_trees_search.tp + r.search_test_trees_search.fp +
                r.search_test_trees_search.tn + r.search_test_trees_search.fn,
            r.search_test_examples);
  EXPECT_NE(report.find("## Search model"), std::string::npos);
  EXPECT_GT(r.search_test_examples, 0);
  EXPECT_EQ(r.search_test_search.tp + r.search_test_search.fp + r.search_test_search.tn +
                r.search_test_search.fn,
            r.search_test_examples);
  // The detector loads the trained folder and finds grasps on the project's demo scene.
  // So does it the trees' folder.
  const auto cloud = loadCloud(std::string(HAF_SOURCE_DIR) + "/data/demo/synthetic_scene.pcd");
  for (const std::string& dir : {out, out + "/trees"}) {
    const GraspDetector det = GraspDetector::fromModelDir(dir, DetectorParameters::top());
    EXPECT_EQ(det.features().size(), p.features + (dir == out ? 0 : 196 + 289)) << dir;
    ASSERT_NE(det.searchFeatures(), nullptr) << dir;
    EXPECT_FALSE(det.detect(cloud).grasps.empty()) << dir;
  }
}

namespace {

// A scratch copy (scratch/name) of the model files `files` of the folder `src`.
std::string copyModelFiles(const std::string& src, const std::string& scratch,
                           const std::string& name, std::initializer_list<const char*> files) {
  const std::string dir = test::scratchDir(scratch) + "/" + name;
  std::filesystem::create_directories(dir);
  for (const char* f : files)
    std::filesystem::copy_file(src + "/" + f, dir + "/" + f,
                               std::filesystem::copy_options::overwrite_existing);
  return dir;
}

// What fromModelDir throws for the folder, or "no error".
std::string modelFolderError(const std::string& dir) {
  try {
    GraspDetector::fromModelDir(dir, DetectorParameters::top());
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

}  // namespace

TEST(ModelFolder, CorruptOrMismatchedTreesAreRefusedNamingTheFile) {
  const std::string src = std::string(HAF_SOURCE_DIR) + "/data/model";  // the shipped trees
  auto copyModel = [&](const std::string& name) {
    return copyModelFiles(src, "haf_bad_trees", name, {"features.txt", "model.trees"});
  };
  auto error = modelFolderError;
  EXPECT_EQ(error(copyModel("intact")), "no error");
  {  // Truncated in the middle of a tree.
    const std::string dir = copyModel("truncated_trees");
    const std::string text = readAll(dir + "/model.trees");
    std::ofstream(dir + "/model.trees") << text.substr(0, text.size() / 2);
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/model.trees"), std::string::npos) << e;
  }
  {  // Features of another model (the raw-height set alone has 196 features).
    const std::string dir = copyModel("other_features");
    rawHeightFeatures(14).save(dir + "/features.txt");
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/model.trees"), std::string::npos) << e;
    EXPECT_NE(e.find("features, the feature file 196"), std::string::npos) << e;
  }
}

TEST(ModelFolder, CorruptOrMismatchedFilesAreRefusedNamingTheFile) {
  const std::string src = std::string(HAF_SOURCE_DIR) + "/data/model/svm";  // the SVM
  auto copyModel = [&](const std::string& name) {
    return copyModelFiles(src, "haf_bad_model", name, {"features.txt", "range.txt", "model.svm"});
  };
  auto error = modelFolderError;
  {  // Feature file truncated by two features: count no longer matches the range file.
    const std::string dir = copyModel("short_features");
    std::string text = readAll(dir + "/features.txt");
    for (int k = 0; k < 2; ++k) text.erase(text.find_last_of('\n', text.size() - 2) + 1);
    std::ofstream(dir + "/features.txt") << text;
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/range.txt"), std::string::npos) << e;
    EXPECT_NE(e.find("mismatched model"), std::string::npos) << e;
  }
  {  // NaN in the range file.
    const std::string dir = copyModel("nan_range");
    std::string text = readAll(dir + "/range.txt");
    const auto line3 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;
    text.replace(line3, text.find('\n', line3) - line3, "1 nan 1");
    std::ofstream(dir + "/range.txt") << text;
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/range.txt"), std::string::npos) << e;
  }
  {  // Model truncated in the middle of its support vectors.
    const std::string dir = copyModel("truncated_model");
    const std::string text = readAll(dir + "/model.svm");
    std::ofstream(dir + "/model.svm") << text.substr(0, text.size() / 2);
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/model.svm"), std::string::npos) << e;
  }
  {  // Features of another model (the raw-height set has 196 features).
    const std::string dir = copyModel("other_features");
    rawHeightFeatures(14).save(dir + "/features.txt");
    const std::string e = error(dir);
    EXPECT_NE(e.find("mismatched model"), std::string::npos) << e;
  }
  {  // The first stage truncated: refused, unless the prefilter is switched off.
    const std::string dir = copyModel("truncated_prefilter");
    const std::string text = readAll(src + "/prefilter.svm");
    std::ofstream(dir + "/prefilter.svm") << text.substr(0, text.find("SV\n"));
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/prefilter.svm"), std::string::npos) << e;
    DetectorParameters off = DetectorParameters::top();
    off.use_prefilter = false;
    EXPECT_NO_THROW(GraspDetector::fromModelDir(dir, off));
  }
  {  // A first stage for another feature count (3 weights for a 100-feature model).
    const std::string dir = copyModel("other_prefilter");
    std::ofstream(dir + "/prefilter.svm")
        << "svm_type c_svc\nkernel_type linear\nnr_class 2\ntotal_sv 1\nrho 0\n"
           "label 1 -1\nnr_sv 1 0\nSV\n1 1:0.5 2:0.5 300:1\n";
    const std::string e = error(dir);
    EXPECT_NE(e.find(dir + "/prefilter.svm"), std::string::npos) << e;
  }
}

TEST(TrainPrefilter, RecoversALinearDecisionAndPassesEveryPositive) {
  // Full "model": d(x) = x0 + 0.5 x1 - 0.2 on features in [-1, 1] (identity scaling). The fit
  // is exact up to a 1e-6 ridge (no clipping with clip = 10), so the stage's score is d; the
  // threshold is the smallest positive calibration value, and every window with d above it passes.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 4000;
  FeatureMatrix x(n, 2);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = u(rng);
    x(i, 1) = u(rng);
    d[i] = x(i, 0) + 0.5 * x(i, 1) - 0.2;
  }
  const RangeScaler identity(-1, 1, {-1, -1}, {1, 1});
  const std::string dir = test::scratchDir("haf_prefilter");
  identity.save(dir + "/range.txt");
  PrefilterParameters pp;
  pp.clip = 10.0;
  pp.keep_recall = 1.0;
  const PrefilterReport rep = trainPrefilter(x, d, identity, pp, dir + "/prefilter.svm");
  EXPECT_EQ(rep.train_rows, n / 2);
  EXPECT_EQ(rep.calibration_windows, n / 2);
  EXPECT_DOUBLE_EQ(rep.recall, 1.0);
  EXPECT_GT(rep.threshold, -1e-5);
  EXPECT_LT(rep.threshold, 0.01);  // 2 000 windows: the smallest positive d is close to 0
  // P(d <= 0) = P(x0 <= 0.2 - 0.5 x1) = E[(1.2 - 0.5 x1) / 2] = 0.6 for uniform x0, x1 in [-1, 1].
  EXPECT_NEAR(rep.rejected, 0.6, 0.03);
  const SvmClassifier stage(dir + "/prefilter.svm", dir + "/range.txt", 2);
  FeatureMatrix probe(3, 2);
  probe << 0.5, 0.0, -0.5, 0.2, 0.9, -0.9;
  Eigen::VectorXd out;
  stage.decide(probe, out);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(out[i], probe(i, 0) + 0.5 * probe(i, 1) - 0.2 - rep.threshold, 1e-5)
        << i;  // tiny ridge
  // keep_recall 0.99: the threshold moves up past 1 % of the graspable calibration windows.
  pp.keep_recall = 0.99;
  const PrefilterReport looser = trainPrefilter(x, d, identity, pp, dir + "/looser.svm");
  EXPECT_GE(looser.recall, 0.99);
  EXPECT_LT(looser.recall, 0.995);
  EXPECT_GT(looser.threshold, rep.threshold);
  EXPECT_GT(looser.rejected, rep.rejected);
  // Nothing graspable: nothing to learn, said so.
  EXPECT_THROW(
      trainPrefilter(x, Eigen::VectorXd::Constant(n, -1.0), identity, pp, dir + "/none.svm"),
      std::runtime_error);
}
