// Weighting system of section 4.2 (eq. 5, Table 1) and the selection of the best cell.
#pragma once

#include "haf_grasp/core/height_grid.hpp"

#include <Eigen/Core>

#include <vector>

namespace haf_grasp {

using IndicatorGrid = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The weight table of Table 1: 5 rows x 9 cols centred on the grasp hypothesis (GH); the
/// long middle row lies along the closing axis (+x = columns).
struct WeightingKernel {
  struct Parameters {
    float center_weight = 5.0f;  ///< weight of GH itself (Table 1 leaves it blank)
  };
  WeightingKernel() : WeightingKernel(Parameters()) {}
  explicit WeightingKernel(const Parameters& params);
  /// weights(dr + 2, dc + 4) for offsets dr in [-2, 2], dc in [-4, 4].
  Eigen::Matrix<float, 5, 9, Eigen::RowMajor> weights;
  /// Sum of all weights: the value of a cell whose whole neighbourhood is graspable.
  float total() const { return weights.sum(); }
};

/// v(r, c) of eq. 5 for every cell with indicator(r, c) > 0 (0 elsewhere). Neighbours outside
/// the grid count as 0. `out` is resized.
void weightIndicators(const IndicatorGrid& indicator, const WeightingKernel& kernel,
                      IndicatorGrid& out);

/// Same weighted sum applied to an arbitrary per-cell value (e.g. SVM margins) at the cells
/// where `indicator` > 0.
void weightValues(const IndicatorGrid& indicator, const IndicatorGrid& values,
                  const WeightingKernel& kernel, IndicatorGrid& out);

struct Cell {
  int row = -1, col = -1;
  int run = 0;  ///< length of the run of maxima the cell is the middle of
  bool valid() const { return row >= 0; }
};

/// The cell the paper picks: among cells holding the maximum value of `v` (> 0, and with
/// mask(r,c) true when a mask is given), the middle of the longest run of such cells along
/// a row or a column (rows first, ties: first in row-major order). Invalid if no cell > 0.
Cell pickBestCell(const IndicatorGrid& v, const std::vector<unsigned char>* mask = nullptr);

}  // namespace haf_grasp
