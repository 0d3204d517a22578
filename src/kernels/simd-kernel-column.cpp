// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/kernels/simd-kernel-column.hpp"

#include <algorithm>
#include <cstdlib>

#include "kfb/kernels/kernel.hpp"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define KFB_SIMD_KERNEL_COLUMN_AVX2 1
#include <immintrin.h>
#endif

namespace kfb {
namespace internal {

#ifdef KFB_SIMD_KERNEL_COLUMN_AVX2
namespace {

#define KFB_AVX2 __attribute__((target("avx2,fma")))

/// exp(t) for t ∈ [−708, 0]: t = n·ln 2 + r with |r| ≤ ½ln 2 (Cody–Waite, ln 2 split in two),
/// eʳ by its Taylor polynomial of degree 13 (remainder < 2e-17), 2ⁿ built in the exponent bits.
/// Below −708 the result would be subnormal: 0. The comparisons keep NaN: max(lo, NaN) = NaN.
KFB_AVX2 inline __m256d expNonPositive(__m256d t) {
  const __m256d lowest = _mm256_set1_pd(-708.0);
  const __m256d round_magic = _mm256_set1_pd(6755399441055744.0);  // 1.5·2⁵², rounds to integers
  const __m256d tc = _mm256_max_pd(lowest, t);
  const __m256d z = _mm256_fmadd_pd(tc, _mm256_set1_pd(1.4426950408889634), round_magic);
  const __m256d n = _mm256_sub_pd(z, round_magic);
  __m256d r = _mm256_fnmadd_pd(n, _mm256_set1_pd(6.93147180369123816490e-01), tc);
  r = _mm256_fnmadd_pd(n, _mm256_set1_pd(1.90821492927058770002e-10), r);
  static constexpr double kInverseFactorials[] = {1.0 / 479001600.0,
                                                  1.0 / 39916800.0,
                                                  1.0 / 3628800.0,
                                                  1.0 / 362880.0,
                                                  1.0 / 40320.0,
                                                  1.0 / 5040.0,
                                                  1.0 / 720.0,
                                                  1.0 / 120.0,
                                                  1.0 / 24.0,
                                                  1.0 / 6.0,
                                                  0.5,
                                                  1.0,
                                                  1.0};
  __m256d p = _mm256_set1_pd(1.0 / 6227020800.0);
  for (const double c : kInverseFactorials) p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(c));
  // z's low mantissa bits hold n (two's complement): 2ⁿ has the biased exponent n + 1023.
  const __m256i n_bits = _mm256_sub_epi64(_mm256_castpd_si256(z), _mm256_castpd_si256(round_magic));
  const __m256i two_to_n =
      _mm256_slli_epi64(_mm256_add_epi64(n_bits, _mm256_set1_epi64x(1023)), 52);
  const __m256d value = _mm256_mul_pd(p, _mm256_castsi256_pd(two_to_n));
  return _mm256_andnot_pd(_mm256_cmp_pd(t, lowest, _CMP_LT_OQ), value);
}

/// The mask of lanes 0 … min(count, 4) − 1, for the loads and stores of a last partial group.
KFB_AVX2 inline __m256i firstLanes(std::ptrdiff_t count) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(std::min<std::ptrdiff_t>(4, count)),
                            _mm256_setr_epi64x(0, 1, 2, 3));
}

/// The kernel from the inner products ⟨xᵢ, y⟩ of four points.
KFB_AVX2 inline __m256d kernelValues(KernelType type,
                                     __m256d inner,
                                     __m256d x_squared_norms,
                                     __m256d y_squared_norm,
                                     __m256d minus_gamma) {
  if (type == KernelType::kLinear) return inner;
  // ‖x − y‖² = ‖x‖² + ‖y‖² − 2⟨x, y⟩, clamped at 0 against cancellation (max keeps NaN).
  const __m256d r2 = _mm256_max_pd(
      _mm256_setzero_pd(),
      _mm256_fnmadd_pd(_mm256_set1_pd(2.0), inner, _mm256_add_pd(x_squared_norms, y_squared_norm)));
  const __m256d radial = expNonPositive(_mm256_mul_pd(minus_gamma, r2));
  return type == KernelType::kGaussian ? radial : _mm256_mul_pd(inner, radial);
}

