// SPDX-License-Identifier: BSD-3-Clause
#include "progress-line.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace kfb::cli {

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), enabled_(::isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}

ProgressLine::~ProgressLine() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressLine::relabel(std::string label) {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
  label_ = std::move(label);
  start_ = Clock::now();
}

void ProgressLine::update(long long done, long long total) {
  if (!enabled_ || total <= 0) return;
  const auto now = Clock::now();
  if (drawn_ && done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = double(done) / double(total);
  std::fprintf(stderr, "\r\033[K%s  %lld/%lld  %3.0f%%  %.1f s", label_.c_str(), done, total,
               100 * fraction, elapsed);
  if (done > 0 && done < total)
    std::fprintf(stderr, ", ~%.0f s left", elapsed * (1 / fraction - 1));
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace kfb::cli
