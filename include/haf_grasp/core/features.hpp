// Height Accumulated Features (HAF, eq. 1-2) and Symmetry HAF (SHAF, section 3.2).
//
// Features are data, not code: a FeatureSet is read from a human-readable text file
// (format in doc/feature_file.md and FeatureSet::load). Regions are axis-aligned rectangles in
// window coordinates: row 0..W-1 along +y, col 0..W-1 along +x (the closing axis).
#pragma once

#include "haf_grasp/core/height_grid.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <iosfwd>
#include <string>
#include <vector>

namespace haf_grasp {

/// One feature vector per row.
using FeatureMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Inclusive cell rectangle inside a feature window.
struct Rect {
  int r0 = 0, c0 = 0, r1 = 0, c1 = 0;
  int cells() const { return (r1 - r0 + 1) * (c1 - c0 + 1); }
  bool operator==(const Rect& o) const {
    return r0 == o.r0 && c0 == o.c0 && r1 == o.r1 && c1 == o.c1;
  }
};

/// One feature: HAF = weighted sum of 2-4 region sums; SHAF = symmetry value of three
/// disjoint equal regions (side_a, center, side_b); MAX = the highest cell of the regions
/// weighted +1 minus the highest cell of those weighted -1 (none: minus 0), e.g. how far the
/// object between the fingers stands above the cells the fingers come down on. A maximum is
/// no sum of regions, so it is what the boosted trees cannot build from HAF or raw heights.
struct Feature {
  enum class Type { kHaf, kShaf, kMax };
  Type type = Type::kHaf;
  std::vector<Rect> regions;    ///< HAF: 2-4; SHAF: {side_a, center, side_b}; MAX: 1-4
  std::vector<double> weights;  ///< HAF and MAX, one per region (MAX: +1 or -1, one +1 at least)

  /// @throw std::invalid_argument (message says what is wrong) if the feature is malformed
  /// for a window of size `window`.
  void validate(int window) const;
  bool operator==(const Feature& o) const {
    return type == o.type && regions == o.regions && weights == o.weights;
  }
};

/// SHAF value from the three region sums: min(g - a, g - b) if g > max(a, b), else -1.
inline double shafValue(double a, double g, double b) {
  return (g > a && g > b) ? std::min(g - a, g - b) : -1.0;
}

/// An ordered list of features for a W x W window.
class FeatureSet {
 public:
  FeatureSet() = default;
  FeatureSet(int window, std::vector<Feature> features);

  /// Reads a feature file.
  /// @throw std::runtime_error naming the file, line and problem on any malformed content.
  static FeatureSet load(const std::string& path);
  /// Parses feature-file text; `source` names it in error messages.
  static FeatureSet parse(std::istream& in, const std::string& source);
  /// @throw std::runtime_error if the file cannot be written.
  void save(const std::string& path) const;
  void write(std::ostream& out) const;

  int window() const { return window_; }
  int size() const { return static_cast<int>(features_.size()); }
  const std::vector<Feature>& features() const { return features_; }
  const Feature& operator[](int i) const { return features_[static_cast<std::size_t>(i)]; }

  /// Feature vector of the window whose top-left cell is (row0, col0) of `ah`.
  /// The window must lie inside the grid. Writes size() values to `out`.
  void evaluate(const AccumulatedGrid& ah, int row0, int col0, double* out) const;

  /// Features of `count` neighbouring windows of one grid row: window j has its top-left cell
  /// at (row0, col0 + j), and row j of `out` (count x size(), row-major) gets exactly the
  /// values evaluate() gives it. Vectorised across the windows (AVX-512 or AVX2 when the CPU
  /// has them), so it is the fast way to evaluate a grid. The windows must lie inside the grid.
  /// `max_lanes` caps the SIMD width (8, 4 or 1 = scalar; tests compare them).
  void evaluateRun(const AccumulatedGrid& ah, int row0, int col0, int count, double* out,
                   int max_lanes = 8) const;

  /// Batch: row i of `out` (n x size(), row-major) = features of the window at
  /// (rows0[i], cols0[i]). `out` must already have the right shape.
  void evaluateBatch(const AccumulatedGrid& ah, const std::vector<int>& rows0,
                     const std::vector<int>& cols0, Eigen::Ref<FeatureMatrix> out) const;

 private:
  void compile();
  int window_ = 14;
  std::vector<Feature> features_;
  // Flattened evaluation program: per region, four corner offsets into the padded accumulated
  // table relative to the window's top-left corner, for one particular table stride.
  struct CompiledRegion {
    int dr0, dc0, dr1, dc1;  // padded corners: (r0, c0) and (r1 + 1, c1 + 1)
    double weight;
  };
  std::vector<CompiledRegion> regions_;
  std::vector<int> first_region_;    // index into regions_ per feature, plus end sentinel
  std::vector<unsigned char> type_;  // per feature: Feature::Type as a number
  // MAX features are compiled into one 1 x 1 region per cell (weight +1 or -1).
  // evaluateRun's program: the distinct rectangles as arrays dr0 | dc0 | dr1 | dc1 (one entry
  // per distinct rectangle each), and per region of regions_ its weight and distinct rectangle.
  std::vector<int> region_soa_;
  std::vector<double> region_weight_;
  std::vector<int> region_rect_;
};

}  // namespace haf_grasp
