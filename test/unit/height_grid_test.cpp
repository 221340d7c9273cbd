#include "haf_grasp/core/height_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using haf_grasp::AccumulatedGrid;
using haf_grasp::GridMatrix;
using haf_grasp::HeightGrid;

TEST(HeightGrid, KeepsMaximumPerCellAndTableElsewhere) {
  HeightGrid::Parameters p;
  p.cell_size = 0.01;
  HeightGrid g(2, 3, 0.0, 0.0, p);  // x in [0, 0.03), y in [0, 0.02)
  EXPECT_TRUE(g.addPoint(0.005, 0.005, 0.02));
  EXPECT_TRUE(g.addPoint(0.009, 0.001, 0.05));   // same cell (0, 0), higher
  EXPECT_TRUE(g.addPoint(0.001, 0.009, 0.01));   // same cell, lower: ignored
  EXPECT_TRUE(g.addPoint(0.025, 0.015, 0.07));   // cell (1, 2)
  EXPECT_FALSE(g.addPoint(0.035, 0.005, 0.3));   // outside in x
  EXPECT_FALSE(g.addPoint(-0.001, 0.005, 0.3));  // outside
  EXPECT_FALSE(g.addPoint(std::nan(""), 0.005, 0.3));
  EXPECT_FALSE(g.addPoint(0.015, 0.005, std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_FALSE(g.occupied(0, 1));
  g.finalize();
  EXPECT_EQ(g.occupiedCells(), 2u);
  EXPECT_FLOAT_EQ(g.at(0, 0), 0.05f);
  EXPECT_FLOAT_EQ(g.at(1, 2), 0.07f);
  EXPECT_FLOAT_EQ(g.at(0, 1), 0.0f);  // no point: table
  EXPECT_FLOAT_EQ(g.at(1, 0), 0.0f);
  EXPECT_EQ(g.colOf(0.025), 2);
  EXPECT_EQ(g.rowOf(0.015), 1);
}

TEST(HeightGrid, EmptyHeightIsConfigurableAndBadSizesThrow) {
  HeightGrid::Parameters p;
  p.empty_height = -1.0f;
  HeightGrid g(1, 1, 0.0, 0.0, p);
  g.finalize();
  EXPECT_FLOAT_EQ(g.at(0, 0), -1.0f);
  EXPECT_THROW(HeightGrid(0, 3, 0, 0, p), std::invalid_argument);
  p.cell_size = 0.0;
  EXPECT_THROW(HeightGrid(2, 2, 0, 0, p), std::invalid_argument);
}

TEST(AccumulatedGrid, MatchesEquationFourByHand) {
  GridMatrix h(3, 3);
  h << 1, 2, 3,  //
      4, 5, 6,   //
      7, 8, 9;
  AccumulatedGrid ah(h);
  // AH(r, c) = sum over r' <= r, c' <= c.
  EXPECT_DOUBLE_EQ(ah.at(0, 0), 1);
  EXPECT_DOUBLE_EQ(ah.at(0, 2), 6);
  EXPECT_DOUBLE_EQ(ah.at(1, 1), 12);
  EXPECT_DOUBLE_EQ(ah.at(2, 2), 45);
  EXPECT_DOUBLE_EQ(ah.at(2, 0), 12);
  EXPECT_DOUBLE_EQ(ah.at(-1, 2), 0);
  // Rectangle rows 1..2, cols 1..2 = 5 + 6 + 8 + 9 (Figure 4's four lookups).
  EXPECT_DOUBLE_EQ(ah.rectSum(1, 1, 2, 2), 28);
  EXPECT_DOUBLE_EQ(ah.rectSum(0, 1, 0, 1), 2);
  EXPECT_DOUBLE_EQ(ah.rectSum(0, 0, 2, 0), 12);
}
