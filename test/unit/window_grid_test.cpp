#include "haf_grasp/core/window_grid.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

using namespace haf_grasp;

namespace {

std::vector<Eigen::Vector3f> randomScene() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f), h(0.0f, 0.15f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 20000; ++i)
    pts.emplace_back(u(rng), u(rng), std::abs(u(rng)) < 0.05f ? h(rng) : 0.0f);
  return pts;
}

// A table of points every 2.5 mm (never on a 1 cm cell border) at z = table_z over
// [-0.15, 0.15]^2 and, where |x| < 3 cm and |y| < 1 cm (6 x 2 cells), a slab with its top at
// slab_z instead (slab_z < 0: none).
std::vector<Eigen::Vector3f> slabOnTable(float table_z, float slab_z) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -60; i < 60; ++i)
    for (int j = -60; j < 60; ++j) {
      const float x = 0.00125f + 0.0025f * i, y = 0.00125f + 0.0025f * j;
      const bool on_slab = slab_z >= 0.0f && std::abs(x) < 0.03f && std::abs(y) < 0.01f;
      pts.emplace_back(x, y, on_slab ? slab_z : table_z);
    }
  return pts;
}

int windowCount(const std::vector<Eigen::Vector3f>& pts, const WindowGridParameters& wp,
                const Hypothesis& h = Hypothesis{}) {
  SearchArea area;
  area.size = Eigen::Vector2d(0.2, 0.2);
  area.zmax = 0.02;
  return static_cast<int>(buildWindowGrid(pts, area, h, wp).windows.size());
}

}  // namespace

// Windows below min_center_height (2 cm) are candidates when they show a flat object: a
// 1.5 cm slab on the table (1.5 cm above its window's lowest cell), not a table seen 1.5 cm
// too high, nor a slab only 0.7 cm above the table around it.
TEST(WindowGrid, FlatObjectsBelowMinHeightButNotARaisedTable) {
  WindowGridParameters wp;  // 2 cm, flat objects from 1 cm with 1 cm prominence
  // The slab's 6 x 2 cells and the corners between them: 7 x 3 window centres (the corners
  // on its border see a slab cell too) at 1.5 cm.
  EXPECT_EQ(windowCount(slabOnTable(0.0f, 0.015f), wp), 7 * 3);
  EXPECT_EQ(windowCount(slabOnTable(0.015f, -1.0f), wp), 0);   // raised table, no step
  EXPECT_EQ(windowCount(slabOnTable(0.008f, 0.015f), wp), 0);  // 0.7 cm step
  EXPECT_EQ(windowCount(slabOnTable(0.0f, 0.009f), wp), 0);    // below flat_object_height
  WindowGridParameters off = wp;
  off.flat_object_height = off.min_center_height;  // the rule switched off
  EXPECT_EQ(windowCount(slabOnTable(0.0f, 0.015f), off), 0);
  WindowGridParameters lenient = wp;
  lenient.flat_object_prominence = 0.005;
  EXPECT_EQ(windowCount(slabOnTable(0.008f, 0.015f), lenient), 7 * 3);
  // Tilted hypotheses have no flat-object windows: their grid sees the table rise across each
  // window, and every window centre here is below 2 cm.
  EXPECT_EQ(windowCount(slabOnTable(0.0f, 0.015f), wp, Hypothesis{0.0, 0.349, 1.0}), 0);
  // A narrowed vertical one has them: x scaled by 2 makes the slab 12 x 2 cells, 13 x 3 corners.
  EXPECT_EQ(windowCount(slabOnTable(0.0f, 0.015f), wp, Hypothesis{0.0, 0.0, 0.5}), 13 * 3);
}

