#include "floatarm/study/study.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <nlopt.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "evaluation_recorder.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/field_registry.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

// NLopt's algorithm by its own name in the table (AlgorithmInfo::nlopt).
nlopt::algorithm nlopt_algorithm(Algorithm algorithm) {
  const std::string name(info(algorithm).nlopt);
  const int code = nlopt_algorithm_from_string(name.c_str());
  if (code < 0) throw std::logic_error("NLopt has no algorithm named " + name);
  return static_cast<nlopt::algorithm>(code);
}

void set_stopping(nlopt::opt& opt, const StoppingCriteria& s) {
  if (s.max_evaluations > 0) opt.set_maxeval(s.max_evaluations);
  if (s.max_time_s > 0.0) opt.set_maxtime(s.max_time_s);
  if (s.ftol_rel > 0.0) opt.set_ftol_rel(s.ftol_rel);
  if (s.xtol_rel > 0.0) opt.set_xtol_rel(s.xtol_rel);
}

// What the NLopt callback needs.
struct Callback {
  detail::EvaluationRecorder* recorder;
  nlopt::opt* opt;
  int phase;
  std::exception_ptr error;  // a store or observer failure: ends the study
};

double objective_callback(unsigned, const double* x, double*, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    const double value = cb->recorder->evaluate(x, cb->phase);
    if (cb->recorder->cancelled()) cb->opt->force_stop();  // reaches NLopt from inside
    return value;
  } catch (...) {
    cb->error = std::current_exception();
    cb->opt->force_stop();
    return HUGE_VAL;
  }
}

struct RunOutcome {
  OptimizerResult result = OptimizerResult::Failure;
  std::string message;
};

// One NLopt run from x (main or polish). NLopt's C++ API throws for some
// results (roundoff_limited, forced_stop, failure, invalid_args,
// out_of_memory); every one is caught and reported as the code it is.
RunOutcome run_nlopt(Algorithm algorithm, const StoppingCriteria& stopping,
                     const OptimizerSpec& spec, const std::vector<double>& lower,
                     const std::vector<double>& upper, std::vector<double> x,
                     detail::EvaluationRecorder& recorder, int phase) {
  const auto n = static_cast<unsigned>(x.size());
  nlopt::opt opt(nlopt_algorithm(algorithm), n);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  set_stopping(opt, stopping);
  if (spec.population > 0 && is_stochastic(algorithm)) opt.set_population(spec.population);
  if (algorithm == Algorithm::Mlsl) {
    nlopt::opt local(nlopt_algorithm(spec.local_algorithm), n);
    set_stopping(local, spec.local_stopping);
    opt.set_local_optimizer(local);
  }
  Callback cb{&recorder, &opt, phase, nullptr};
  opt.set_min_objective(objective_callback, &cb);
  nlopt::srand(spec.seed);  // NLopt's generator (thread-local in this build) for stochastic methods

  RunOutcome out;
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    out.message = "NLopt: roundoff limited the progress";
  } catch (const nlopt::forced_stop&) {
    out.message = recorder.cancelled() ? "cancelled" : "";
  } catch (const std::exception& e) {  // failure, invalid_args (std::invalid_argument), bad_alloc
    out.message = std::string("NLopt: ") + e.what();
  }
  if (cb.error) std::rethrow_exception(cb.error);
  out.result = optimizer_result_from_nlopt(opt.last_optimize_result());
  return out;
}

ObjectiveReport report(Objective& objective, const CoefficientValues& values,
                       const CancellationToken& cancel) {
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

}  // namespace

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
  return run_study(spec.coefficients, spec.optimizer, training, validation ? &*validation : nullptr,
                   options);
}

StudyResult run_study(const std::vector<CoefficientSpec>& coefficient_specs,
                      const OptimizerSpec& optimizer, Objective& training, Objective* validation,
                      const StudyOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  const std::vector<CoefficientSpec> coefficients = resolve_coefficients(coefficient_specs);
  validate(optimizer, static_cast<int>(coefficients.size()), "optimizer");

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
  detail::EvaluationRecorder recorder(result.names, training, *store, options.observer, cancel,
                                      optimizer.failed_objective);

  const RunOutcome main = run_nlopt(optimizer.algorithm, optimizer.stopping, optimizer, lower,
                                    upper, result.start, recorder, 0);
  result.result = main.result;
  result.message = main.message;
  if (optimizer.polish && !recorder.cancelled() && recorder.best()) {
    const RunOutcome polish = run_nlopt(*optimizer.polish, optimizer.polish_stopping, optimizer,
                                        lower, upper, recorder.best()->coefficients, recorder, 1);
    result.polish_result = polish.result;
    if (!polish.message.empty())
      result.message += (result.message.empty() ? "" : "; ") + polish.message;
  }

  result.cancelled = recorder.cancelled() || cancel.cancelled();
  result.best = recorder.best();
  result.fitted = result.best ? result.best->coefficients : result.start;
  apply_coefficients(result.fitted_coefficients, values_of(result.names, result.fitted));
  result.evaluations = recorder.evaluations();
  result.failed_evaluations = recorder.failed();
  result.replayed = recorder.replayed();
  result.discarded = recorder.discarded();

  if (!result.cancelled) {
    CoefficientValues paper;
    for (Coefficient c : result.names) paper.push_back({c, paper_value(c)});
    const CoefficientValues fitted = values_of(result.names, result.fitted);
    result.paper_training = report(training, paper, cancel);
    result.fitted_training = report(training, fitted, cancel);
    if (validation != nullptr) {
      result.paper_validation = report(*validation, paper, cancel);
      result.fitted_validation = report(*validation, fitted, cancel);
    }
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
