// Batched dot products of many feature vectors with all support vectors, and the RBF sums on
// top of them: the inner loops of the classifier. The kernel is chosen at run time (the build
// itself targets baseline x86-64): AVX-512F, else AVX2+FMA, else portable C++. All give the
// same values up to float summation order.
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

  enum class Impl { kAuto, kPortable, kAvx2, kAvx512 };
  /// True if this CPU can run `impl` (kAuto and kPortable always).
  static bool supported(Impl impl);
  /// The implementation kAuto resolves to on this CPU: "avx512", "avx2" or "portable".
  static const char* implementation();
  /// Forces one implementation (tests compare them); unsupported ones fall back to kAuto.
  void setImplementation(Impl impl) { impl_ = supported(impl) ? impl : Impl::kAuto; }

 private:
  int m_ = 0, mp_ = 0, d_ = 0;
  std::vector<float> st_;  // d x mp, k-major
  Impl impl_ = Impl::kAuto;
  Impl resolved() const;
};

}  // namespace haf_grasp
