#pragma once
// An optimisation study (issue 4 §2): NLopt fits the chosen coefficients of
// the §9.1 heuristic to minimise an objective over a training sweep, then the
// paper's and the fitted coefficients are compared on the training and the
// validation sweep.
//
// Each evaluation the optimiser asks for is recorded in the EvaluationStore
// (coefficients, objective, components, constraint values, wall time, failed
// flag and message). The optimiser is NLopt behind the Optimizer interface
// (optimizer.hpp).
// An evaluation that throws or gives a non-finite value is a failed
// evaluation: recorded, and the optimiser is told optimizer.failed_objective.
// The best successful evaluation is kept by the study itself (COBYLA, ISRES and
// others return their last or their own point, not necessarily the best seen).
//
// Resume: when the store already holds evaluations, the optimiser's requests are
// answered from it, in order, while their coefficients match bit for bit (NLopt
// is deterministic given its inputs and seed), so a restarted study replays
// its history at no cost and continues where it stopped. At the first mismatch
// the stale rest is discarded and computing starts.
//
// Cancellation: the token is checked before every evaluation and inside the
// grid objective's sweep; the study then calls nlopt::opt::force_stop() from
// inside the objective and reports forced_stop, keeping the best so far. The
// interrupted evaluation is not recorded.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/change_estimate.hpp"
#include "floatarm/study/constraints.hpp"
#include "floatarm/study/cross_validation.hpp"
#include "floatarm/study/evaluation_store.hpp"
#include "floatarm/study/grid_objective.hpp"
#include "floatarm/study/optimizer_spec.hpp"
#include "floatarm/study/pareto_scan.hpp"
#include "floatarm/study/sensitivity_study.hpp"

namespace floatarm::study {

struct StudySpec {
  SweepSpec training;
  std::optional<SweepSpec> validation;
  std::vector<CoefficientSpec> coefficients;  // empty = all nine, default bounds and starts
  ObjectiveSpec objective;
  OptimizerSpec optimizer;
  std::vector<ConstraintSpec> constraints;  // on the training evaluation (constraints.hpp)
  std::optional<ParetoSpec> pareto;         // a multi-objective study (pareto_scan.hpp)
  std::optional<SensitivitySpec> sensitivity;  // a sensitivity study (sensitivity_study.hpp)
};

// What a study asks of its evaluations beyond one objective: at most one of
// `pareto` and `sensitivity`, and constraints (not with `sensitivity`).
struct StudyGoals {
  std::vector<ConstraintSpec> constraints;
  std::optional<ParetoSpec> pareto;
  std::optional<SensitivitySpec> sensitivity;
  Statistic change_statistic = Statistic::Mean;  // of the errors, for the changes' intervals
};

// Calls on the thread running run_study.
class StudyObserver {
 public:
  virtual ~StudyObserver() = default;
  // After each evaluation is recorded (replayed ones included); `best` is the
  // best successful evaluation so far, or nullptr.
  virtual void on_evaluation(const EvaluationRecord& record, const EvaluationRecord* best) = 0;
};

struct StudyOptions {
  unsigned threads = 0;                         // sweep workers per evaluation, 0 = one per core
  EvaluationCache* cache = nullptr;             // optional; an in-memory one is made when null
  EvaluationStore* store = nullptr;             // optional; an in-memory one is made when null
  StudyObserver* observer = nullptr;            // optional
  SweepProgressSink* sweep_progress = nullptr;  // progress inside each grid evaluation
  const CancellationToken* cancel = nullptr;    // optional
  // Runs each grid evaluation (grid_runner.hpp) instead of `threads` here; optional.
  GridRunner* grid_runner = nullptr;
};

// An objective evaluated at one set of coefficients outside the optimisation.
struct ObjectiveReport {
  CoefficientValues coefficients;
  bool failed = false;
  std::string message;
  ObjectiveValue value;
  std::vector<double> constraint_violations;  // g_j against the study's thresholds
  bool feasible = true;
};

struct StudyResult {
  std::vector<Coefficient> names;  // the fitted coefficients, in order
  std::vector<double> start;
  std::vector<double> fitted;            // the best evaluation's (start when none succeeded)
  std::optional<EvaluationRecord> best;  // the best successful feasible evaluation
  core::HeuristicCoefficients fitted_coefficients;  // the paper's, with `fitted` set

