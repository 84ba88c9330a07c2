#include "floatarm/study/schedule_bound.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <set>
#include <span>
#include <thread>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/grid_objective.hpp"
#include "floatarm/study/optimizer.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "schedule_bound_summary.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

constexpr double kLastInstantPercent = 96.0;  // T_last of the paper, the even starts' end

// A first movement's error with a failed or unfinished movement counted as the
// grid objective's penalty (grid_objective.hpp), so the searches see a number.
const double kFailedErrorM = ObjectiveSpec{}.failed_point_error_m;

struct FirstMovement {
  double error_m = kFailedErrorM;
  bool completed = false;  // the movement ran to its end with a finite error
  std::vector<double> instants_percent;  // the updates performed, % of its duration
};

// The scenario's first movement only: servoing is off, nothing is recorded.
core::ScenarioSpec first_movement_only(core::ScenarioSpec spec) {
  spec.servoing.max_servos = 0;
  spec.record.trajectory = false;
  return spec;
}

FirstMovement run_first(core::ScenarioSpec spec, core::UpdateSchedule schedule, const CancellationToken* cancel) {
  spec.schedule = std::move(schedule);
  FirstMovement out;
  core::ScenarioResult r;
  try {
    r = core::run_scenario(spec, core::RunLimits{cancel});
  } catch (const std::exception&) {
    return out;  // the penalty
  }
  if (r.movements.empty()) return out;
  const core::MovementResult& m = r.movements.front();
  if (m.completed && std::isfinite(m.error_m)) {
    out.error_m = m.error_m;
    out.completed = true;
  }
  for (double t : m.update_times_s) {
    // The instant of a performed update, as a percentage the controller maps back to
    // the same control tick (ik_updating_controller.cpp rounds up to a tick).
    out.instants_percent.push_back(100.0 * (t - m.start_time_s) / m.duration_s);
  }
  return out;
}

core::UpdateSchedule heuristic_with(const core::ScenarioSpec& spec, const core::HeuristicCoefficients& c) {
  core::HeuristicUpdates h;
  if (const auto* own = std::get_if<core::HeuristicUpdates>(&spec.schedule)) h = *own;
  h.coefficients = c;
  return h;
}

// One search's objective: n instants in [0, 100] %, the error of the first movement.
class InstantsProblem final : public Problem {
 public:
  InstantsProblem(const core::ScenarioSpec& spec, const CancellationToken* cancel)
      : spec_(spec), cancel_(cancel) {}
  double evaluate(const std::vector<double>& x, std::span<double>) override {
    ++evaluations;
    const FirstMovement m = run_first(spec_, core::ExplicitUpdates{x}, cancel_);
    consider(m);
    return m.error_m;
  }
  bool stop_requested() const override { return cancel_ != nullptr && cancel_->cancelled(); }
  void consider(const FirstMovement& m) {
    if (!best || m.error_m < best->error_m) best = m;
  }

  std::optional<FirstMovement> best;
  int evaluations = 0;

 private:
  const core::ScenarioSpec& spec_;
  const CancellationToken* cancel_;
};

// The nine coefficients fitted to one scenario, with at most `most_updates`
// updates: left free, the family reaches a small error with hundreds of
// updates (a divisor of 60 and a tiny c_f), which says nothing about the
// formula at the update counts it is used with. More updates than that are
// refused with a penalty that grows with the excess, to lead the search back.
class FamilyProblem final : public Problem {
 public:
  FamilyProblem(const core::ScenarioSpec& spec, const CancellationToken* cancel, int most_updates)
      : spec_(spec), cancel_(cancel), most_updates_(most_updates) {}
  double evaluate(const std::vector<double>& x, std::span<double>) override {
    ++evaluations;
    core::HeuristicCoefficients c;
    for (std::size_t i = 0; i < kAllCoefficients.size(); ++i) set(c, kAllCoefficients[i], x[i]);
    try {
      core::validate(c);
    } catch (const SpecError&) {  // outside the family (e.g. a0 + a1 > 100 %): the penalty
      return kFailedErrorM;
    }
    const FirstMovement m = run_first(spec_, heuristic_with(spec_, c), cancel_);
    const int updates = static_cast<int>(m.instants_percent.size());
    if (updates > most_updates_) return kFailedErrorM + 0.01 * (updates - most_updates_);
    if (!best || m.error_m < best->error_m) {
      best = m;
      coefficients = c;
    }
    return m.error_m;
  }
  bool stop_requested() const override { return cancel_ != nullptr && cancel_->cancelled(); }

