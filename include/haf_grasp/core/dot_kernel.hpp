// Batched dot products of many feature vectors with all support vectors: the inner loop of
// the RBF classifier. Chooses an AVX2/FMA kernel at run time when the CPU has it (the build
// itself targets baseline x86-64), a portable one otherwise; both give the same values up to
// float summation order.
#pragma once

#include <vector>

namespace haf_grasp {

/// Support vectors stored k-major (transposed) and padded, ready for dotProducts().
class DotKernel {
 public:
  DotKernel() = default;
  /// @param sv m x d support vectors, row-major.
  DotKernel(const float* sv, int m, int d);

  int count() const { return m_; }
  int padded() const { return mp_; }
  int dims() const { return d_; }

  /// out[i * padded() + j] = x_i . s_j for n row-major vectors of dims() floats. Entries
  /// j >= count() are 0. `out` must hold n * padded() floats.
  void dotProducts(const float* x, int n, float* out) const;

  /// RBF decision sums: out[i] = sum_j coef[j] * exp(min(0, two_g * dot[i][j] + neg_g_sq[j]
  /// - g_x_sq[i])) over the padded columns of `dots` (as written by dotProducts()). `coef`
  /// and `neg_g_sq` hold padded() entries (0 in the padding).
  void rbfSums(const float* dots, int n, const float* coef, const float* neg_g_sq, float two_g,
               const float* g_x_sq, double* out) const;

  /// Which implementation dotProducts() uses ("avx2" or "portable").
  static const char* implementation();
  /// Forces the portable kernel (tests compare the two).
  void setPortable(bool portable) { force_portable_ = portable; }

 private:
  int m_ = 0, mp_ = 0, d_ = 0;
  std::vector<float> st_;  // d x mp, k-major
  bool force_portable_ = false;
};

}  // namespace haf_grasp
