#pragma once
// A cancellation flag shared between whoever wants a sweep or a study to stop
// (a signal handler, an HTTP request, a test) and the workers, which check it
// between points and between objective evaluations. Thread-safe; lock-free.

#include <atomic>

namespace floatarm::study {

class CancellationToken {
 public:
  void cancel() noexcept { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const noexcept { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace floatarm::study