  std::optional<FirstMovement> best;
  core::HeuristicCoefficients coefficients;
  int evaluations = 0;

 private:
  const core::ScenarioSpec& spec_;
  const CancellationToken* cancel_;
  int most_updates_;
};

StoppingCriteria budget(int maxeval) {
  StoppingCriteria s;
  s.max_evaluations = maxeval;
  s.xtol_rel = 1e-6;
  return s;
}

// n instants evenly from `first` to T_last (n = 1: at T_last).
std::vector<double> even_start(int n, double first) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    x.push_back(n == 1 ? kLastInstantPercent : first + (kLastInstantPercent - first) * i / (n - 1));
  }
  return x;
}

ScenarioBound bound_one(const ScheduleBoundSpec& spec, const SweepGrid& grid, std::uint64_t index,
                        const CancellationToken* cancel, std::uint64_t& runs) {
  ScenarioBound out;
  const SweepPoint point = grid.point(index);
  out.index = index;
  out.mass_ratio = point.mass_ratio;
  out.target_m = point.target_m;
  core::ScenarioSpec scenario;
  try {
    scenario = first_movement_only(grid.scenario(point));
  } catch (const std::exception& e) {
    out.error = e.what();
    return out;
  }
  OptimizerSpec optimizer;
  optimizer.algorithm = spec.algorithm;

  out.no_update_error_m = run_first(scenario, core::NoUpdates{}, cancel).error_m;
  ++runs;
  // Each compared set's own first movement.
  std::vector<FirstMovement> compared_runs;
  for (const NamedCoefficients& set : spec.compare) {
    compared_runs.push_back(run_first(scenario, heuristic_with(scenario, set.coefficients), cancel));
    ++runs;
  }
  // The family fitted to this scenario alone, searched from each compared set
  // (so it is never worse than one of them), with no more updates than the
  // compared set that uses the most here.
  std::optional<FirstMovement> family_run;
  if (spec.fit_family) {
    int most_updates = 1;
    for (const FirstMovement& m : compared_runs) {
      most_updates = std::max(most_updates, static_cast<int>(m.instants_percent.size()));
    }
    FamilyProblem problem(scenario, cancel, most_updates);
    OptimizerBox box;
    for (const CoefficientInfo& info : kCoefficientTable) {
      box.lower.push_back(info.default_bounds.lower);
      box.upper.push_back(info.default_bounds.upper);
    }
    for (const NamedCoefficients& set : spec.compare) {
      std::vector<double> start;
      for (const CoefficientInfo& info : kCoefficientTable) start.push_back(set.coefficients.*info.member);
      for (std::size_t i = 0; i < start.size(); ++i) start[i] = std::clamp(start[i], box.lower[i], box.upper[i]);
      make_nlopt_optimizer(spec.algorithm, budget(spec.family_maxeval), optimizer)->minimize(box, start, {}, problem);
    }
    runs += static_cast<std::uint64_t>(problem.evaluations);
    if (problem.best) {
      family_run = problem.best;
      FamilyFit fit;
      fit.error_m = problem.best->error_m;
      fit.num_updates = static_cast<int>(problem.best->instants_percent.size());
      fit.coefficients = problem.coefficients;
      fit.evaluations = problem.evaluations;
      out.family = fit;
    }
  }

  // Every n: the asked ones and each heuristic's NUM_u here (>= 1).
  std::set<int> counts(spec.num_updates.begin(), spec.num_updates.end());
  std::vector<const FirstMovement*> heuristics;
  for (const FirstMovement& m : compared_runs) heuristics.push_back(&m);
  if (family_run) heuristics.push_back(&*family_run);
  for (const FirstMovement* m : heuristics) {
    if (!m->instants_percent.empty()) counts.insert(static_cast<int>(m->instants_percent.size()));
  }
  const double first_even = compared_runs.front().instants_percent.empty()
                                ? 60.0
                                : compared_runs.front().instants_percent.front();
  FirstMovement best_so_far{out.no_update_error_m, true, {}};  // at most 0 updates
  for (int n : counts) {
    if (cancel != nullptr && cancel->cancelled()) break;
    InstantsProblem problem(scenario, cancel);
    InstantsBest best;
    best.num_updates = n;
    std::vector<std::vector<double>> starts = {even_start(n, first_even)};
    for (const FirstMovement* m : heuristics) {
      if (static_cast<int>(m->instants_percent.size()) != n) continue;
      problem.consider(*m);  // its own error is reachable with n instants
      starts.push_back(m->instants_percent);
      best.searched_from_compared = true;
    }
    const OptimizerBox box{std::vector<double>(static_cast<std::size_t>(n), 0.0),
                           std::vector<double>(static_cast<std::size_t>(n), 100.0)};
    for (const std::vector<double>& start : starts) {
      make_nlopt_optimizer(spec.algorithm, budget(spec.maxeval), optimizer)->minimize(box, start, {}, problem);
    }
    runs += static_cast<std::uint64_t>(problem.evaluations);
    // At most n updates: fewer are allowed (instants may merge on one control tick).
    if (problem.best && problem.best->error_m < best_so_far.error_m) best_so_far = *problem.best;
    best.error_m = best_so_far.error_m;
    best.performed_updates = static_cast<int>(best_so_far.instants_percent.size());
    best.at_percent = best_so_far.instants_percent;
    best.evaluations = problem.evaluations;
    out.best.push_back(std::move(best));
  }

  // Best with at most k updates (k = 0: no update).
  const auto best_at_most = [&](int k) {
    double b = out.no_update_error_m;
    for (const InstantsBest& i : out.best) {
      if (i.num_updates <= k) b = std::min(b, i.error_m);
    }
    return b;
  };
  for (std::size_t s = 0; s < spec.compare.size(); ++s) {
    ComparedAtScenario c;
    c.name = spec.compare[s].name;
    c.error_m = compared_runs[s].error_m;
    c.num_updates = static_cast<int>(compared_runs[s].instants_percent.size());
    c.best_error_m = std::min(c.error_m, best_at_most(c.num_updates));
    c.regret_m = c.error_m - c.best_error_m;
    c.completed = compared_runs[s].completed;
    out.compared.push_back(c);
  }
  if (out.family) {
    out.family->best_error_m = std::min(out.family->error_m, best_at_most(out.family->num_updates));
  }
  return out;
}

}  // namespace

