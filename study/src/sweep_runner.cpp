#include "floatarm/study/sweep_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <thread>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/canonical_spec.hpp"

namespace floatarm::study {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What the workers and the delivering thread share.
struct Shared {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<PointResult> finished;  // guarded by mutex
  unsigned running = 0;              // guarded by mutex
  std::exception_ptr worker_error;   // guarded by mutex: the first one
};

void work(const SweepGrid& grid, const std::vector<std::uint64_t>& order,
          const SweepOptions& options, Shared& shared) {
  try {
    while (!shared.stop.load() && !(options.cancel != nullptr && options.cancel->cancelled())) {
      const std::size_t i = shared.next.fetch_add(1);
      if (i >= order.size()) break;
      PointResult result = evaluate_point(grid, order[i], options.cache, core::RunLimits{options.cancel});
      if (result.stopped) break;  // cancelled while it ran: not done
      std::lock_guard lock(shared.mutex);
      shared.finished.push_back(std::move(result));
      shared.ready.notify_one();
    }
  } catch (...) {  // the cache failed: stop the sweep, rethrown by run_sweep
    std::lock_guard lock(shared.mutex);
    if (!shared.worker_error) shared.worker_error = std::current_exception();
    shared.stop.store(true);
  }
  std::lock_guard lock(shared.mutex);
  --shared.running;
  shared.ready.notify_one();
}

}  // namespace

unsigned resolve_threads(unsigned threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

PointResult evaluate_point(const SweepGrid& grid, std::uint64_t index, EvaluationCache* cache,
                           const core::RunLimits& limits) {
  PointResult out;
  out.point = grid.point(index);
  core::ScenarioSpec scenario;
  std::string key;
  try {
    scenario = grid.scenario(out.point);
  } catch (const core::SpecError& e) {
    out.failed = true;
    out.error = e.what();
    out.error_field = e.field();
    return out;
  }
  if (cache != nullptr) {
    key = scenario_key(scenario);
    if (std::optional<core::ScenarioResult> hit = cache->find(key)) {
      out.cached = true;
      out.result = std::move(*hit);
      return out;
    }
  }
  const Clock::time_point start = Clock::now();
  try {
    out.result = core::run_scenario(scenario, limits);
    out.stopped = out.result.termination == core::Termination::Stopped &&
                  limits.stop != nullptr && limits.stop->cancelled();
  } catch (const core::SpecError& e) {
    out.failed = true;
    out.error = e.what();
    out.error_field = e.field();
  } catch (const std::exception& e) {
    out.failed = true;
    out.error = e.what();
  } catch (...) {
    out.failed = true;
    out.error = "unknown exception";
  }
  out.wall_time_s = seconds_since(start);
  if (cache != nullptr && !out.failed && out.result.termination != core::Termination::Stopped) {
    cache->store(key, out.result);
  }
  return out;
}

SweepResult run_sweep(const SweepGrid& grid, const SweepOptions& options) {
  const Clock::time_point start = Clock::now();
  std::vector<std::uint64_t> order = options.indices;
  if (order.empty()) {
    order.resize(grid.size());
    std::iota(order.begin(), order.end(), std::uint64_t{0});
  }
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (order[i] >= grid.size()) {
      throw core::SpecError("indices[" + std::to_string(i) + "]",
                            "must be < " + std::to_string(grid.size()) + ", the sweep's size");
    }
  }

  SweepResult result;
  result.total = order.size();
  Shared shared;
  const unsigned workers = static_cast<unsigned>(
      std::min<std::uint64_t>(resolve_threads(options.threads), order.size()));
  shared.running = workers;
  std::vector<std::thread> threads;
  threads.reserve(workers);
  // Joins the workers however this function is left.
  struct Join {
    Shared& shared;
    std::vector<std::thread>& threads;
    ~Join() {
      shared.stop.store(true);
      for (std::thread& t : threads) t.join();
    }
  } join{shared, threads};
  for (unsigned k = 0; k < workers; ++k) {
    threads.emplace_back(work, std::cref(grid), std::cref(order), std::cref(options),
                         std::ref(shared));
  }

  SweepProgress progress;
  progress.total = result.total;
  for (;;) {
    std::deque<PointResult> batch;
    bool finished = false;
    {
      std::unique_lock lock(shared.mutex);
      shared.ready.wait(lock, [&] { return !shared.finished.empty() || shared.running == 0; });
      batch.swap(shared.finished);
      finished = shared.running == 0;
      if (finished && shared.worker_error) std::rethrow_exception(shared.worker_error);
    }
    for (PointResult& point : batch) {
      ++result.done;
      result.failed += point.failed ? 1 : 0;
      result.cached += point.cached ? 1 : 0;
      if (options.sink != nullptr) options.sink->on_point(point);
      if (options.progress != nullptr) {
        progress.done = result.done;
        progress.failed = result.failed;
        progress.cached = result.cached;
        progress.elapsed_s = seconds_since(start);
        progress.rate_per_s = progress.elapsed_s > 0.0 ? progress.done / progress.elapsed_s : 0.0;
        progress.eta_s = progress.rate_per_s > 0.0
                             ? (progress.total - progress.done) / progress.rate_per_s
                             : std::numeric_limits<double>::infinity();
        options.progress->on_progress(progress);
      }
      if (options.keep_results) result.points.push_back(std::move(point));
    }
    if (finished) break;
  }
  result.cancelled = result.done < result.total;
  std::sort(
      result.points.begin(), result.points.end(),
      [](const PointResult& a, const PointResult& b) { return a.point.index < b.point.index; });
  result.wall_time_s = seconds_since(start);
  return result;
}

}  // namespace floatarm::study
