#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace floatarm::server::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), terminal_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(long done, long total) {
  const auto now = std::chrono::steady_clock::now();
  const auto interval = terminal_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(1000);
  if (drawn_ && done < total && now - last_draw_ < interval) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double remaining = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stderr, "\r%s [%.*s%*s] %ld/%ld %5.1f/s, %4.0f s left ", label_.c_str(), filled,
                 "##############################", kWidth - filled, "", done, total, rate, remaining);
  } else {
    std::fprintf(stderr, "%s: %ld/%ld (%.0f %%), %.1f/s, %.0f s left\n", label_.c_str(), done, total,
                 100.0 * fraction, rate, remaining);
  }
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (terminal_ && drawn_) std::fputc('\n', stderr);
}

}  // namespace floatarm::server::cli
