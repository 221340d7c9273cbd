#include "haf_grasp/core/height_grid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace haf_grasp {

HeightGrid::HeightGrid(int rows, int cols, double origin_x, double origin_y,
                       const Parameters& params)
    : params_(params), origin_x_(origin_x), origin_y_(origin_y) {
  if (rows < 1 || cols < 1) throw std::invalid_argument("HeightGrid: rows and cols must be >= 1");
  if (!(params.cell_size > 0.0)) throw std::invalid_argument("HeightGrid: cell_size must be > 0");
  heights_.setConstant(rows, cols, -std::numeric_limits<float>::infinity());
}

int HeightGrid::colOf(double x) const {
  return static_cast<int>(std::floor((x - origin_x_) / params_.cell_size));
}

int HeightGrid::rowOf(double y) const {
  return static_cast<int>(std::floor((y - origin_y_) / params_.cell_size));
}

bool HeightGrid::addPoint(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return false;
  const double fc = (x - origin_x_) / params_.cell_size;
  const double fr = (y - origin_y_) / params_.cell_size;
  if (fc < 0.0 || fr < 0.0 || fc >= cols() || fr >= rows()) return false;
  float& cell = heights_(static_cast<int>(fr), static_cast<int>(fc));
  const float zf = static_cast<float>(z);
  if (zf > cell) cell = zf;
  return true;
}

void HeightGrid::finalize(float empty_height) {
  const float ninf = -std::numeric_limits<float>::infinity();
  occupied_ = 0;
  for (Eigen::Index i = 0; i < heights_.size(); ++i) {
    float& v = heights_.data()[i];
    if (v == ninf) {
      v = empty_height;
    } else {
      ++occupied_;
    }
  }
}

void AccumulatedGrid::compute(const GridMatrix& heights) {
  rows_ = static_cast<int>(heights.rows());
  cols_ = static_cast<int>(heights.cols());
  const std::size_t s = stride();
  table_.resize(static_cast<Eigen::Index>((rows_ + 1) * s));
  for (std::size_t c = 0; c < s; ++c) table_[c] = 0.0;
  for (int r = 0; r < rows_; ++r) {
    double* row = table_.data() + (r + 1) * s;
    const double* above = row - s;
    row[0] = 0.0;
    double running = 0.0;
    for (int c = 0; c < cols_; ++c) {
      running += heights(r, c);
      row[c + 1] = above[c + 1] + running;
    }
  }
}

}  // namespace haf_grasp
