#include "floatarm/study/optimizer_spec.hpp"

#include <nlopt.h>

#include <cmath>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

void validate(const StoppingCriteria& s, const std::string& path, bool needs_budget) {
  if (s.max_evaluations < 0) throw SpecError(path + ".max_evaluations", "must be >= 0");
  for (const auto& [value, name] :
       {std::pair{s.max_time_s, "max_time_s"}, std::pair{s.ftol_rel, "ftol_rel"},
        std::pair{s.xtol_rel, "xtol_rel"}}) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      throw SpecError(path + "." + name, "must be a finite number >= 0");
    }
  }
  if (needs_budget && s.max_evaluations == 0 && s.max_time_s == 0.0) {
    throw SpecError(path,
                    "needs max_evaluations or max_time_s > 0 (a global search never stops "
                    "by itself)");
  }
  if (!needs_budget && s.max_evaluations == 0 && s.max_time_s == 0.0 && s.ftol_rel == 0.0 &&
      s.xtol_rel == 0.0) {
    throw SpecError(path, "needs at least one stopping criterion > 0");
  }
}

void check_dimension(Algorithm algorithm, int dimension, const std::string& path) {
  if (dimension < min_dimension(algorithm)) {
    throw SpecError(path, std::string(to_string(algorithm)) + " needs at least " +
                              std::to_string(min_dimension(algorithm)) +
                              " coefficients to fit; fit more or choose COBYLA or SBPLX");
  }
}

}  // namespace

std::string_view to_string(Algorithm algorithm) { return info(algorithm).name; }

std::optional<Algorithm> algorithm_from_name(std::string_view name) {
  for (const AlgorithmInfo& a : kAlgorithmTable) {
    if (a.name == name) return a.algorithm;
  }
  return std::nullopt;
}

bool is_global(Algorithm algorithm) { return info(algorithm).global; }

bool is_stochastic(Algorithm algorithm) { return info(algorithm).stochastic; }

int min_dimension(Algorithm algorithm) { return info(algorithm).min_dimension; }

bool handles_constraints(Algorithm algorithm) { return info(algorithm).constraints; }

bool runs_local(Algorithm algorithm) { return info(algorithm).runs_local; }

void validate(const OptimizerSpec& spec, int dimension, const std::string& path) {
  check_dimension(spec.algorithm, dimension, path + ".algorithm");
  validate(spec.stopping, path + ".stopping", true);
  if (runs_local(spec.algorithm)) {
    if (is_global(spec.local_algorithm) || runs_local(spec.local_algorithm)) {
      throw SpecError(path + ".local_algorithm", "must be a local algorithm");
    }
    check_dimension(spec.local_algorithm, dimension, path + ".local_algorithm");
    validate(spec.local_stopping, path + ".local_stopping", false);
  }
  if (spec.polish) {
    if (is_global(*spec.polish) || runs_local(*spec.polish)) {
      throw SpecError(path + ".polish", "must be a local algorithm");
    }
    check_dimension(*spec.polish, dimension, path + ".polish");
    validate(spec.polish_stopping, path + ".polish_stopping", true);
  }
  if (!std::isfinite(spec.failed_objective)) {
    throw SpecError(path + ".failed_objective",
                    "must be finite (NLopt cannot take NaN or infinity)");
  }
}

std::string_view to_string(OptimizerResult result) {
  switch (result) {
    case OptimizerResult::Success:
      return "success";
    case OptimizerResult::StopvalReached:
      return "stopval_reached";
    case OptimizerResult::FtolReached:
      return "ftol_reached";
    case OptimizerResult::XtolReached:
      return "xtol_reached";
    case OptimizerResult::MaxevalReached:
      return "maxeval_reached";
    case OptimizerResult::MaxtimeReached:
      return "maxtime_reached";
    case OptimizerResult::Failure:
      return "failure";
    case OptimizerResult::InvalidArgs:
      return "invalid_args";
    case OptimizerResult::OutOfMemory:
      return "out_of_memory";
    case OptimizerResult::RoundoffLimited:
      return "roundoff_limited";
    case OptimizerResult::ForcedStop:
      return "forced_stop";
  }
  return "?";
}

OptimizerResult optimizer_result_from_nlopt(int code) {
  switch (code) {
    case NLOPT_SUCCESS:
      return OptimizerResult::Success;
    case NLOPT_STOPVAL_REACHED:
      return OptimizerResult::StopvalReached;
    case NLOPT_FTOL_REACHED:
      return OptimizerResult::FtolReached;
    case NLOPT_XTOL_REACHED:
      return OptimizerResult::XtolReached;
    case NLOPT_MAXEVAL_REACHED:
      return OptimizerResult::MaxevalReached;
    case NLOPT_MAXTIME_REACHED:
      return OptimizerResult::MaxtimeReached;
    case NLOPT_INVALID_ARGS:
      return OptimizerResult::InvalidArgs;
    case NLOPT_OUT_OF_MEMORY:
      return OptimizerResult::OutOfMemory;
    case NLOPT_ROUNDOFF_LIMITED:
      return OptimizerResult::RoundoffLimited;
    case NLOPT_FORCED_STOP:
      return OptimizerResult::ForcedStop;
    default:
      return OptimizerResult::Failure;
  }
}

bool is_success(OptimizerResult result) {
  switch (result) {
    case OptimizerResult::Success:
    case OptimizerResult::StopvalReached:
    case OptimizerResult::FtolReached:
    case OptimizerResult::XtolReached:
    case OptimizerResult::MaxevalReached:
    case OptimizerResult::MaxtimeReached:
      return true;
    default:
      return false;
  }
}

}  // namespace floatarm::study
