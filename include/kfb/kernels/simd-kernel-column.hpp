// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_SIMD_KERNEL_COLUMN_HPP_
#define KFB_KERNELS_SIMD_KERNEL_COLUMN_HPP_

#include <cstddef>

/// \cond INTERNAL
namespace kfb {

enum class KernelType;  // kfb/kernels/kernel.hpp

namespace internal {

/// \brief True when this CPU runs the AVX2/FMA kernel column (checked once, at run time).
///
/// The library is compiled for the baseline of its target (x86-64: SSE2) unless KFB_NATIVE_ARCH
/// is on; the one loop whose speed the feedback law's latency depends on is compiled a second
/// time for AVX2 and FMA and chosen at run time, so a portable build is as fast online as a
/// native one. The environment variable KFB_DISABLE_AVX2, set to anything, turns it off.
bool simdKernelColumnAvailable();

/// \brief out_i = k(x_i, y) for the `rows` points x_i stored column-major (x_i's j-th coordinate
/// at x[i + j·outer_stride]), with x_squared_norms_i = ‖x_i‖² given. Returns false, leaving
/// `out` untouched, when simdKernelColumnAvailable() is false.
///
/// exp is evaluated to within 2 ulp of the correctly rounded value (results below 2⁻¹⁰²²,
/// i.e. arguments below −708, are flushed to 0); NaN in x or y propagates to out.
bool simdKernelColumn(KernelType type,
                      double gamma,
                      const double* x,
                      std::ptrdiff_t rows,
                      std::ptrdiff_t outer_stride,
                      std::ptrdiff_t dim,
                      const double* x_squared_norms,
                      const double* y,
                      double* out);

/// \brief out_i = exp(t_i) for t_i ≤ 0 by the same AVX2 code (for tests and benchmarks);
/// false when simdKernelColumnAvailable() is false.
bool simdExpNonPositive(const double* t, std::ptrdiff_t n, double* out);

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_SIMD_KERNEL_COLUMN_HPP_
