// The reproduction's scenarios (§8–10), run together on the sweep runner
// (scenario_batch.hpp), and their results gathered into ReproductionResults.

#include "floatarm/study/paper_reproduction.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/scenario_batch.hpp"
#include "floatarm/study/statistics.hpp"

namespace floatarm::study {
namespace {

using core::EocMode;
using core::FixedUpdates;
using core::HeuristicUpdates;
using core::NoUpdates;
using core::ScenarioResult;
using core::ScenarioSpec;
using core::SingleUpdate;
using core::UpdateSchedule;
using core::Vec3;

ScenarioSpec paper(double mass_ratio, double x_cm, double y_cm) {
  ScenarioSpec spec;
  spec.model = core::paper_model_spec(mass_ratio);
  spec.target_m = Vec3(x_cm / 100.0, y_cm / 100.0, 0.0);
  return spec;
}

// The first movement only: no servos.
ScenarioSpec first_movement(ScenarioSpec spec) {
  spec.servoing.max_servos = 0;
  return spec;
}

// The scenarios to run, each with the place its result goes: add() queues a
// scenario, and run() fills every place once the batch has run.
class Plan {
 public:
  void add(ScenarioSpec spec, ScenarioResult* result) {
    scenarios_.push_back(std::move(spec));
    places_.push_back(result);
  }
  std::size_t size() const { return scenarios_.size(); }

  void run(const std::function<void(int, int)>& progress, unsigned threads) {
    ScenarioBatchOptions options;
    options.threads = threads;
    if (progress) {
      options.progress = [&progress](std::uint64_t done, std::uint64_t total) {
        progress(static_cast<int>(done), static_cast<int>(total));
      };
    }
    std::vector<ScenarioResult> results = run_scenarios(scenarios_, options);
    for (std::size_t i = 0; i < results.size(); ++i) *places_[i] = std::move(results[i]);
  }

 private:
  std::vector<ScenarioSpec> scenarios_;
  std::vector<ScenarioResult*> places_;
};

// Everything the report shows, and the runs behind it.
struct Runs {
  ReproductionResults results;
  // The mass-ratio scan (claim 3): [R_M][cell], first movement only.
  std::array<std::array<ScenarioResult, 25>, kScanMassRatios.size()> scan;
  // Fig. 13: [target][spacing][start], first movement only.
  std::array<std::array<std::array<ScenarioResult, kFig13Starts>, 3>, 2> fig13;
};

void plan_tables_i_and_ii(Plan& plan, ReproductionResults& r) {
  for (int row = 0; row < 5; ++row) {
    for (int col = 0; col < 5; ++col) {
      const double x = kPaperGridCm[col], y = kPaperGridCm[4 - row];
      plan.add(paper(25.0, x, y), &r.table_i[row][col]);
      plan.add(paper(3.0, x, y), &r.table_ii[row][col]);
      ScenarioSpec plain = paper(3.0, x, y);
      plain.schedule = NoUpdates{};
      plan.add(plain, &r.table_ii_no_update[row][col]);
    }
  }
}

void plan_mass_ratio_scan(Plan& plan, Runs& runs) {
  for (std::size_t m = 0; m < kScanMassRatios.size(); ++m) {
    std::size_t cell = 0;
    for (double x : kPaperGridCm) {
      for (double y : kPaperGridCm) {
        plan.add(first_movement(paper(kScanMassRatios[m], x, y)), &runs.scan[m][cell++]);
      }
    }
  }
}

// Table III: EOC off, by the §10 rule, and on for the movements after the first (threshold 0).
void plan_table_iii(Plan& plan, ReproductionResults& r) {
  for (int p = 0; p < 2; ++p) {
    ScenarioSpec spec = paper(3.0, kTableIIITargetsCm[p][0], kTableIIITargetsCm[p][1]);
    spec.eoc.mode = EocMode::Off;
    plan.add(spec, &r.table_iii[p][kEocOff]);
    spec.eoc.mode = EocMode::PaperRule;
    plan.add(spec, &r.table_iii[p][kEocPaperRule]);
    spec.eoc.threshold_fraction = 0.0;
    plan.add(spec, &r.table_iii[p][kEocEveryServo]);
  }
}

// §8.2 at (0, 100) cm, R_M = 3, first movement only; in TimingCase order.
void plan_timing(Plan& plan, ReproductionResults& r) {
  const UpdateSchedule schedules[kTimingCases] = {NoUpdates{},
                                                  SingleUpdate{80.0},
                                                  FixedUpdates{80.0, 2.5, 82.5},
                                                  FixedUpdates{80.0, 2.5, 97.5},
                                                  FixedUpdates{60.0, 2.5, 97.5},
                                                  HeuristicUpdates{}};
  for (int i = 0; i < kTimingCases; ++i) {
    ScenarioSpec spec = first_movement(paper(3.0, 0, 100));
    spec.schedule = schedules[i];
    plan.add(spec, &r.timing[i]);
  }
}

// Fig. 13: first-movement error against the start of updating.
void plan_fig13(Plan& plan, Runs& runs) {
  for (int target = 0; target < 2; ++target) {
    for (int s = 0; s < 3; ++s) {
      for (int k = 0; k < kFig13Starts; ++k) {
        ScenarioSpec spec =
            first_movement(paper(3.0, kFig13TargetsCm[target][0], kFig13TargetsCm[target][1]));
        spec.schedule = FixedUpdates{static_cast<double>(fig13_start_percent(k)),
                                     kFig13SpacingsPercent[s], 97.5};
        plan.add(spec, &runs.fig13[target][s][k]);
      }
    }
  }
}

// What the report shows of the first-movement runs: the scan's means and Fig. 13's errors.
void summarise_first_movements(Runs& runs) {
  for (std::size_t m = 0; m < kScanMassRatios.size(); ++m) {
    std::vector<double> errors;
    for (const ScenarioResult& run : runs.scan[m]) {
      const double e = first_error_cm(run);
      if (std::isfinite(e)) errors.push_back(e);
    }
    runs.results.mean_first_error_cm[m] = mean(errors);
  }
  for (int target = 0; target < 2; ++target) {
    for (int s = 0; s < 3; ++s) {
      for (int k = 0; k < kFig13Starts; ++k) {
        runs.results.fig13_cm[target][s][k] = first_error_cm(runs.fig13[target][s][k]);
      }
    }
  }
}

}  // namespace

ReproductionReport reproduce_paper(const std::function<void(int, int)>& progress,
                                   unsigned threads) {
  const auto start = std::chrono::steady_clock::now();
  auto runs = std::make_unique<Runs>();  // ~330 results: not on the stack
  Plan plan;
  plan_tables_i_and_ii(plan, runs->results);
  plan_mass_ratio_scan(plan, *runs);
  plan_table_iii(plan, runs->results);
  plan_timing(plan, runs->results);
  plan_fig13(plan, *runs);
  plan.run(progress, threads);
  summarise_first_movements(*runs);

  ReproductionReport report;
  report.scenarios_run = static_cast<int>(plan.size());
  report.markdown = reproduction_markdown(runs->results, report.scenarios_run);
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace floatarm::study
