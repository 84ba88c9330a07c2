#include "floatarm/study/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "evaluation_recorder.hpp"
#include "optimizer_runs.hpp"
#include "pareto_driver.hpp"
#include "sensitivity_driver.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/field_registry.hpp"
#include "floatarm/study/optimizer.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

// The recorder as the optimiser's problem, in one phase (main run or polish).
class RecordedProblem final : public Problem {
 public:
  RecordedProblem(detail::EvaluationRecorder& recorder, int phase) : recorder_(recorder), phase_(phase) {}

  double evaluate(const std::vector<double>& x, std::span<double> constraints) override {
    const double value = recorder_.evaluate(x.data(), phase_);
    const std::vector<double>& g = recorder_.last_violations();
    std::copy_n(g.begin(), std::min(g.size(), constraints.size()), constraints.begin());
    return value;
  }
  bool stop_requested() const override { return recorder_.cancelled(); }

 private:
  detail::EvaluationRecorder& recorder_;
  int phase_;
};

ObjectiveReport report(Objective& objective, const CoefficientValues& values,
                       const CancellationToken& cancel, const ConstraintSet& constraints,
                       double failed_objective) {
  ObjectiveReport r;
  r.coefficients = values;
  try {
    r.value = objective.evaluate(values, cancel);
    if (!std::isfinite(r.value.value)) {
      r.failed = true;
      r.message = "the objective is not finite";
    }
  } catch (const std::exception& e) {
    r.failed = true;
    r.message = e.what();
  }
  r.constraint_violations = r.failed ? constraints.penalties(failed_objective)
                                     : constraints.violations(r.value.components, failed_objective);
  r.feasible = constraints.feasible(r.constraint_violations);
  return r;
}

CoefficientValues values_of(const std::vector<Coefficient>& names, const std::vector<double>& x) {
  CoefficientValues values;
  for (std::size_t i = 0; i < names.size(); ++i) values.push_back({names[i], x[i]});
  return values;
}

void require_finite(double value, const std::string& path) {
  if (!std::isfinite(value)) throw SpecError(path, "must be finite");
}

// A field axis must not set a coefficient the study fits (it would override the fit).
void check_fitted_axes(const SweepSpec& sweep, const std::vector<CoefficientSpec>& fitted,
                       const std::string& prefix) {
  for (std::size_t i = 0; i < sweep.axes.fields.size(); ++i) {
    const std::string& path = sweep.axes.fields[i].path;
    for (const CoefficientSpec& c : fitted) {
      const std::string name = "coefficients." + std::string(to_string(c.name));
      if (path == "schedule." + name || path == "servoing.schedule." + name) {
        throw SpecError(prefix + ".axes.fields[" + std::to_string(i) + "].path",
                        path + " is fitted by the study; an axis on it would override the fit");
      }
    }
  }
}

// The goals together: each valid, and no two that exclude each other.
void validate(const StudyGoals& goals, const OptimizerSpec& optimizer, std::size_t coefficients) {
  validate(goals.constraints, optimizer, "constraints");
  if (goals.pareto) validate(*goals.pareto, optimizer, "pareto");
  if (goals.sensitivity) {
    validate(*goals.sensitivity, coefficients, "sensitivity");
    if (goals.pareto) throw SpecError("sensitivity", "a study is a Pareto scan or a sensitivity study, not both");
    if (!goals.constraints.empty()) {
      throw SpecError("constraints", "a sensitivity study evaluates a fixed design; it takes no constraints");
    }
  }
}

}  // namespace

namespace detail {

OptimizerRun run_optimizer(Algorithm algorithm, const StoppingCriteria& stopping, const OptimizerSpec& spec,
                           const OptimizerBox& box, std::vector<double> x, const ConstraintSet& constraints,
                           EvaluationRecorder& recorder, int phase) {
  RecordedProblem problem(recorder, phase);
  return make_nlopt_optimizer(algorithm, stopping, spec)
      ->minimize(box, std::move(x), constraints.tolerances(), problem);
}

}  // namespace detail