KFB_AVX2 void kernelColumnAvx2(KernelType type,
                               double gamma,
                               const double* x,
                               std::ptrdiff_t rows,
                               std::ptrdiff_t stride,
                               std::ptrdiff_t dim,
                               const double* x_squared_norms,
                               const double* y,
                               double* out) {
  double y_squared_norm = 0;
  for (std::ptrdiff_t j = 0; j < dim; ++j) y_squared_norm += y[j] * y[j];
  const __m256d yy = _mm256_set1_pd(y_squared_norm);
  const __m256d minus_gamma = _mm256_set1_pd(-gamma);
  std::ptrdiff_t i = 0;
  // Sixteen points at a time: four independent accumulators keep both FMA units busy.
  for (; i + 16 <= rows; i += 16) {
    __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
    const double* xj = x + i;
    for (std::ptrdiff_t j = 0; j < dim; ++j, xj += stride) {
      const __m256d yj = _mm256_broadcast_sd(y + j);
      a0 = _mm256_fmadd_pd(_mm256_loadu_pd(xj), yj, a0);
      a1 = _mm256_fmadd_pd(_mm256_loadu_pd(xj + 4), yj, a1);
      a2 = _mm256_fmadd_pd(_mm256_loadu_pd(xj + 8), yj, a2);
      a3 = _mm256_fmadd_pd(_mm256_loadu_pd(xj + 12), yj, a3);
    }
    const double* xx = x_squared_norms + i;
    _mm256_storeu_pd(out + i, kernelValues(type, a0, _mm256_loadu_pd(xx), yy, minus_gamma));
    _mm256_storeu_pd(out + i + 4, kernelValues(type, a1, _mm256_loadu_pd(xx + 4), yy, minus_gamma));
    _mm256_storeu_pd(out + i + 8, kernelValues(type, a2, _mm256_loadu_pd(xx + 8), yy, minus_gamma));
    _mm256_storeu_pd(out + i + 12,
                     kernelValues(type, a3, _mm256_loadu_pd(xx + 12), yy, minus_gamma));
  }
  // The rest four at a time, the last group masked (masked lanes are neither read nor written).
  for (; i < rows; i += 4) {
    const __m256i mask = firstLanes(rows - i);
    __m256d a = _mm256_setzero_pd();
    const double* xj = x + i;
    for (std::ptrdiff_t j = 0; j < dim; ++j, xj += stride)
      a = _mm256_fmadd_pd(_mm256_maskload_pd(xj, mask), _mm256_broadcast_sd(y + j), a);
    _mm256_maskstore_pd(
        out + i, mask,
        kernelValues(type, a, _mm256_maskload_pd(x_squared_norms + i, mask), yy, minus_gamma));
  }
}

KFB_AVX2 void expNonPositiveAvx2(const double* t, std::ptrdiff_t n, double* out) {
  for (std::ptrdiff_t i = 0; i < n; i += 4) {
    const __m256i mask = firstLanes(n - i);
    _mm256_maskstore_pd(out + i, mask, expNonPositive(_mm256_maskload_pd(t + i, mask)));
  }
}

#undef KFB_AVX2

bool cpuHasAvx2AndFma() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

}  // namespace

bool simdKernelColumnAvailable() {
  // KFB_DISABLE_AVX2 (any value) keeps the portable path, to compare the two on one machine.
  static const bool available = cpuHasAvx2AndFma() && !std::getenv("KFB_DISABLE_AVX2");
  return available;
}

bool simdKernelColumn(KernelType type,
                      double gamma,
                      const double* x,
                      std::ptrdiff_t rows,
                      std::ptrdiff_t outer_stride,
                      std::ptrdiff_t dim,
                      const double* x_squared_norms,
                      const double* y,
                      double* out) {
  if (!simdKernelColumnAvailable()) return false;
  kernelColumnAvx2(type, gamma, x, rows, outer_stride, dim, x_squared_norms, y, out);
  return true;
}

bool simdExpNonPositive(const double* t, std::ptrdiff_t n, double* out) {
  if (!simdKernelColumnAvailable()) return false;
  expNonPositiveAvx2(t, n, out);
  return true;
}

#else  // no AVX2 code for this target: the callers keep their portable Eigen path

bool simdKernelColumnAvailable() { return false; }
bool simdKernelColumn(KernelType,
                      double,
                      const double*,
                      std::ptrdiff_t,
                      std::ptrdiff_t,
                      std::ptrdiff_t,
                      const double*,
                      const double*,
                      double*) {
  return false;
}
bool simdExpNonPositive(const double*, std::ptrdiff_t, double*) { return false; }

#endif

}  // namespace internal
}  // namespace kfb
