#pragma once
// How good can a schedule be (issue 14 §6). For each scenario of a grid the
// update instants of the first movement are optimised themselves: n free
// instants (core::ExplicitUpdates) for each n asked for, so the result is the
// best first-movement error found with at most n updates. Beside it:
//   - each compared coefficient set (the paper's, a refit): its own error on
//     the scenario, its NUM_u there, and its regret, its error minus the best
//     found with at most as many updates;
//   - optionally the heuristic family fitted to that one scenario (the nine
//     coefficients of eqs 43-50 optimised on it alone, with no more updates
//     than the compared set that uses the most there): the best any
//     coefficient set could do there at such update counts, an upper bound on
//     what one set serving every scenario can reach.
// Together they split a formula's regret in two: what better coefficients
// could recover (compared set − family fit) and what the family's shape
// cannot (family fit − free instants at the fit's NUM_u).
//
// The searches are local and derivative-free, so "best" is the best found:
// each search at a compared set's NUM_u starts from that set's own instants
// (and checks that they reproduce its error), so a regret is never negative
// and is a lower bound on the true one. docs/study.md, "How good can a
// schedule be", states the method and its limits.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/optimizer_spec.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study {

struct NamedCoefficients {
  std::string name;  // "paper", "refit", ...
  core::HeuristicCoefficients coefficients;
};

struct ScheduleBoundSpec {
  SweepSpec grid;                                  // the scenarios; base.schedule is ignored
  std::vector<int> num_updates = {1, 2, 3, 4, 6, 8};  // n free instants, each in [1, 200]
  std::vector<NamedCoefficients> compare = {{"paper", {}}};  // 1..8 sets, names unique
  bool fit_family = true;
  Algorithm algorithm = Algorithm::Sbplx;  // local, derivative-free, any n >= 1
  int maxeval = 80;                        // per search (one n, one start) of one scenario
  int family_maxeval = 120;                // per scenario and compared set (a start each), the nine coefficients
  std::uint64_t max_runs = 2000000;        // scenario runs in all; refused past it
};

// The instants searched for at most `num_updates` updates on one scenario.
struct InstantsBest {
  int num_updates = 0;               // n asked for
  double error_m = 0.0;              // best first-movement error found with at most n updates
  int performed_updates = 0;         // NUM_u of the first movement at that best (<= n)
  std::vector<double> at_percent;    // its instants, sorted
  int evaluations = 0;               // scenario runs of this n's searches
  bool searched_from_compared = false;  // a compared set's instants were a start
};

struct ComparedAtScenario {
  std::string name;
  double error_m = 0.0;          // first-movement error with the set's heuristic
  int num_updates = 0;           // its NUM_u in the first movement
  double best_error_m = 0.0;     // the free instants' best with at most num_updates
  double regret_m = 0.0;         // error_m − best_error_m, >= 0
  bool completed = false;        // its first movement ran to its end (else error_m is the penalty)
};

struct FamilyFit {
  double error_m = 0.0;
  int num_updates = 0;  // NUM_u of the first movement with the fitted coefficients
  core::HeuristicCoefficients coefficients;
  double best_error_m = 0.0;  // the free instants' best with at most num_updates
  int evaluations = 0;
};

struct ScenarioBound {
  std::uint64_t index = 0;  // the grid's point
  double mass_ratio = 0.0;
  core::Vec3 target_m = core::Vec3::Zero();
  double no_update_error_m = 0.0;  // the first movement with no update at all
  std::vector<InstantsBest> best;  // ascending n: the asked ones and every compared NUM_u
  std::vector<ComparedAtScenario> compared;
  std::optional<FamilyFit> family;
  std::string error;  // the scenario could not be run (then nothing else is filled)
};

// Means over the scenarios of one mass-ratio group (ascending; mass_ratio_groups.hpp:
// an R_M of the grid, or a band of random ones).
struct ComparedSummary {
  std::string name;
  double mean_error_m = 0.0;
  double mean_num_updates = 0.0;
  double mean_regret_m = 0.0;
  double max_regret_m = 0.0;
  double mean_relative_regret = 0.0;  // regret / error, 0 where the error is 0
};

// Over the scenarios where every compared set's first movement ran to its
// end; the others (the target left the workspace: a penalty error) are counted
// in excluded_scenarios and listed with the scenarios.
struct MassRatioBound {
  double mass_ratio = 0.0;  // the R_M, or a band's median
  double mass_ratio_low = 0.0;
  double mass_ratio_high = 0.0;
  std::uint64_t scenarios = 0;
  std::uint64_t excluded_scenarios = 0;
  std::vector<int> num_updates;               // the asked n
  std::vector<double> mean_best_error_m;      // per n
  double mean_no_update_error_m = 0.0;
  std::vector<ComparedSummary> compared;
  std::optional<double> mean_family_error_m;  // with fit_family
  std::optional<double> mean_family_num_updates;
  std::optional<double> mean_family_shape_gap_m;  // family fit − free instants at its NUM_u
};

struct ScheduleBoundResult {
  std::vector<ScenarioBound> scenarios;
  std::vector<MassRatioBound> by_mass_ratio;
  std::uint64_t runs = 0;  // scenario runs in all
  double wall_time_s = 0.0;
  bool cancelled = false;
};

struct ScheduleBoundOptions {
  unsigned threads = 0;  // scenarios in parallel; 0 = one per core
  const CancellationToken* cancel = nullptr;
  // (scenarios done, total), from the calling thread.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
};

// Validates (SpecError naming the field: `num_updates[2]`, `compare[1].name`,
// `maxeval`, `grid.axes...`) and counts the scenario runs the spec can take.
std::uint64_t schedule_bound_cost(const ScheduleBoundSpec& spec);

ScheduleBoundResult schedule_bound(const ScheduleBoundSpec& spec, const ScheduleBoundOptions& options = {});

}  // namespace floatarm::study
