#pragma once
// The optimiser interface (issue 14 §1): a study hands an Optimizer a box, a
// start and the number of inequality constraints, and the Optimizer calls the
// Problem back for f(x) and g(x) as often as it likes. NLopt is the first
// implementation (make_nlopt_optimizer); an ask/tell optimiser fits the same
// type by calling the Problem from its own loop.

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "floatarm/study/optimizer_spec.hpp"

namespace floatarm::study {

// What is minimised.
class Problem {
 public:
  virtual ~Problem() = default;
  // f(x), and g_j(x) in `constraints` (feasible when every g_j <= 0). Finite
  // values only: a failure is the caller's penalty. May throw; the optimiser
  // then stops and rethrows from minimize().
  virtual double evaluate(const std::vector<double>& x, std::span<double> constraints) = 0;
  // Checked after every evaluation; true ends the run as forced_stop.
  virtual bool stop_requested() const = 0;
};

struct OptimizerBox {
  std::vector<double> lower;
  std::vector<double> upper;
};

struct OptimizerRun {
  OptimizerResult result = OptimizerResult::Failure;
  std::string message;  // the optimiser's explanation, if any
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  // One constraint per tolerance: g_j <= tolerance_j counts as satisfied.
  virtual OptimizerRun minimize(const OptimizerBox& box, std::vector<double> start,
                                const std::vector<double>& constraint_tolerances, Problem& problem) = 0;
};

// NLopt's `algorithm` stopped by `stopping`, with the rest of `spec` (local
// algorithm, seed, population). Constraints go to NLopt as one vector
// constraint with the given tolerances: NLopt asks for g at the x it has just asked f
// for, and the implementation answers from that evaluation.
std::unique_ptr<Optimizer> make_nlopt_optimizer(Algorithm algorithm, const StoppingCriteria& stopping,
                                                const OptimizerSpec& spec);

}  // namespace floatarm::study