// The grid equals the definition: rotate each point into the grasp frame, scale x by
// 1/width_fraction, keep the highest z per cell (HeightGrid::addPoint).
TEST(WindowGrid, EqualsTransformThenBinForEveryHypothesis) {
  const auto pts = randomScene();
  SearchArea area;
  area.center = Eigen::Vector2d(0.01, -0.02);
  area.size = Eigen::Vector2d(0.3, 0.25);
  area.zmax = 0.15;
  for (const Hypothesis h : {Hypothesis{0.0, 0.0, 1.0}, Hypothesis{0.7, 0.0, 0.5},
                             Hypothesis{2.1, 0.349, 1.0}, Hypothesis{4.0, 0.698, 1.0 / 3.0}}) {
    SCOPED_TRACE(h.roll);
    const WindowGrid g = buildWindowGrid(pts, area, h, WindowGridParameters());
    HeightGrid ref(g.rows(), g.cols(), g.origin_x, g.origin_y, HeightGrid::Parameters());
    const Eigen::Isometry3d grasp_from_table = g.table_from_grasp.inverse();
    for (const auto& p : pts) {
      const Eigen::Vector3d q = grasp_from_table * p.cast<double>();
      ref.addPoint(q.x() / h.width_fraction, q.y(), q.z());
    }
    int mismatched = 0;
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c)
        mismatched += ref.occupied(r, c) !=
                      static_cast<bool>(g.occupied[static_cast<std::size_t>(r) * g.cols() + c]);
    ref.finalize(static_cast<float>(g.z_shift));
    double max_diff = 0.0;
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c)
        max_diff = std::max(max_diff, std::abs(ref.at(r, c) - g.z_shift - g.heights(r, c)));
    // Only points within float rounding of a cell border may land differently.
    EXPECT_LE(mismatched, 2);
    EXPECT_LT(max_diff, 1e-4);
    EXPECT_EQ(h.tilt == 0.0, g.z_shift == 0.0);
    const WindowGridParameters wp;
    for (const Window& w : g.windows) {
      EXPECT_TRUE(area.contains(w.center));
      if (w.center.z() >= wp.min_center_height) continue;
      // A flat-object window: at least flat_object_height high, and its centre at least
      // flat_object_prominence above the lowest observed cell of the window (brute force).
      EXPECT_GE(w.center.z(), wp.flat_object_height);
      float floor = std::numeric_limits<float>::infinity();
      for (int r = w.row0; r < w.row0 + wp.window; ++r)
        for (int c = w.col0; c < w.col0 + wp.window; ++c)
          if (g.occupied[static_cast<std::size_t>(r) * g.cols() + c])
            floor = std::min(floor, g.heights(r, c));
      const int half = wp.window / 2;
      EXPECT_GE(g.cornerTop(w.row0 + half, w.col0 + half) - floor, wp.flat_object_prominence);
    }
  }
}

TEST(WindowGrid, WindowCentreIsTheCornerBetweenFourCells) {
  // A 4 x 4 cm plateau at 5 cm around the origin; everything else table.
  std::vector<Eigen::Vector3f> pts;
  for (float x = -0.1f; x <= 0.1f; x += 0.0025f)
    for (float y = -0.1f; y <= 0.1f; y += 0.0025f)
      pts.emplace_back(x, y, (std::abs(x) < 0.02f && std::abs(y) < 0.02f) ? 0.05f : 0.0f);
  SearchArea area;
  area.size = Eigen::Vector2d(0.1, 0.1);
  area.zmax = 0.05;
  const WindowGrid g = buildWindowGrid(pts, area, Hypothesis{}, WindowGridParameters());
  // Exactly the corners inside the plateau (or on its border) are candidates: x, y in
  // {-0.02, -0.01, 0, 0.01, 0.02} -> 25 windows, each centred on a 1 cm lattice point.
  EXPECT_EQ(g.windows.size(), 25u);
  for (const Window& w : g.windows) {
    EXPECT_NEAR(w.center.z(), 0.05, 1e-6);
    EXPECT_NEAR(std::remainder(w.center.x(), 0.01), 0.0, 1e-9);
    EXPECT_LE(std::abs(w.center.x()), 0.02 + 1e-9);
  }
}