std::vector<CoefficientSpec> resolve_coefficients(const std::vector<CoefficientSpec>& specs,
                                                  const std::vector<const SweepSpec*>& sweeps) {
  std::vector<CoefficientSpec> out;
  if (specs.empty()) {
    for (Coefficient c : kAllCoefficients)
      out.push_back({c, std::nullopt, std::nullopt, std::nullopt});
  } else {
    out = specs;
  }
  std::set<Coefficient> seen;
  CoefficientValues start;
  for (std::size_t i = 0; i < out.size(); ++i) {
    CoefficientSpec& c = out[i];
    const std::string path = "coefficients[" + std::to_string(i) + "]";
    if (!seen.insert(c.name).second) {
      throw SpecError(path + ".name", std::string(to_string(c.name)) + " is listed twice");
    }
    const Bounds bounds = default_bounds(c.name);
    c.lower = c.lower.value_or(bounds.lower);
    c.upper = c.upper.value_or(bounds.upper);
    c.start = c.start.value_or(paper_value(c.name));
    require_finite(*c.lower, path + ".lower");
    require_finite(*c.upper, path + ".upper");
    require_finite(*c.start, path + ".start");
    if (!(*c.lower < *c.upper)) throw SpecError(path + ".upper", "must be > lower");
    if (*c.start < *c.lower || *c.start > *c.upper) {
      throw SpecError(path + ".start", "must be within [lower, upper]");
    }
    start.push_back({c.name, *c.start});
  }
  // The start must be a heuristic core accepts, alone and in every sweep.
  core::HeuristicCoefficients paper;
  apply_coefficients(paper, start);
  try {
    core::validate(paper, "coefficients");
  } catch (const SpecError& e) {
    throw SpecError("coefficients", std::string("the start values are not valid: ") + e.what());
  }
  for (const SweepSpec* sweep : sweeps) {
    if (sweep == nullptr) continue;
    SweepSpec copy = *sweep;
    apply_coefficients(copy, start);
    try {
      point_count(copy);
    } catch (const SpecError& e) {
      throw SpecError("coefficients",
                      std::string("the start values make a sweep invalid: ") + e.what(), e.kind());
    }
  }
  return out;
}

void validate(const StudySpec& spec) {
  try {
    point_count(spec.training);
  } catch (const SpecError& e) {
    throw e.prefixed("training");
  }
  if (!uses_heuristic(spec.training)) {
    throw SpecError("training",
                    "no scenario of the sweep uses the heuristic schedule, so the "
                    "coefficients would change nothing");
  }
  if (spec.validation) {
    try {
      point_count(*spec.validation);
    } catch (const SpecError& e) {
      throw e.prefixed("validation");
    }
  }
  validate(spec.objective, "objective");
  const std::vector<CoefficientSpec> coefficients = resolve_coefficients(
      spec.coefficients, {&spec.training, spec.validation ? &*spec.validation : nullptr});
  check_fitted_axes(spec.training, coefficients, "training");
  if (spec.validation) check_fitted_axes(*spec.validation, coefficients, "validation");
  validate(spec.optimizer, static_cast<int>(coefficients.size()), "optimizer");
  validate(StudyGoals{spec.constraints, spec.pareto, spec.sensitivity, spec.objective.statistic}, spec.optimizer,
           coefficients.size());
}

std::uint64_t max_evaluations(const StudySpec& spec) {
  if (spec.sensitivity) {
    return design_size(*spec.sensitivity, resolve_coefficients(spec.coefficients).size());
  }
  const auto budget = [](const StoppingCriteria& s) { return static_cast<std::uint64_t>(std::max(0, s.max_evaluations)); };
  const std::uint64_t runs = spec.pareto ? weight_count(spec.pareto->objectives.size(), spec.pareto->divisions) : 1;
  return budget(spec.optimizer.stopping) * runs + (spec.optimizer.polish ? budget(spec.optimizer.polish_stopping) : 0);
}

