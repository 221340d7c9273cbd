#include "haf_grasp/core/features.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <sstream>

using namespace haf_grasp;

namespace {

// 4 x 4 window:      col 0 1 2 3
GridMatrix grid4() {  // row 0
  GridMatrix h(4, 4);
  h << 0, 1, 1, 0,  //
      0, 3, 3, 0,   //
      0, 3, 3, 0,   //
      0, 1, 1, 0;
  return h;
}

Feature haf(std::vector<Rect> r, std::vector<double> w) {
  return Feature{Feature::Type::kHaf, std::move(r), std::move(w)};
}

Feature shaf(Rect a, Rect g, Rect b) {
  Feature f;
  f.type = Feature::Type::kShaf;
  f.regions = {a, g, b};
  return f;
}

Feature maxOf(std::vector<Rect> r, std::vector<double> w) {
  return Feature{Feature::Type::kMax, std::move(r), std::move(w)};
}

}  // namespace

TEST(Features, MaxIsTheHighestPlusCellMinusTheHighestMinusCell) {
  // grid4: row 0 is 0 1 1 0, the centre 2 x 2 is 3, column 0 is 0.
  FeatureSet set(4, {maxOf({{0, 0, 0, 3}}, {1.0}),  // row 0: 1
                     maxOf({{1, 1, 2, 2}, {0, 0, 0, 3}, {3, 0, 3, 3}}, {1.0, -1.0, -1.0}),  // 3 - 1
                     maxOf({{0, 0, 3, 0}}, {1.0}),                                          // 0
                     maxOf({{0, 0, 0, 0}, {1, 1, 1, 1}}, {1.0, 1.0}),     // union: 3
                     maxOf({{0, 0, 3, 0}, {1, 2, 2, 3}}, {1.0, -1.0})});  // 0 - 3
  AccumulatedGrid ah(grid4());
  double v[5];
  set.evaluate(ah, 0, 0, v);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 2.0);
  EXPECT_DOUBLE_EQ(v[2], 0.0);
  EXPECT_DOUBLE_EQ(v[3], 3.0);
  EXPECT_DOUBLE_EQ(v[4], -3.0);
  // Below the table every cell is negative: the maximum stays negative (no 0 start value),
  // and a minus region lower than the plus one gives a positive difference.
  GridMatrix low = GridMatrix::Constant(4, 4, -0.02f);
  low(2, 2) = -0.05f;
  AccumulatedGrid lah(low);
  FeatureSet below(
      4, {maxOf({{0, 0, 1, 1}}, {1.0}), maxOf({{0, 0, 0, 0}, {2, 2, 2, 2}}, {1.0, -1.0})});
  double b[2];
  below.evaluate(lah, 0, 0, b);
  EXPECT_NEAR(b[0], -0.02, 1e-7);
  EXPECT_NEAR(b[1], 0.03, 1e-7);
  EXPECT_THROW(FeatureSet(4, {maxOf({{0, 0, 1, 1}}, {-1.0})}), std::invalid_argument);
  EXPECT_THROW(FeatureSet(4, {maxOf({{0, 0, 1, 1}}, {0.5})}), std::invalid_argument);
  EXPECT_THROW(FeatureSet(4, {maxOf({}, {})}), std::invalid_argument);
  EXPECT_THROW(FeatureSet(4, {maxOf({{0, 0, 1, 1}}, {})}), std::invalid_argument);
  EXPECT_THROW(
      FeatureSet(4, {maxOf({{0, 0, 0, 0}, {0, 1, 0, 1}, {0, 2, 0, 2}, {0, 3, 0, 3}, {1, 0, 1, 0}},
                           {1.0, 1.0, 1.0, 1.0, 1.0})}),
      std::invalid_argument);
}

TEST(Features, HafIsWeightedSumOfRegionSums) {
  // Inner 2x2 (sum 12) against the whole window (sum 16): 1*12 - 0.25*16 = 8.
  // Three regions: centre cols 1..2 (sum 16), left col 0 (0), right col 3 (0): 16 - 0 - 0.
  FeatureSet set(4, {haf({{1, 1, 2, 2}, {0, 0, 3, 3}}, {1.0, -0.25}),
                     haf({{0, 1, 3, 2}, {0, 0, 3, 0}, {0, 3, 3, 3}}, {1.0, -2.0, -2.0}),
                     haf({{0, 0, 0, 3}, {3, 0, 3, 3}}, {2.0, -1.0})});
  AccumulatedGrid ah(grid4());
  double v[3];
  set.evaluate(ah, 0, 0, v);
  EXPECT_DOUBLE_EQ(v[0], 8.0);
  EXPECT_DOUBLE_EQ(v[1], 16.0);
  EXPECT_DOUBLE_EQ(v[2], 2.0);  // 2*2 - 2
}

