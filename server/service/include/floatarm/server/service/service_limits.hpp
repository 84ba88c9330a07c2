#pragma once
// The limits and sizes `floatarm serve` runs with (docs/api.md lists the flags).

#include <cstddef>
#include <cstdint>
#include <optional>

namespace floatarm::server::service {

struct ServiceLimits {
  // Worker threads: none given = one per core; 0 = none (a front end only).
  std::optional<unsigned> workers;
  std::uint64_t queue_limit = 200000;        // queued units (jobs + points + studies) before 429
  std::uint64_t max_sweep_points = 100000;   // points in one sweep before 413
  int max_attempts = 3;                      // claims of one unit; a lease passing on the last fails it
  std::uint64_t point_batch = 16;            // sweep points one worker claims (and finishes) at once
  std::size_t max_trajectory_samples = 2000; // held while a job runs and stored (decimated)
  // Simulated time per scenario (a job, a sweep point, a study's scenario), s:
  // a spec whose worst case passes it is refused (422); a run that velocity
  // time scaling stretches past it ends stopped. The paper's cases take 60 s.
  double max_simulated_time_s = 3600.0;
  std::size_t max_heuristic_points = 10000;  // per /heuristics request
  std::int64_t idempotency_key_ttl_ms = 24 * 3600 * 1000;  // a key is kept this long
};

}  // namespace floatarm::server::service