  OptimizerResult result = OptimizerResult::Success;  // of the main run
  std::optional<OptimizerResult> polish_result;
  std::string message;  // NLopt's or the study's explanation, if any
  bool cancelled = false;

  std::uint64_t evaluations = 0;  // recorded (replayed included)
  std::uint64_t failed_evaluations = 0;
  std::uint64_t infeasible_evaluations = 0;  // succeeded but violated a constraint
  std::uint64_t replayed = 0;   // answered from the store
  std::uint64_t discarded = 0;  // stale stored evaluations dropped
  double wall_time_s = 0.0;

  std::vector<ConstraintSpec> constraints;
  std::vector<double> constraint_thresholds;  // resolved: the limit, or limit × the paper's

  // A multi-objective study: its runs, front and hypervolume. `best` and
  // `fitted` are then the front's knee, and `result` the last run's code (or
  // the first failing one's).
  std::optional<ParetoResult> pareto;
  // A sensitivity study: its indices. `best` is then none and `fitted` the start.
  std::optional<SensitivityResult> sensitivity;

  // The paper's coefficients (for the fitted names; the rest as in each sweep)
  // and the fitted ones, on the training and validation objectives. Absent when
  // cancelled or when there is no validation objective.
  std::optional<ObjectiveReport> paper_training;
  std::optional<ObjectiveReport> fitted_training;
  std::optional<ObjectiveReport> paper_validation;
  std::optional<ObjectiveReport> fitted_validation;

  // The change of the objective's error statistic from the paper's to the
  // fitted coefficients, with its paired bootstrap interval over the
  // scenarios: the whole grid, then each mass ratio (change_estimate.hpp).
  // Empty when a report is missing or failed.
  std::vector<ChangeEstimate> training_changes;
  std::vector<ChangeEstimate> validation_changes;

  // Leave-one-mass-ratio-out over the study's evaluations (cross_validation.hpp);
  // empty for one mass ratio, a sensitivity study, or no best.
  std::vector<HeldOutMassRatio> cross_validation;
};

// The coefficient specs with their defaults filled in, validated against `sweeps`
// (the start must pass core's validate() on every heuristic schedule). Throws
// SpecError (`coefficients[2].start: must be within [lower, upper]`).
std::vector<CoefficientSpec> resolve_coefficients(const std::vector<CoefficientSpec>& specs,
                                                  const std::vector<const SweepSpec*>& sweeps = {});

// Validates everything run_study would (SpecError with the field path).
void validate(const StudySpec& spec);

// The most evaluations the study asks for: maxeval per run (one run, or one
// per weight of a Pareto scan) plus the polish's; what progress counts to.
std::uint64_t max_evaluations(const StudySpec& spec);

// The grid study: GridObjectives on spec.training and spec.validation.
StudyResult run_study(const StudySpec& spec, const StudyOptions& options = {});

// The same machinery for any objective (a synthetic one in the tests). A
// constraint relative to the paper evaluates `training` at the paper's
// coefficients first (the study fails if that evaluation does).
StudyResult run_study(const std::vector<CoefficientSpec>& coefficients,
                      const OptimizerSpec& optimizer, Objective& training, Objective* validation,
                      const StudyOptions& options = {},
                      const std::vector<ConstraintSpec>& constraints = {},
                      const ParetoSpec* pareto = nullptr);
StudyResult run_study(const std::vector<CoefficientSpec>& coefficients, const OptimizerSpec& optimizer,
                      Objective& training, Objective* validation, const StudyOptions& options,
                      const StudyGoals& goals);

}  // namespace floatarm::study