StudyResult run_study(const StudySpec& spec, const StudyOptions& options) {
  validate(spec);
  std::unique_ptr<InMemoryEvaluationCache> own_cache;
  GridObjectiveOptions grid;
  grid.threads = options.threads;
  grid.cache = options.cache;
  grid.progress = options.sweep_progress;
  grid.runner = options.grid_runner;
  if (grid.cache == nullptr && grid.runner == nullptr) {
    own_cache = std::make_unique<InMemoryEvaluationCache>();
    grid.cache = own_cache.get();
  }
  GridObjective training(spec.training, spec.objective, grid);
  std::optional<GridObjective> validation;
  if (spec.validation) validation.emplace(*spec.validation, spec.objective, grid);
  return run_study(spec.coefficients, spec.optimizer, training, validation ? &*validation : nullptr, options,
                   StudyGoals{spec.constraints, spec.pareto, spec.sensitivity, spec.objective.statistic});
}

StudyResult run_study(const std::vector<CoefficientSpec>& coefficients, const OptimizerSpec& optimizer,
                      Objective& training, Objective* validation, const StudyOptions& options,
                      const std::vector<ConstraintSpec>& constraints, const ParetoSpec* pareto) {
  StudyGoals goals;
  goals.constraints = constraints;
  if (pareto != nullptr) goals.pareto = *pareto;
  return run_study(coefficients, optimizer, training, validation, options, goals);
}

