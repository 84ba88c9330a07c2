#pragma once
// Which NLopt derivative-free algorithm a study runs (the table of them), when
// it stops, and how NLopt's result codes are named (docs/study.md).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace floatarm::study {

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
  Auglag,
};

// One row of kAlgorithmTable.
struct AlgorithmInfo {
  Algorithm algorithm;
  std::string_view name;   // in a study document: NLopt's name without the prefix
  std::string_view nlopt;  // NLopt's own name (nlopt_algorithm_from_string)
  bool global;             // a global search; else a local one from the start
  bool stochastic;         // seeded by OptimizerSpec::seed, sized by population
  bool constraints;        // handles inequality constraints (constraints.hpp)
  bool runs_local;         // each subproblem is run by OptimizerSpec::local_algorithm
  int min_dimension;       // the fewest coefficients it can fit
  std::string_view description;
};

// The one table of the NLopt derivative-free algorithms a study may run, which
// the codec, the OpenAPI document, the CLI help and the dashboard (GET
// /api/v1/coefficients) take them from. min_dimension: NLopt's NEWUOA refuses
// n < 2; BOBYQA ends roundoff_limited and PRAXIS does not move for n = 1.
inline constexpr std::array<AlgorithmInfo, 12> kAlgorithmTable = {{
    {Algorithm::Bobyqa, "BOBYQA", "LN_BOBYQA", false, false, false, false, 2,
     "Powell's bound-constrained quadratic-model trust region"},
    {Algorithm::Cobyla, "COBYLA", "LN_COBYLA", false, false, true, false, 1,
     "Powell's constrained optimisation by linear approximations"},
    {Algorithm::Sbplx, "SBPLX", "LN_SBPLX", false, false, false, false, 1,
     "Rowan's Subplex: Nelder-Mead on a sequence of subspaces"},
    {Algorithm::Newuoa, "NEWUOA", "LN_NEWUOA_BOUND", false, false, false, false, 2,
     "Powell's NEWUOA quadratic model, NLopt's bound-constrained variant"},
    {Algorithm::NelderMead, "NELDERMEAD", "LN_NELDERMEAD", false, false, false, false, 1,
     "the Nelder-Mead simplex"},
    {Algorithm::Praxis, "PRAXIS", "LN_PRAXIS", false, false, false, false, 2, "Brent's principal-axis method"},
    {Algorithm::DirectL, "DIRECT_L", "GN_DIRECT_L", true, false, false, false, 1,
     "DIRECT-L: dividing rectangles, locally biased; deterministic"},
    {Algorithm::Crs2Lm, "CRS2_LM", "GN_CRS2_LM", true, true, false, false, 1,
     "controlled random search with local mutation"},
    {Algorithm::Isres, "ISRES", "GN_ISRES", true, true, true, false, 1,
     "improved stochastic ranking evolution strategy"},
    {Algorithm::Esch, "ESCH", "GN_ESCH", true, true, false, false, 1, "an evolutionary algorithm (ESCH)"},
    {Algorithm::Mlsl, "MLSL", "G_MLSL_LDS", true, true, false, true, 1,
     "multi-level single-linkage: low-discrepancy starts, each run by local_algorithm"},
    {Algorithm::Auglag, "AUGLAG", "AUGLAG", false, false, true, true, 1,
     "augmented Lagrangian: the constraints folded into a penalty, each subproblem run by "
     "local_algorithm"},
}};

// The rows are in the enum's order.
static_assert([] {
  for (std::size_t i = 0; i < kAlgorithmTable.size(); ++i) {
    if (kAlgorithmTable[i].algorithm != static_cast<Algorithm>(i)) return false;
  }
  return true;
}());

// The table's row of `algorithm`.
constexpr const AlgorithmInfo& info(Algorithm algorithm) {
  return kAlgorithmTable[static_cast<std::size_t>(algorithm)];
}

std::string_view to_string(Algorithm algorithm);  // "BOBYQA", ..., "MLSL"
std::optional<Algorithm> algorithm_from_name(std::string_view name);
bool is_global(Algorithm algorithm);
bool is_stochastic(Algorithm algorithm);  // CRS2_LM, ISRES, ESCH, MLSL (seeded)
bool handles_constraints(Algorithm algorithm);  // COBYLA, ISRES, AUGLAG
bool runs_local(Algorithm algorithm);           // MLSL, AUGLAG: local_algorithm runs the subproblems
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
  // MLSL and AUGLAG only: the local search run from each start (MLSL) or on
  // each augmented-Lagrangian subproblem (AUGLAG), and its stopping.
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
