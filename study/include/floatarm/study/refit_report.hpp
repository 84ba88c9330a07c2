#pragma once
// The refit report (issue 4 §3): a study's fitted coefficients against the
// paper's on the training and the validation grid (mean and worst error,
// NUM_u, EN_j, servos, the share that servoed to the tolerance), per mass
// ratio, the formulas' curves for both sets (Fig. 14 T_u against R_M, Fig. 15
// k_T against Δe, Fig. 16 update sequences), the optimiser's history and a
// reading of what the refit gained. `floatarm study --report FILE` writes it;
// docs/refit-report.md is the default study's.
//
// Pure functions of a finished study: evaluate_refit re-runs the four sweeps
// (paper and fitted coefficients, training and validation) through the cache
// the study used, so nothing is computed twice, and refit_report_markdown
// builds the text from numbers only. The caller supplies the provenance
// (command, date, commit, times), which study/ cannot know.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::study {

// How the heuristic's sequence (eqs 43–50) behaves for the grid's first
// movements (each point's R_M and Δe) under one set of coefficients: the edge
// cases of docs/update-schedule.md a fit can drift into.
struct SequenceRegimes {
  std::uint64_t first_movements = 0;  // points whose first movement started
  std::uint64_t linear_fallback = 0;  // c_f <= 0 (eq 47): S_u(k) = k, evenly spaced updates
  std::uint64_t t_u_clamped = 0;      // eq 45 gave T_u > T_last
  std::uint64_t bunched = 0;          // two instants less than 0.1 % of the movement apart
  std::uint64_t before_start = 0;     // the first instant is earlier than T_u (eq 50 shifted it back)
};

// One grid (training or validation) under both sets of coefficients.
struct RefitGrid {
  std::uint64_t points = 0;
  SweepAggregates paper;
  SweepAggregates fitted;
  ObjectiveValue paper_objective;  // the study's objective on this grid
  ObjectiveValue fitted_objective;
  double min_delta_e_percent = 0.0;  // Δe of the first movements on this grid
  double max_delta_e_percent = 0.0;
  SequenceRegimes paper_sequences;
  SequenceRegimes fitted_sequences;
  struct PerMassRatio {
    double mass_ratio = 0.0;
    SequenceRegimes paper;
    SequenceRegimes fitted;
  };
  std::vector<PerMassRatio> sequences_by_mass_ratio;  // ascending R_M
};

struct RefitEvaluation {
  RefitGrid training;
  std::optional<RefitGrid> validation;
};

// The study's sweeps with the paper's values and with result.fitted set on the
// fitted names. options.cache should be the study's (every point is then a
// hit); options.indices must be empty. Throws what run_sweep throws.
RefitEvaluation evaluate_refit(const StudySpec& spec, const StudyResult& result,
                               const SweepOptions& options = {});

// What the report says about how it was made.
struct ReportProvenance {
  std::string command;   // e.g. "floatarm study --report docs/refit-report.md examples/..."
  std::string date_utc;  // e.g. "2026-12-15 03:10 UTC"
  std::string commit;    // e.g. "e3fe7d8"
  std::string machine;   // free text: cores, load average; empty = omitted
  double wall_time_s = 0.0;        // the whole command
  double cpu_time_s = -1.0;        // process CPU (user + system); < 0 = unknown
  unsigned threads = 0;            // sweep workers per evaluation
  std::uint64_t scenarios_requested = 0;  // points asked of the cache (hits + misses)
  std::uint64_t scenarios_computed = 0;   // misses: actually simulated
};

// The whole report as markdown. `evaluations` is the study's record (the
// EvaluationStore's load()), for the history and the first probes.
std::string refit_report_markdown(const StudySpec& spec, const StudyResult& result,
                                  const std::vector<EvaluationRecord>& evaluations,
                                  const RefitEvaluation& grids, const ReportProvenance& provenance);

}  // namespace floatarm::study
