// The NLopt implementation of the optimiser interface (optimizer.hpp).

#include <nlopt.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "floatarm/study/optimizer.hpp"

namespace floatarm::study {
namespace {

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

bool same_bits(const std::vector<double>& a, const double* b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

// What the NLopt callbacks share: the last x asked for and its g, so the
// constraint callback that follows the objective's at the same x costs nothing.
struct Callbacks {
  Problem* problem;
  nlopt::opt* opt;
  std::vector<double> last_x;
  std::vector<double> last_g;
  bool has_last = false;
  std::exception_ptr error;  // a failure of the problem itself: ends the run
  // maxeval, kept here too: NLopt's AUGLAG lets its subsidiary search ask
  // past it, and a server's budget counts on it.
  long budget = 0;  // 0: none
  long evaluations = 0;
  bool over_budget = false;

  double evaluate(const double* x, unsigned n) {
    if (budget > 0 && evaluations >= budget) {
      over_budget = true;
      opt->force_stop();
      return HUGE_VAL;
    }
    ++evaluations;
    last_x.assign(x, x + n);
    const double f = problem->evaluate(last_x, last_g);
    has_last = true;
    if (problem->stop_requested()) opt->force_stop();  // reaches NLopt from inside
    return f;
  }
};

double objective_callback(unsigned n, const double* x, double*, void* data) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    return cb->evaluate(x, n);
  } catch (...) {
    cb->error = std::current_exception();
    cb->opt->force_stop();
    return HUGE_VAL;
  }
}

void constraints_callback(unsigned m, double* result, unsigned n, const double* x, double*, void* data) {
  auto* cb = static_cast<Callbacks*>(data);
  try {
    if (!cb->has_last || !same_bits(cb->last_x, x)) cb->evaluate(x, n);
    std::copy_n(cb->last_g.begin(), m, result);
  } catch (...) {
    cb->error = std::current_exception();
    cb->opt->force_stop();
    std::fill_n(result, m, HUGE_VAL);
  }
}

class NloptOptimizer final : public Optimizer {
 public:
  NloptOptimizer(Algorithm algorithm, const StoppingCriteria& stopping, const OptimizerSpec& spec)
      : algorithm_(algorithm), stopping_(stopping), spec_(spec) {}

  // NLopt's C++ API throws for some results (roundoff_limited, forced_stop,
  // failure, invalid_args, out_of_memory); every one is caught and reported as
  // the code it is.
  OptimizerRun minimize(const OptimizerBox& box, std::vector<double> x,
                        const std::vector<double>& tolerances, Problem& problem) override {
    const std::size_t constraints = tolerances.size();
    const auto n = static_cast<unsigned>(x.size());
    nlopt::opt opt(nlopt_algorithm(algorithm_), n);
    opt.set_lower_bounds(box.lower);
    opt.set_upper_bounds(box.upper);
    set_stopping(opt, stopping_);
    if (spec_.population > 0 && is_stochastic(algorithm_)) opt.set_population(spec_.population);
    if (runs_local(algorithm_)) {
      nlopt::opt local(nlopt_algorithm(spec_.local_algorithm), n);
      set_stopping(local, spec_.local_stopping);
      opt.set_local_optimizer(local);
    }
    Callbacks cb{&problem, &opt, {}, std::vector<double>(constraints, 0.0), false, nullptr,
                 stopping_.max_evaluations, 0, false};
    opt.set_min_objective(objective_callback, &cb);
    if (constraints > 0) {
      opt.add_inequality_mconstraint(constraints_callback, &cb, tolerances);
    }
    nlopt::srand(spec_.seed);  // NLopt's generator (thread-local in this build) for stochastic methods

    OptimizerRun out;
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      out.message = "NLopt: roundoff limited the progress";
    } catch (const nlopt::forced_stop&) {
      out.message = problem.stop_requested() ? "cancelled" : "";
    } catch (const std::exception& e) {  // failure, invalid_args (std::invalid_argument), bad_alloc
      out.message = std::string("NLopt: ") + e.what();
    }
    if (cb.error) std::rethrow_exception(cb.error);
    out.result = optimizer_result_from_nlopt(opt.last_optimize_result());
    if (cb.over_budget && !problem.stop_requested()) out.result = OptimizerResult::MaxevalReached;
    return out;
  }

 private:
  Algorithm algorithm_;
  StoppingCriteria stopping_;
  OptimizerSpec spec_;
};

}  // namespace

std::unique_ptr<Optimizer> make_nlopt_optimizer(Algorithm algorithm, const StoppingCriteria& stopping,
                                                const OptimizerSpec& spec) {
  return std::make_unique<NloptOptimizer>(algorithm, stopping, spec);
}

}  // namespace floatarm::study