TEST(Features, ShafPositiveAndMinusOneCases) {
  // Centre column pair higher than both sides: min(g - a, g - b).
  // Regions (rows 0..3): a = col 0 (sum 0), g = col 1 (sum 8), b = col 3 (sum 0) -> 8.
  // a = col 1 (8), g = col 2 (8), b = col 3 (0): g is not > a -> -1.
  // a = col 0 (0), g = col 3 (0), b = col 1 (8) -> -1.
  FeatureSet set(4, {shaf({0, 0, 3, 0}, {0, 1, 3, 1}, {0, 3, 3, 3}),
                     shaf({0, 1, 3, 1}, {0, 2, 3, 2}, {0, 3, 3, 3}),
                     shaf({0, 0, 3, 0}, {0, 3, 3, 3}, {0, 1, 3, 1})});
  AccumulatedGrid ah(grid4());
  double v[3];
  set.evaluate(ah, 0, 0, v);
  EXPECT_DOUBLE_EQ(v[0], 8.0);
  EXPECT_DOUBLE_EQ(v[1], -1.0);
  EXPECT_DOUBLE_EQ(v[2], -1.0);
  EXPECT_DOUBLE_EQ(shafValue(1.0, 5.0, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(shafValue(5.0, 5.0, 2.0), -1.0);
}

TEST(Features, WindowOffsetInsideLargerGrid) {
  GridMatrix h = GridMatrix::Zero(6, 6);
  h.block(1, 2, 4, 4) = grid4();
  AccumulatedGrid ah(h);
  FeatureSet set(4, {haf({{1, 1, 2, 2}, {0, 0, 3, 3}}, {1.0, -0.25})});
  double v = 0;
  set.evaluate(ah, 1, 2, &v);
  EXPECT_DOUBLE_EQ(v, 8.0);
  FeatureMatrix batch(2, 1);
  set.evaluateBatch(ah, {1, 0}, {2, 0}, batch);
  EXPECT_DOUBLE_EQ(batch(0, 0), 8.0);
  // Window at (0, 0): inner cells are all 0, the window holds grid4 rows 0..2, cols 0..1 (7).
  EXPECT_DOUBLE_EQ(batch(1, 0), -0.25 * 7.0);
  EXPECT_THROW(set.evaluateBatch(ah, {3}, {0}, batch.topRows(1)), std::out_of_range);
}

TEST(Features, RunOfWindowsEqualsEachWindowBitForBit) {
  // Random heights, the shipped model's 585 features (100 HAF + SHAF, 196 one-cell raw heights,
  // 93 MAX and 196 centre-relative heights, windowShapeFeatures):
  // evaluateRun's SIMD lanes and its scalar tail must give exactly evaluate()'s values, for runs
  // of every length 1..21 (the AVX-512 lanes are 8 wide, AVX2's 4) at several offsets, with each
  // SIMD width.
  const FeatureSet set = FeatureSet::load(std::string(HAF_SOURCE_DIR) + "/data/model/features.txt");
  ASSERT_EQ(set.size(), 585);
  int maxima = 0;
  for (const Feature& f : set.features()) maxima += f.type == Feature::Type::kMax;
  ASSERT_EQ(maxima, 93);
  GridMatrix h(40, 45);
  unsigned state = 12345;
  for (int r = 0; r < h.rows(); ++r)
    for (int c = 0; c < h.cols(); ++c) {
      state = state * 1103515245u + 12345u;
      h(r, c) = static_cast<float>((state >> 8) % 1000) * 1e-4f;  // 0 .. 0.1 m
    }
  h.block(10, 10, 8, 8).setZero();  // flat patches: the SHAF -1 case and equal region sums
  AccumulatedGrid ah(h);
  const int d = set.size();
  for (int count = 1; count <= 21; ++count)
    for (int row0 : {0, 7, 40 - 14})
      for (int col0 : {0, 3, 45 - 14 - count + 1}) {
        std::vector<double> run(static_cast<std::size_t>(count) * d), one(d);
        for (int lanes : {8, 4, 1}) {
          set.evaluateRun(ah, row0, col0, count, run.data(), lanes);
          for (int j = 0; j < count; ++j) {
            set.evaluate(ah, row0, col0 + j, one.data());
            for (int i = 0; i < d; ++i)
              ASSERT_EQ(run[static_cast<std::size_t>(j) * d + i], one[i])
                  << lanes << " lanes, window " << j << " of " << count << " at (" << row0 << ", "
                  << col0 << "), feature " << i + 1;
          }
        }
      }
  // A grid only 17 columns wide has 4 window positions per row: fewer than 8 lanes, so the
  // wider widths fall back to what fits.
  AccumulatedGrid narrow(h.block(0, 0, 20, 17));
  std::vector<double> run(4 * static_cast<std::size_t>(d)), one(d);
  for (int lanes : {8, 4, 1}) {
    set.evaluateRun(narrow, 6, 0, 4, run.data(), lanes);
    for (int j = 0; j < 4; ++j) {
      set.evaluate(narrow, 6, j, one.data());
      for (int i = 0; i < d; ++i)
        ASSERT_EQ(run[static_cast<std::size_t>(j) * d + i], one[i]) << lanes << " lanes, narrow";
    }
  }
}

TEST(FeatureFile, RoundTripsAndNamesTheBadLine) {
  FeatureSet set(14, {haf({{3, 3, 10, 10}, {0, 0, 13, 13}}, {1.0, -64.0 / 196.0}),
                      shaf({4, 2, 9, 4}, {4, 5, 9, 7}, {4, 8, 9, 10}),
                      maxOf({{6, 5, 7, 8}, {5, 1, 8, 3}, {5, 10, 8, 12}}, {1.0, -1.0, -1.0})});
  std::stringstream ss;
  set.write(ss);
  const FeatureSet back = FeatureSet::parse(ss, "mem");
  ASSERT_EQ(back.size(), 3);
  EXPECT_EQ(back.window(), 14);
  EXPECT_TRUE(back[0] == set[0]);
  EXPECT_TRUE(back[1] == set[1]);
  EXPECT_TRUE(back[2] == set[2]);

  auto message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      FeatureSet::parse(in, "f.txt");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("garbage\n"),
            "f.txt:1: not a haf_grasp feature file (expected 'haf_grasp_features 1')");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nhaf 1 0 0 20 20 -1 0 0 1 1\n"),
            "f.txt:3: region 0 0 20 20 is empty or outside the 14x14 window");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nhaf 1 0 0 3 3\n"),
            "f.txt:3: a HAF needs 2 to 4 regions, got 1");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nshaf 0 0 1 1  0 1 1 2  0 4 1 5\n"),
            "f.txt:3: SHAF regions must be disjoint");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nshaf 0 0 1 1  0 2 1 3  0 4 2 5\n"),
            "f.txt:3: SHAF regions must have equal size");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nhaf 1 0 0 3 3 nan 0 0 1 1\n"),
            "f.txt:3: unparseable value");
  Feature inf_weight =
      haf({{0, 0, 3, 3}, {0, 0, 1, 1}}, {1.0, std::numeric_limits<double>::infinity()});
  EXPECT_THROW(FeatureSet(14, {inf_weight}), std::invalid_argument);
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nhaf 1 0 0 3 3 -1 0 0\n"),
            "f.txt:3: HAF region needs 'weight r0 c0 r1 c1'");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nmax 1 0 0 3 3 -1 0 0\n"),
            "f.txt:3: MAX region needs 'weight r0 c0 r1 c1'");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nmax 2 0 0 3 3\n"),
            "f.txt:3: MAX weights must be +1 or -1");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\nmax -1 0 0 3 3\n"),
            "f.txt:3: a MAX needs a region weighted +1");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 256\nmax 1 0 0 15 255 1 16 0 16 0\n"),
            "f.txt:3: a MAX may cover at most 4096 cells, got 4097");
  EXPECT_EQ(message("haf_grasp_features 1\nwindow 14\n"), "f.txt:2: no features");
  EXPECT_THROW(FeatureSet::load("/nonexistent/features.txt"), std::runtime_error);
}

// doc/feature_file.md's example is what the parser reads: two features, the values it documents.
TEST(FeatureFile, TheDocumentedExampleParses) {
  const std::string doc = std::string(HAF_SOURCE_DIR) + "/doc/feature_file.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << "cannot open " << doc;
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (inside) break;
      inside = true;
      continue;
    }
    if (inside) block += line + "\n";
  }
  ASSERT_FALSE(block.empty()) << doc << " has no ``` example block";
  std::istringstream text(block);
  const FeatureSet set = FeatureSet::parse(text, doc);
  ASSERT_EQ(14, set.window());
  ASSERT_EQ(2, set.size());
  EXPECT_EQ(haf({{3, 6, 10, 7}, {0, 3, 13, 10}}, {1.0, -0.2857142857142857}), set[0]);
  EXPECT_EQ(shaf({6, 3, 7, 3}, {6, 7, 7, 7}, {6, 11, 7, 11}), set[1]);
}
