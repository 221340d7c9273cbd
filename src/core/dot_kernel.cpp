#include "haf_grasp/core/dot_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define HAF_HAVE_X86_DISPATCH 1
#endif

namespace haf_grasp {
namespace {

constexpr int kPad = 32;    // support-vector count is padded to this (two AVX-512 registers)
constexpr int kBlock = 16;  // support vectors per AVX2 inner block (two AVX registers)

void portableKernel(const float* x, int n, int d, const float* st, int mp, float* out) {
  for (int i = 0; i < n; ++i) {
    float* o = out + static_cast<std::size_t>(i) * mp;
    std::fill(o, o + mp, 0.0f);
    const float* xi = x + static_cast<std::size_t>(i) * d;
    for (int k = 0; k < d; ++k) {
      const float v = xi[k];
      const float* s = st + static_cast<std::size_t>(k) * mp;
      for (int j = 0; j < mp; ++j) o[j] += v * s[j];
    }
  }
}

#ifdef HAF_HAVE_X86_DISPATCH
// 4 vectors x 16 support vectors per step: 8 accumulators, each S load feeds 4 FMAs.
__attribute__((target("avx2,fma"))) void avx2Kernel(const float* x, int n, int d, const float* st,
                                                    int mp, float* out) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const float* x0 = x + static_cast<std::size_t>(i) * d;
    const float* x1 = x0 + d;
    const float* x2 = x1 + d;
    const float* x3 = x2 + d;
    for (int j = 0; j < mp; j += kBlock) {
      __m256 a0 = _mm256_setzero_ps(), b0 = _mm256_setzero_ps();
      __m256 a1 = _mm256_setzero_ps(), b1 = _mm256_setzero_ps();
      __m256 a2 = _mm256_setzero_ps(), b2 = _mm256_setzero_ps();
      __m256 a3 = _mm256_setzero_ps(), b3 = _mm256_setzero_ps();
      const float* s = st + j;
      for (int k = 0; k < d; ++k, s += mp) {
        const __m256 lo = _mm256_loadu_ps(s), hi = _mm256_loadu_ps(s + 8);
        __m256 v = _mm256_broadcast_ss(x0 + k);
        a0 = _mm256_fmadd_ps(v, lo, a0);
        b0 = _mm256_fmadd_ps(v, hi, b0);
        v = _mm256_broadcast_ss(x1 + k);
        a1 = _mm256_fmadd_ps(v, lo, a1);
        b1 = _mm256_fmadd_ps(v, hi, b1);
        v = _mm256_broadcast_ss(x2 + k);
        a2 = _mm256_fmadd_ps(v, lo, a2);
        b2 = _mm256_fmadd_ps(v, hi, b2);
        v = _mm256_broadcast_ss(x3 + k);
        a3 = _mm256_fmadd_ps(v, lo, a3);
        b3 = _mm256_fmadd_ps(v, hi, b3);
      }
      float* o = out + static_cast<std::size_t>(i) * mp + j;
      _mm256_storeu_ps(o, a0);
      _mm256_storeu_ps(o + 8, b0);
      _mm256_storeu_ps(o + mp, a1);
      _mm256_storeu_ps(o + mp + 8, b1);
      _mm256_storeu_ps(o + 2 * mp, a2);
      _mm256_storeu_ps(o + 2 * mp + 8, b2);
      _mm256_storeu_ps(o + 3 * mp, a3);
      _mm256_storeu_ps(o + 3 * mp + 8, b3);
    }
  }
  for (; i < n; ++i) {
    const float* xi = x + static_cast<std::size_t>(i) * d;
    for (int j = 0; j < mp; j += kBlock) {
      __m256 a = _mm256_setzero_ps(), b = _mm256_setzero_ps();
      const float* s = st + j;
      for (int k = 0; k < d; ++k, s += mp) {
        const __m256 v = _mm256_broadcast_ss(xi + k);
        a = _mm256_fmadd_ps(v, _mm256_loadu_ps(s), a);
        b = _mm256_fmadd_ps(v, _mm256_loadu_ps(s + 8), b);
      }
      float* o = out + static_cast<std::size_t>(i) * mp + j;
      _mm256_storeu_ps(o, a);
      _mm256_storeu_ps(o + 8, b);
    }
  }
}

// exp(x) for x <= 0 (Cephes single-precision scheme: 2^n * P(r), |rel. error| ~ 2e-7).
__attribute__((target("avx2,fma"))) inline __m256 expNonPositive(__m256 x) {
  x = _mm256_max_ps(x, _mm256_set1_ps(-87.0f));
  const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), r);
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.3981999507e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(8.3334519073e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(4.1665795894e-2f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.6666665459e-1f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(5.0000001201e-1f));
  p = _mm256_fmadd_ps(p, _mm256_mul_ps(r, r), _mm256_add_ps(r, _mm256_set1_ps(1.0f)));
  const __m256i e =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(p, _mm256_castsi256_ps(e));
}

