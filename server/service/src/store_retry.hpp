#pragma once
// A study keeps going while the database is briefly away (a restart, a
// failover, the network): its driver retries each store call instead of
// recording a failed evaluation or failing the study, which would change
// the optimiser's path against an uninterrupted run. It gives up only once
// the study's stop token is set (a cancel, a shutdown, or the heartbeat
// finding the study's lease taken back): StoreAway then ends the run as
// interrupted, and the study resumes from its stored evaluations at the
// next claim, here or in another process (study_runner.cpp).

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "floatarm/study/cancellation.hpp"

namespace floatarm::server::service {

// The store did not answer before the run was stopped.
class StoreAway : public std::runtime_error {
 public:
  explicit StoreAway(const std::string& last_error)
      : std::runtime_error("the store did not answer: " + last_error) {}
};

// `work()` until it returns. A std::runtime_error (what both backends throw
// when the database cannot be reached or a statement fails) is retried after
// 50 ms, doubling up to 2 s, while `stop` is not set; programming errors
// (std::logic_error) are not retried.
template <class Work>
auto until_the_store_answers(const study::CancellationToken& stop, Work&& work) -> decltype(work()) {
  constexpr auto kFirstWait = std::chrono::milliseconds(50);
  constexpr auto kLongestWait = std::chrono::milliseconds(2000);
  constexpr auto kStep = std::chrono::milliseconds(10);
  auto wait = kFirstWait;
  for (;;) {
    try {
      return work();
    } catch (const StoreAway&) {
      throw;
    } catch (const std::runtime_error& error) {
      if (stop.cancelled()) throw StoreAway(error.what());
      for (auto slept = std::chrono::milliseconds(0); slept < wait && !stop.cancelled(); slept += kStep) {
        std::this_thread::sleep_for(kStep);
      }
      if (stop.cancelled()) throw StoreAway(error.what());
      wait = std::min(wait * 2, kLongestWait);
    }
  }
}

}  // namespace floatarm::server::service