StudyResult run_study(const std::vector<CoefficientSpec>& coefficient_specs,
                      const OptimizerSpec& optimizer, Objective& training, Objective* validation,
                      const StudyOptions& options, const StudyGoals& goals) {
  const auto start_time = std::chrono::steady_clock::now();
  const std::vector<CoefficientSpec> coefficients = resolve_coefficients(coefficient_specs);
  validate(optimizer, static_cast<int>(coefficients.size()), "optimizer");
  validate(goals, optimizer, coefficients.size());
  const std::vector<ConstraintSpec>& constraint_specs = goals.constraints;
  const ParetoSpec* pareto = goals.pareto ? &*goals.pareto : nullptr;

  StudyResult result;
  std::vector<double> lower, upper;
  for (const CoefficientSpec& c : coefficients) {
    result.names.push_back(c.name);
    result.start.push_back(*c.start);
    lower.push_back(*c.lower);
    upper.push_back(*c.upper);
  }
  std::unique_ptr<InMemoryEvaluationStore> own_store;
  EvaluationStore* store = options.store;
  if (store == nullptr) {
    own_store = std::make_unique<InMemoryEvaluationStore>();
    store = own_store.get();
  }
  const CancellationToken never;
  const CancellationToken& cancel = options.cancel != nullptr ? *options.cancel : never;
  CoefficientValues paper;
  for (Coefficient c : result.names) paper.push_back({c, paper_value(c)});

  // Thresholds relative to the paper, and a Pareto scan's scales, need its
  // training evaluation first.
  ConstraintSet constraints;
  if (needs_paper_reference(constraint_specs) || pareto != nullptr) {
    result.paper_training = report(training, paper, cancel, constraints, optimizer.failed_objective);
    if (cancel.cancelled()) {
      result.paper_training.reset();
      result.cancelled = true;
      result.result = OptimizerResult::ForcedStop;
      result.message = "cancelled";
      result.fitted = result.start;
      return result;
    }
    if (result.paper_training->failed) {
      throw std::runtime_error(std::string(pareto != nullptr ? "a Pareto scan's scales"
                                                             : "the constraints relative to the paper") +
                               " need the paper's training evaluation, which failed: " +
                               result.paper_training->message);
    }
    constraints = ConstraintSet(constraint_specs, &result.paper_training->value.components);
    result.paper_training->constraint_violations =
        constraints.violations(result.paper_training->value.components, optimizer.failed_objective);
    result.paper_training->feasible = constraints.feasible(result.paper_training->constraint_violations);
  } else {
    constraints = ConstraintSet(constraint_specs, nullptr);
  }
  result.constraints = constraint_specs;
  result.constraint_thresholds = constraints.thresholds();

  const OptimizerBox box{lower, upper};
  std::optional<detail::ScalarisedObjective> scalarised;
  if (pareto != nullptr) {
    scalarised.emplace(training, *pareto, detail::pareto_scales(*pareto, result.paper_training->value.components));
  }
  detail::EvaluationRecorder recorder(result.names, scalarised ? static_cast<Objective&>(*scalarised) : training,
                                      *store, options.observer, cancel, optimizer.failed_objective, constraints);
  if (goals.sensitivity) {
    InputBox input_box{lower, upper};
    result.sensitivity = detail::run_sensitivity(*goals.sensitivity, input_box, recorder, *store);
    result.result = recorder.cancelled() ? OptimizerResult::ForcedStop : OptimizerResult::Success;
    result.message = recorder.cancelled() ? "cancelled" : "";
  } else if (pareto != nullptr) {
    result.pareto = detail::run_pareto_scan(*pareto, optimizer, box, result.start, constraints,
                                            result.paper_training->value.components, *scalarised, recorder, *store);
    result.result = result.pareto->runs.empty() ? OptimizerResult::ForcedStop : result.pareto->runs.back().result;
    for (const ParetoRun& run : result.pareto->runs) {
      if (!is_success(run.result) && run.result != OptimizerResult::ForcedStop) result.result = run.result;
    }
    result.message = result.pareto->runs.empty() ? "" : result.pareto->runs.back().message;
  } else {
    const OptimizerRun main = run_optimizer(optimizer.algorithm, optimizer.stopping, optimizer, box,
                                            result.start, constraints, recorder, 0);
    result.result = main.result;
    result.message = main.message;
    if (optimizer.polish && !recorder.cancelled() && recorder.best()) {
      const OptimizerRun polish = run_optimizer(*optimizer.polish, optimizer.polish_stopping, optimizer, box,
                                                recorder.best()->coefficients, constraints, recorder, 1);
      result.polish_result = polish.result;
      if (!polish.message.empty())
        result.message += (result.message.empty() ? "" : "; ") + polish.message;
    }
  }

  result.cancelled = recorder.cancelled() || cancel.cancelled();
  result.best = recorder.best();
  if (result.sensitivity) result.best.reset();  // it does not optimise: the start stands
  if (result.pareto) {  // the front's knee is the scan's answer
    result.best.reset();
    if (result.pareto->knee_index) {
      for (const EvaluationRecord& r : store->load()) {
        if (r.index == *result.pareto->knee_index) result.best = r;
      }
    }
  }
  result.fitted = result.best ? result.best->coefficients : result.start;
  apply_coefficients(result.fitted_coefficients, values_of(result.names, result.fitted));
  result.evaluations = recorder.evaluations();
  result.failed_evaluations = recorder.failed();
  result.infeasible_evaluations = recorder.infeasible();
  if (!constraints.empty() && !result.best && recorder.evaluations() > recorder.failed() && !result.cancelled) {
    result.message += std::string(result.message.empty() ? "" : "; ") +
                      "no evaluation satisfied the constraints; fitted is the start";
  }
  result.replayed = recorder.replayed();
  result.discarded = recorder.discarded();

  if (!result.cancelled) {
    const CoefficientValues fitted = values_of(result.names, result.fitted);
    const double penalty = optimizer.failed_objective;
    if (!result.paper_training) result.paper_training = report(training, paper, cancel, constraints, penalty);
    result.fitted_training = report(training, fitted, cancel, constraints, penalty);
    if (validation != nullptr) {
      result.paper_validation = report(*validation, paper, cancel, constraints, penalty);
      result.fitted_validation = report(*validation, fitted, cancel, constraints, penalty);
    }
    const auto changes = [&](const std::optional<ObjectiveReport>& a, const std::optional<ObjectiveReport>& b) {
      if (!a || !b || a->failed || b->failed || a->value.point_errors.empty() ||
          a->value.point_errors.size() != b->value.point_errors.size()) {
        return std::vector<ChangeEstimate>{};
      }
      return estimate_changes(a->value, b->value, goals.change_statistic, optimizer.seed);
    };
    result.training_changes = changes(result.paper_training, result.fitted_training);
    if (result.best && result.paper_training && !result.paper_training->failed && !result.sensitivity) {
      result.cross_validation =
          leave_one_mass_ratio_out(store->load(), result.paper_training->value.components, *result.best);
    }
    result.validation_changes = changes(result.paper_validation, result.fitted_validation);
    if (cancel.cancelled()) {  // cancelled during the reports: they are incomplete
      result.cancelled = true;
      result.paper_training.reset();
      result.fitted_training.reset();
      result.paper_validation.reset();
      result.fitted_validation.reset();
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace floatarm::study