__attribute__((target("avx2,fma"))) void avx2RbfSums(const float* dots, int n, int mp,
                                                     const float* coef, const float* neg_g_sq,
                                                     float two_g, const float* g_x_sq,
                                                     double* out) {
  const __m256 tg = _mm256_set1_ps(two_g), zero = _mm256_setzero_ps();
  for (int i = 0; i < n; ++i) {
    const float* d = dots + static_cast<std::size_t>(i) * mp;
    const __m256 gx = _mm256_set1_ps(g_x_sq[i]);
    __m256 acc0 = _mm256_setzero_ps(), acc1 = _mm256_setzero_ps();
    for (int j = 0; j < mp; j += kBlock) {
      __m256 a = _mm256_sub_ps(
          _mm256_fmadd_ps(tg, _mm256_loadu_ps(d + j), _mm256_loadu_ps(neg_g_sq + j)), gx);
      __m256 b = _mm256_sub_ps(
          _mm256_fmadd_ps(tg, _mm256_loadu_ps(d + j + 8), _mm256_loadu_ps(neg_g_sq + j + 8)), gx);
      a = expNonPositive(_mm256_min_ps(a, zero));
      b = expNonPositive(_mm256_min_ps(b, zero));
      acc0 = _mm256_fmadd_ps(a, _mm256_loadu_ps(coef + j), acc0);
      acc1 = _mm256_fmadd_ps(b, _mm256_loadu_ps(coef + j + 8), acc1);
    }
    alignas(32) float lanes[8];
    _mm256_store_ps(lanes, _mm256_add_ps(acc0, acc1));
    double sum = 0.0;
    for (float v : lanes) sum += v;
    out[i] = sum;
  }
}

// GCC 12's AVX-512 intrinsic headers pass _mm512_undefined_ps() as the masked-off operand,
// which -Wmaybe-uninitialized reports as a false positive at every use.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// AVX-512F: 8 vectors x 32 support vectors per step, 16 accumulators (of 32 registers): each
// support-vector load feeds 8 FMAs. Support-vector blocks outside, vectors inside: a block
// (d x 32 floats, 12.8 kB for 100 features) stays in L1 while every vector goes past it; the
// whole support-vector table (~0.7 MB) does not.
__attribute__((target("avx512f"))) void avx512Kernel(const float* x, int n, int d, const float* st,
                                                     int mp, float* out) {
  constexpr int kRows = 8;
  const int n8 = n - n % kRows;
  for (int j = 0; j < mp; j += kPad) {
    for (int i = 0; i < n8; i += kRows) {
      const float* xi = x + static_cast<std::size_t>(i) * d;
      __m512 a[kRows], b[kRows];
      for (int r = 0; r < kRows; ++r) a[r] = b[r] = _mm512_setzero_ps();
      const float* s = st + j;
      for (int k = 0; k < d; ++k, s += mp) {
        const __m512 lo = _mm512_loadu_ps(s), hi = _mm512_loadu_ps(s + 16);
        for (int r = 0; r < kRows; ++r) {
          const __m512 v = _mm512_set1_ps(xi[static_cast<std::size_t>(r) * d + k]);
          a[r] = _mm512_fmadd_ps(v, lo, a[r]);
          b[r] = _mm512_fmadd_ps(v, hi, b[r]);
        }
      }
      float* o = out + static_cast<std::size_t>(i) * mp + j;
      for (int r = 0; r < kRows; ++r) {
        _mm512_storeu_ps(o + static_cast<std::size_t>(r) * mp, a[r]);
        _mm512_storeu_ps(o + static_cast<std::size_t>(r) * mp + 16, b[r]);
      }
    }
  }
  for (int i = n8; i < n; ++i) {
    const float* xi = x + static_cast<std::size_t>(i) * d;
    for (int j = 0; j < mp; j += kPad) {
      __m512 a = _mm512_setzero_ps(), b = _mm512_setzero_ps();
      const float* s = st + j;
      for (int k = 0; k < d; ++k, s += mp) {
        const __m512 v = _mm512_set1_ps(xi[k]);
        a = _mm512_fmadd_ps(v, _mm512_loadu_ps(s), a);
        b = _mm512_fmadd_ps(v, _mm512_loadu_ps(s + 16), b);
      }
      float* o = out + static_cast<std::size_t>(i) * mp + j;
      _mm512_storeu_ps(o, a);
      _mm512_storeu_ps(o + 16, b);
    }
  }
}

__attribute__((target("avx512f"))) inline __m512 expNonPositive512(__m512 x) {
  x = _mm512_max_ps(x, _mm512_set1_ps(-87.0f));
  const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693359375f), x);
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(-2.12194440e-4f), r);
  __m512 p = _mm512_set1_ps(1.9875691500e-4f);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.3981999507e-3f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(8.3334519073e-3f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(4.1665795894e-2f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.6666665459e-1f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(5.0000001201e-1f));
  p = _mm512_fmadd_ps(p, _mm512_mul_ps(r, r), _mm512_add_ps(r, _mm512_set1_ps(1.0f)));
  const __m512i e =
      _mm512_slli_epi32(_mm512_add_epi32(_mm512_cvtps_epi32(n), _mm512_set1_epi32(127)), 23);
  return _mm512_mul_ps(p, _mm512_castsi512_ps(e));
}

