// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_MEMORY_LIMIT_HPP_
#define KFB_MEMORY_LIMIT_HPP_

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "kfb/errors.hpp"

/// \file
/// \brief The memory limit the library checks before its large allocations (the dense Riccati
/// solve, the modal analysis, the collocation factors, VKOGA's Newton basis, the output grids):
/// a request that would not fit is refused up front with the estimate, instead of ending in
/// std::bad_alloc or the kernel's OOM killer after minutes of work.
///
/// The limit is the machine's available memory at the time of the check (Linux: MemAvailable of
/// /proc/meminfo) unless set by setMemoryLimit(). It applies to each computation on its own:
/// solves running in parallel threads each check their own need against it.

namespace kfb {

/// \brief A computation would need more memory than the limit. It is an InvalidArgument: the
/// request is too large for this machine (or for the limit the caller set), so it is refused
/// before anything is allocated.
class MemoryLimitError : public InvalidArgument {
 public:
  MemoryLimitError(const std::string& what, double required_bytes, double limit_bytes)
      : InvalidArgument(what), required_(required_bytes), limit_(limit_bytes) {}
  double requiredBytes() const { return required_; }
  double limitBytes() const { return limit_; }

 private:
  double required_, limit_;
};

/// \brief "1.5 GB", "740 MB", "3.2e+04 TB": decimal units, 2–3 significant digits.
inline std::string formatBytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  while (u < 4 && bytes >= 1000) bytes /= 1000, ++u;
  char text[32];
  std::snprintf(text, sizeof text, bytes < 100 ? "%.2g %s" : "%.3g %s", bytes, units[u]);
  return text;
}

/// \brief The machine's available memory in bytes (MemAvailable of /proc/meminfo), or 0 if it
/// cannot be read (then no limit is applied unless one is set).
inline double availableMemoryBytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (meminfo >> key >> kb >> unit)
    if (key == "MemAvailable:") return 1024 * kb;
  return 0;
}

namespace internal {
inline std::atomic<double>& memoryLimitSetting() {
  static std::atomic<double> bytes{0};
  return bytes;
}
}  // namespace internal

/// \brief Sets the memory limit in bytes for all later checks (0: back to the available memory).
/// \throws InvalidArgument for a negative or non-finite value
inline void setMemoryLimit(double bytes) {
  if (!(bytes >= 0) || bytes > 1e30)
    throw InvalidArgument(
        "memory limit = " + std::to_string(bytes) +
        " is out of range: expected a number of bytes >= 0 (0: available memory)");
  internal::memoryLimitSetting() = bytes;
}

/// \brief The limit requireMemory() checks against, in bytes (0: none known), and where it
/// comes from.
inline double memoryLimitBytes(std::string* source = nullptr) {
  const double set = internal::memoryLimitSetting();
  if (source) *source = set > 0 ? "the memory limit set" : "the available memory";
  return set > 0 ? set : availableMemoryBytes();
}

/// \brief Refuses a computation that would need more than the memory limit.
/// \param[in] what the computation and its size, e.g. "the dense Riccati solve for N = 4964"
/// \param[in] bytes its estimated peak memory
/// \throws MemoryLimitError "<what> needs about 4.1 GB, more than the available memory (2.0 GB)"
inline void requireMemory(const std::string& what, double bytes) {
  std::string source;
  const double limit = memoryLimitBytes(&source);
  if (limit > 0 && !(bytes <= limit))  // NaN and Inf estimates are refused too
    throw MemoryLimitError(what + " needs about " + formatBytes(bytes) + ", more than " + source +
                               " (" + formatBytes(limit) + ")",
                           bytes, limit);
}

}  // namespace kfb

#endif  // KFB_MEMORY_LIMIT_HPP_
