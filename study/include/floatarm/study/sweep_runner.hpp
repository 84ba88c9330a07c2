#pragma once
// Runs a sweep's points on a pool of worker threads. Each point's result is a
// pure function of its scenario (core::run_scenario), so the results are
// bitwise identical for any number of threads and any order.
//
// Threads: `threads` workers compute points; the thread that called run_sweep
// delivers every finished point to the PointSink and the progress to the
// SweepProgressSink, so sinks are called from that one thread only, never
// concurrently (an SQLite connection or a terminal needs no locking). The
// EvaluationCache is called from the workers (it must be thread-safe).
//
// A point whose run throws (an invalid scenario from a field axis, anything
// else) becomes a failed point carrying the message; the sweep goes on.
// Cancellation is checked by each worker before it takes the next point and by
// each running point between its control periods (core::RunLimits), so a
// cancelled sweep stops within milliseconds; a point it stops is not delivered
// (it is not done) and not cached. An exception thrown by a sink
// stops the workers and is rethrown from run_sweep.

#include <cstdint>
#include <string>
#include <vector>

#include "floatarm/core/scenario_result.hpp"
#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/evaluation_cache.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::study {

struct PointResult {
  SweepPoint point;
  bool failed = false;       // the run threw; `result` is default
  std::string error;         // what() of what it threw
  std::string error_field;   // SpecError::field() when it was one
  bool cached = false;       // taken from the cache
  bool stopped = false;      // its run was stopped by the cancel: no result, not done
  double wall_time_s = 0.0;  // of the run (0 when cached)
  core::ScenarioResult result;
};

struct SweepProgress {
  std::uint64_t done = 0;   // finished points (failed and cached included)
  std::uint64_t total = 0;  // points this run will compute
  std::uint64_t failed = 0;
  std::uint64_t cached = 0;
  double elapsed_s = 0.0;
  double rate_per_s = 0.0;  // done / elapsed
  double eta_s = 0.0;       // (total − done) / rate; infinity before the first point
};

class PointSink {
 public:
  virtual ~PointSink() = default;
  virtual void on_point(const PointResult& point) = 0;  // in completion order
};

class SweepProgressSink {
 public:
  virtual ~SweepProgressSink() = default;
  virtual void on_progress(const SweepProgress& progress) = 0;  // after every point
};

struct SweepOptions {
  unsigned threads = 0;                       // 0 = std::thread::hardware_concurrency(), >= 1
  EvaluationCache* cache = nullptr;           // optional
  PointSink* sink = nullptr;                  // optional
  SweepProgressSink* progress = nullptr;      // optional
  const CancellationToken* cancel = nullptr;  // optional
  // The point indices to compute, in this order; empty = all. Lets a restarted
  // sweep skip the points it has (and tests shuffle the order).
  std::vector<std::uint64_t> indices;
  bool keep_results = true;  // false: only the sink sees the points
};

struct SweepResult {
  std::uint64_t total = 0;  // points asked for
  std::uint64_t done = 0;
  std::uint64_t failed = 0;
  std::uint64_t cached = 0;
  bool cancelled = false;  // stopped before every point was done
  double wall_time_s = 0.0;
  std::vector<PointResult> points;  // sorted by point index (when keep_results)
};

// The number of workers `threads` asks for (0 = one per core, at least 1).
unsigned resolve_threads(unsigned threads);

// One point, on the calling thread (what each worker does), its run bounded by
// `limits` (core::RunLimits): once limits.stop is cancelled the run stops
// between control periods and the point is `stopped`. A run that ends
// Termination::Stopped is never cached.
PointResult evaluate_point(const SweepGrid& grid, std::uint64_t index,
                           EvaluationCache* cache = nullptr, const core::RunLimits& limits = {});

// Throws SpecError for an index outside the grid; otherwise only what a sink throws.
SweepResult run_sweep(const SweepGrid& grid, const SweepOptions& options = {});

}  // namespace floatarm::study