__attribute__((target("avx512f"))) void avx512RbfSums(const float* dots, int n, int mp,
                                                      const float* coef, const float* neg_g_sq,
                                                      float two_g, const float* g_x_sq,
                                                      double* out) {
  const __m512 tg = _mm512_set1_ps(two_g), zero = _mm512_setzero_ps();
  for (int i = 0; i < n; ++i) {
    const float* d = dots + static_cast<std::size_t>(i) * mp;
    const __m512 gx = _mm512_set1_ps(g_x_sq[i]);
    __m512 acc0 = _mm512_setzero_ps(), acc1 = _mm512_setzero_ps();
    for (int j = 0; j < mp; j += kPad) {
      __m512 a = _mm512_sub_ps(
          _mm512_fmadd_ps(tg, _mm512_loadu_ps(d + j), _mm512_loadu_ps(neg_g_sq + j)), gx);
      __m512 b = _mm512_sub_ps(
          _mm512_fmadd_ps(tg, _mm512_loadu_ps(d + j + 16), _mm512_loadu_ps(neg_g_sq + j + 16)), gx);
      a = expNonPositive512(_mm512_min_ps(a, zero));
      b = expNonPositive512(_mm512_min_ps(b, zero));
      acc0 = _mm512_fmadd_ps(a, _mm512_loadu_ps(coef + j), acc0);
      acc1 = _mm512_fmadd_ps(b, _mm512_loadu_ps(coef + j + 16), acc1);
    }
    alignas(64) float lanes[16];
    _mm512_store_ps(lanes, _mm512_add_ps(acc0, acc1));
    double sum = 0.0;
    for (float v : lanes) sum += v;
    out[i] = sum;
  }
}

#pragma GCC diagnostic pop

bool cpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#endif

}  // namespace

DotKernel::DotKernel(const float* sv, int m, int d) : m_(m), d_(d) {
  mp_ = (m + kPad - 1) / kPad * kPad;
  st_.assign(static_cast<std::size_t>(d) * mp_, 0.0f);
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < d; ++k)
      st_[static_cast<std::size_t>(k) * mp_ + j] = sv[static_cast<std::size_t>(j) * d + k];
}

bool DotKernel::supported(Impl impl) {
  switch (impl) {
    case Impl::kAuto:
    case Impl::kPortable:
      return true;
#ifdef HAF_HAVE_X86_DISPATCH
    case Impl::kAvx2:
      return cpuHasAvx2();
    case Impl::kAvx512:
      return cpuHasAvx512();
#else
    default:
      return false;
#endif
  }
  return false;
}

DotKernel::Impl DotKernel::resolved() const {
  if (impl_ != Impl::kAuto) return impl_;
#ifdef HAF_HAVE_X86_DISPATCH
  if (cpuHasAvx512()) return Impl::kAvx512;
  if (cpuHasAvx2()) return Impl::kAvx2;
#endif
  return Impl::kPortable;
}

void DotKernel::dotProducts(const float* x, int n, float* out) const {
  switch (resolved()) {
#ifdef HAF_HAVE_X86_DISPATCH
    case Impl::kAvx512:
      avx512Kernel(x, n, d_, st_.data(), mp_, out);
      return;
    case Impl::kAvx2:
      avx2Kernel(x, n, d_, st_.data(), mp_, out);
      return;
#endif
    default:
      portableKernel(x, n, d_, st_.data(), mp_, out);
  }
}

void DotKernel::rbfSums(const float* dots, int n, const float* coef, const float* neg_g_sq,
                        float two_g, const float* g_x_sq, double* out) const {
  switch (resolved()) {
#ifdef HAF_HAVE_X86_DISPATCH
    case Impl::kAvx512:
      avx512RbfSums(dots, n, mp_, coef, neg_g_sq, two_g, g_x_sq, out);
      return;
    case Impl::kAvx2:
      avx2RbfSums(dots, n, mp_, coef, neg_g_sq, two_g, g_x_sq, out);
      return;
#endif
    default:
      break;
  }
  for (int i = 0; i < n; ++i) {
    const float* d = dots + static_cast<std::size_t>(i) * mp_;
    double sum = 0.0;
    for (int j = 0; j < mp_; ++j)
      sum += coef[j] * std::exp(std::min(0.0f, two_g * d[j] + neg_g_sq[j] - g_x_sq[i]));
    out[i] = sum;
  }
}

const char* DotKernel::implementation() {
  DotKernel k;
  switch (k.resolved()) {
    case Impl::kAvx512:
      return "avx512";
    case Impl::kAvx2:
      return "avx2";
    default:
      return "portable";
  }
}

}  // namespace haf_grasp
