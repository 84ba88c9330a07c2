#pragma once
// Which NLopt derivative-free algorithm a study runs, when it stops, and how
// NLopt's result codes are named (docs/study.md lists them all).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace floatarm::study {

// By NLopt name without the prefix. Local: BOBYQA, COBYLA, SBPLX, NEWUOA
// (NLopt's NEWUOA_BOUND, the bound-constrained variant), NELDERMEAD, PRAXIS.
// Global: DIRECT_L, CRS2_LM, ISRES, ESCH, MLSL (NLopt's G_MLSL_LDS: low-
// discrepancy starts, each polished by `local_algorithm`).
enum class Algorithm {
  Bobyqa,
  Cobyla,
  Sbplx,
  Newuoa,
  NelderMead,
  Praxis,
  DirectL,
  Crs2Lm,
  Isres,
  Esch,
  Mlsl,
};

std::string_view to_string(Algorithm algorithm);  // "BOBYQA", ..., "MLSL"
std::optional<Algorithm> algorithm_from_name(std::string_view name);
bool is_global(Algorithm algorithm);
bool is_stochastic(Algorithm algorithm);  // CRS2_LM, ISRES, ESCH, MLSL (seeded)
int min_dimension(Algorithm algorithm);   // BOBYQA, NEWUOA and PRAXIS need 2 coefficients

// NLopt's stopping criteria; 0 = unused. At least one of max_evaluations and
// max_time_s must be set for every run (a global search never converges).
struct StoppingCriteria {
  int max_evaluations = 200;  // maxeval
  double max_time_s = 0.0;    // maxtime, wall clock
  double ftol_rel = 0.0;
  double xtol_rel = 1e-4;
};

struct OptimizerSpec {
  Algorithm algorithm = Algorithm::Bobyqa;
  StoppingCriteria stopping;
  // MLSL only: the local search run from each start, and its stopping.
  Algorithm local_algorithm = Algorithm::Bobyqa;
  StoppingCriteria local_stopping{0, 0.0, 1e-4, 1e-3};
  // After the main run, a local search from the best point found (typically
  // after a global one); its evaluations count on from the main run's.
  std::optional<Algorithm> polish;
  StoppingCriteria polish_stopping{100, 0.0, 0.0, 1e-4};
  std::uint64_t seed = 1;   // nlopt::srand before each run (stochastic algorithms)
  unsigned population = 0;  // CRS2_LM, ISRES, ESCH, MLSL; 0 = NLopt's default
  // What the optimiser is told for a failed evaluation (it threw or gave NaN):
  // finite (NLopt's model-based methods cannot take NaN or infinity), and far
  // above any real value of the grid objective (at most failed_point_error_m plus
  // the weighted terms).
  double failed_objective = 1e3;
};

// Throws SpecError below `path` (`optimizer.polish: must be a local algorithm`).
void validate(const OptimizerSpec& spec, int dimension, const std::string& path = "optimizer");

// NLopt's result codes (nlopt::result), named as NLopt names them.
enum class OptimizerResult {
  Success,
  StopvalReached,
  FtolReached,
  XtolReached,
  MaxevalReached,
  MaxtimeReached,
  Failure,
  InvalidArgs,
  OutOfMemory,
  RoundoffLimited,
  ForcedStop,
};

// "success", "stopval_reached", "ftol_reached", "xtol_reached", "maxeval_reached",
// "maxtime_reached", "failure", "invalid_args", "out_of_memory", "roundoff_limited",
// "forced_stop".
std::string_view to_string(OptimizerResult result);
OptimizerResult optimizer_result_from_nlopt(int nlopt_code);  // nlopt_result value
bool is_success(OptimizerResult result);                      // the positive NLopt codes

}  // namespace floatarm::study
