#pragma once
// Polls `done` every `poll` for at most `timeout`; false when it never held.
// For tests that wait on work running in other threads or processes.
#include <chrono>
#include <functional>
#include <thread>

namespace floatarm::testing {

inline bool eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::seconds(60),
                       std::chrono::milliseconds poll = std::chrono::milliseconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(poll);
  }
  return done();
}

}  // namespace floatarm::testing
