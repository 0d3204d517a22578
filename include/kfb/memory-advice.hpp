// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_MEMORY_ADVICE_HPP_
#define KFB_MEMORY_ADVICE_HPP_

#include <cstddef>

namespace kfb::internal {

/// \brief Asks the OS to back a large buffer by huge pages (Linux: madvise(MADV_HUGEPAGE) on
/// the 2 MB-aligned part). VKOGA's Newton basis is hundreds of MB touched once per step; with
/// 4 KB pages the first-touch faults and TLB misses cost about 15 % of the run. A no-op where
/// unsupported, and when the library is used header-only (the call lives in libkfb).
void adviseHugePages(void* data, std::size_t bytes) noexcept;

}  // namespace kfb::internal

#endif  // KFB_MEMORY_ADVICE_HPP_
