#pragma once
// A stop flag shared between whoever wants a run to stop (a signal handler, an
// HTTP cancel, a shutdown, a test) and the code that runs: a scenario checks it
// between control periods (scenario_runner.hpp, RunLimits), a sweep between
// points, a study between objective evaluations. Thread-safe and lock-free;
// checking it is one relaxed atomic load. study::CancellationToken is this type.

#include <atomic>

namespace floatarm::core {

class CancellationToken {
 public:
  void cancel() noexcept { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const noexcept { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace floatarm::core