ScheduleBoundResult schedule_bound(const ScheduleBoundSpec& spec, const ScheduleBoundOptions& options) {
  schedule_bound_cost(spec);
  const auto start = std::chrono::steady_clock::now();
  const SweepGrid grid(spec.grid);
  ScheduleBoundResult result;
  result.scenarios.resize(grid.size());

  std::atomic<std::uint64_t> next{0};
  std::atomic<std::uint64_t> runs{0};
  std::mutex mutex;
  std::condition_variable changed;
  std::uint64_t done = 0;      // guarded by mutex
  unsigned running = 0;        // guarded by mutex
  std::exception_ptr failure;  // guarded by mutex
  const auto stopped = [&] { return options.cancel != nullptr && options.cancel->cancelled(); };
  const auto work = [&] {
    try {
      for (std::uint64_t i; !stopped() && (i = next.fetch_add(1)) < grid.size();) {
        std::uint64_t scenario_runs = 0;
        ScenarioBound bound = bound_one(spec, grid, i, options.cancel, scenario_runs);
        runs += scenario_runs;
        std::lock_guard lock(mutex);
        result.scenarios[i] = std::move(bound);
        ++done;
        changed.notify_one();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
    }
    std::lock_guard lock(mutex);
    --running;
    changed.notify_one();
  };
  const unsigned threads = static_cast<unsigned>(
      std::max<std::uint64_t>(1, std::min<std::uint64_t>(resolve_threads(options.threads), grid.size())));
  std::vector<std::thread> workers;
  running = threads;
  for (unsigned t = 0; t < threads; ++t) workers.emplace_back(work);
  {
    std::unique_lock lock(mutex);
    std::uint64_t shown = UINT64_MAX;
    while (running > 0) {
      if (done != shown && options.progress) {
        shown = done;
        const std::uint64_t now_done = done;
        lock.unlock();
        options.progress(now_done, grid.size());
        lock.lock();
        continue;
      }
      changed.wait(lock);
    }
  }
  for (std::thread& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
  if (options.progress) options.progress(done, grid.size());
  result.cancelled = stopped() || done < grid.size();
  if (result.cancelled) {
    // Only whole scenarios count; a cancelled one is cut short.
    result.scenarios.clear();
  }
  result.by_mass_ratio = detail::summarise(spec, result.scenarios);
  result.runs = runs.load();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace floatarm::study
