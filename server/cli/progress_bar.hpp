#pragma once
// Progress of long work on standard error: a redrawn bar when stderr is a
// terminal, plain lines (at most one per second, and the last) otherwise, so
// logs of non-interactive runs stay readable.

#include <chrono>
#include <string>

namespace floatarm::server::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  // done of total items; safe to call often (it draws at most ~10 times a second).
  void update(long done, long total);
  // Ends the bar's line.
  void finish();

 private:
  std::string label_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace floatarm::server::cli
