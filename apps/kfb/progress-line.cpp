// SPDX-License-Identifier: BSD-3-Clause
#include "progress-line.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace kfb::cli {

namespace {
ProgressLine::Observer& observer() {
  static ProgressLine::Observer o;
  return o;
}
}  // namespace

void ProgressLine::setObserver(Observer o) { observer() = std::move(o); }

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)),
      stage_(label_),
      enabled_(::isatty(STDERR_FILENO) != 0),
      start_(Clock::now()) {}

ProgressLine::~ProgressLine() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressLine::relabel(std::string label) {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
  label_ = std::move(label);
  stage_.rename(label_);
  start_ = Clock::now();
}

void ProgressLine::update(const std::string& label, long long done, long long total) {
  if (label != label_) relabel(label);
  update(done, total);
}

void ProgressLine::update(long long done, long long total) {
  if (observer() && total > 0) observer()(label_, done, total);
  if (!enabled_ || total <= 0) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double fraction = double(done) / double(total);
  char text[160];
  int used = std::snprintf(text, sizeof text, "%lld/%lld  %3.0f%%  %.1f s", done, total,
                           100 * fraction, elapsed);
  if (done > 0 && done < total && used > 0 && used < int(sizeof text))
    std::snprintf(text + used, sizeof text - std::size_t(used), ", ~%.0f s left",
                  elapsed * (1 / fraction - 1));
  draw(text, done >= total);
}

void ProgressLine::status(const std::string& text) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  char time[32];
  std::snprintf(time, sizeof time, "  %.1f s", elapsed);
  draw(text + time, false);
}

void ProgressLine::draw(const std::string& text, bool force) {
  const auto now = Clock::now();
  if (drawn_ && !force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  std::fprintf(stderr, "\r\033[K%s  %s", label_.c_str(), text.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace kfb::cli
