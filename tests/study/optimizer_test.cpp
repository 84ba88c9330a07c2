// The optimiser interface (optimizer.hpp) with NLopt behind it, on analytic
// problems with known optima (issue 14 §9): Rosenbrock's valley for every
// algorithm of the table, and constrained problems, linear and curved, for the
// algorithms that take constraints. Also: g answered from f's evaluation (no
// second call at the same x), stop, and a failing problem.

#include "floatarm/study/optimizer.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace floatarm::study {
namespace {

// f and g as plain functions, counting the calls and the points asked.
class FunctionProblem final : public Problem {
 public:
  using F = std::function<double(const std::vector<double>&)>;
  using G = std::function<void(const std::vector<double>&, std::span<double>)>;
  explicit FunctionProblem(F f, G g = {}) : f_(std::move(f)), g_(std::move(g)) {}

  double evaluate(const std::vector<double>& x, std::span<double> constraints) override {
    asked.push_back(x);
    if (g_) g_(x, constraints);
    if (stop_after > 0 && asked.size() >= stop_after) stop = true;
    if (throw_at > 0 && asked.size() == throw_at) throw std::runtime_error("the store is away");
    return f_(x);
  }
  bool stop_requested() const override { return stop; }

  std::vector<std::vector<double>> asked;
  std::size_t stop_after = 0;
  std::size_t throw_at = 0;
  bool stop = false;

 private:
  F f_;
  G g_;
};

double rosenbrock(const std::vector<double>& x) {
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

OptimizerSpec spec_for(Algorithm local) {
  OptimizerSpec spec;
  spec.local_algorithm = local;
  spec.local_stopping = {2000, 0.0, 1e-10, 1e-8};
  spec.seed = 7;
  return spec;
}

struct RosenbrockCase {
  Algorithm algorithm;
  int budget;
  double tolerance;  // on each coordinate of the optimum (1, 1)
};

// Local searches from the classic start (−1.2, 1); global ones on the box
// [−2, 2]². The tolerances are what each method reaches on this budget:
// the evolutionary ones (ISRES, ESCH) only roughly.
TEST(NloptOptimizer, EveryAlgorithmFindsRosenbrocksMinimum) {
  const std::vector<RosenbrockCase> cases = {
      {Algorithm::Bobyqa, 4000, 1e-3},    {Algorithm::Cobyla, 20000, 1e-2},
      {Algorithm::Sbplx, 20000, 1e-3},    {Algorithm::Newuoa, 4000, 1e-3},
      {Algorithm::NelderMead, 20000, 1e-3}, {Algorithm::Praxis, 20000, 1e-3},
      {Algorithm::DirectL, 20000, 2e-2},  {Algorithm::Crs2Lm, 20000, 2e-2},
      {Algorithm::Isres, 40000, 0.15},    {Algorithm::Esch, 40000, 0.3},
      {Algorithm::Mlsl, 20000, 1e-3},     {Algorithm::Auglag, 20000, 1e-3},
  };
  ASSERT_EQ(cases.size(), kAlgorithmTable.size());
  for (const RosenbrockCase& c : cases) {
    SCOPED_TRACE(std::string(to_string(c.algorithm)));
    FunctionProblem problem(rosenbrock);
    const StoppingCriteria stopping{c.budget, 0.0, 1e-14, 1e-10};
    const auto optimizer = make_nlopt_optimizer(c.algorithm, stopping, spec_for(Algorithm::Bobyqa));
    const OptimizerRun run = optimizer->minimize({{-2.0, -2.0}, {2.0, 2.0}}, {-1.2, 1.0}, {}, problem);
    EXPECT_TRUE(is_success(run.result)) << to_string(run.result) << " " << run.message;
    ASSERT_FALSE(problem.asked.empty());
    EXPECT_LE(problem.asked.size(), static_cast<std::size_t>(c.budget));
    // The best point asked, as a study keeps it.
    std::vector<double> best = problem.asked.front();
    for (const auto& x : problem.asked) {
      if (rosenbrock(x) < rosenbrock(best)) best = x;
    }
    EXPECT_NEAR(best[0], 1.0, c.tolerance);
    EXPECT_NEAR(best[1], 1.0, c.tolerance);
  }
}

// min (x − 2)² + (y − 1)²  s.t.  x + y <= 1: the projection of (2, 1) on the
// half-plane, (1, 0), with f = 2. And min (x − 2)² + (y − 2)² s.t. x² + y² <= 1:
// (1/√2, 1/√2).
TEST(NloptOptimizer, TheConstrainedAlgorithmsFindTheConstrainedOptimum) {
  struct Case {
    const char* name;
    FunctionProblem::F f;
    FunctionProblem::G g;
    std::vector<double> optimum;
  };
  const double r = 1.0 / std::sqrt(2.0);
  const std::vector<Case> problems = {
      {"half-plane", [](const auto& x) { return std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2); },
       [](const auto& x, std::span<double> g) { g[0] = x[0] + x[1] - 1.0; }, {1.0, 0.0}},
      {"disc", [](const auto& x) { return std::pow(x[0] - 2, 2) + std::pow(x[1] - 2, 2); },
       [](const auto& x, std::span<double> g) { g[0] = x[0] * x[0] + x[1] * x[1] - 1.0; }, {r, r}},
  };
  for (const Case& p : problems) {
    for (const auto& [algorithm, budget, tolerance] :
         {std::tuple{Algorithm::Cobyla, 2000, 1e-4}, std::tuple{Algorithm::Isres, 40000, 2e-2},
          std::tuple{Algorithm::Auglag, 20000, 1e-3}}) {
      SCOPED_TRACE(std::string(p.name) + " " + std::string(to_string(algorithm)));
      FunctionProblem problem(p.f, p.g);
      const auto optimizer =
          make_nlopt_optimizer(algorithm, {budget, 0.0, 0.0, 1e-10}, spec_for(Algorithm::Sbplx));
      const OptimizerRun run = optimizer->minimize({{-3.0, -3.0}, {3.0, 3.0}}, {-1.0, -1.0}, {1e-9}, problem);
      EXPECT_TRUE(is_success(run.result)) << to_string(run.result) << " " << run.message;
      // The best feasible point asked.
      double best_f = INFINITY;
      std::vector<double> best;
      bool infeasible_seen = false;
      for (const auto& x : problem.asked) {
        double g = 0.0;
        p.g(x, std::span<double>(&g, 1));
        if (g > 1e-9) infeasible_seen = true;
        if (g <= 1e-9 && p.f(x) < best_f) {
          best_f = p.f(x);
          best = x;
        }
      }
      ASSERT_FALSE(best.empty());
      EXPECT_NEAR(best[0], p.optimum[0], tolerance);
      EXPECT_NEAR(best[1], p.optimum[1], tolerance);
      // The unconstrained optimum is outside: the search met the boundary from both sides.
      EXPECT_TRUE(infeasible_seen);
    }
  }
}

// NLopt asks g at the x it has just asked f at; the answer comes from that
// evaluation, so no point is evaluated twice in a row.
TEST(NloptOptimizer, TheConstraintsCostNoSecondEvaluation) {
  FunctionProblem problem([](const auto& x) { return std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2); },
                          [](const auto& x, std::span<double> g) {
                            g[0] = x[0] + x[1] - 1.0;
                            g[1] = -x[1];  // y >= 0
                          });
  const auto optimizer = make_nlopt_optimizer(Algorithm::Cobyla, {300, 0.0, 0.0, 1e-8}, spec_for(Algorithm::Sbplx));
  optimizer->minimize({{-3.0, -3.0}, {3.0, 3.0}}, {0.0, 0.0}, {1e-9, 1e-9}, problem);
  ASSERT_GT(problem.asked.size(), 10u);
  for (std::size_t i = 1; i < problem.asked.size(); ++i) {
    EXPECT_FALSE(std::bit_cast<std::uint64_t>(problem.asked[i][0]) ==
                     std::bit_cast<std::uint64_t>(problem.asked[i - 1][0]) &&
                 std::bit_cast<std::uint64_t>(problem.asked[i][1]) ==
                     std::bit_cast<std::uint64_t>(problem.asked[i - 1][1]))
        << "evaluation " << i;
  }
}

TEST(NloptOptimizer, AStopRequestEndsTheRunAsForcedStop) {
  for (Algorithm algorithm : {Algorithm::Bobyqa, Algorithm::Isres, Algorithm::Auglag}) {
    SCOPED_TRACE(std::string(to_string(algorithm)));
    FunctionProblem problem(rosenbrock);
    problem.stop_after = 10;
    const auto optimizer = make_nlopt_optimizer(algorithm, {1000, 0.0, 0.0, 1e-8}, spec_for(Algorithm::Bobyqa));
    const OptimizerRun run = optimizer->minimize({{-2.0, -2.0}, {2.0, 2.0}}, {-1.2, 1.0}, {}, problem);
    EXPECT_EQ(run.result, OptimizerResult::ForcedStop);
    EXPECT_EQ(run.message, "cancelled");
    EXPECT_EQ(problem.asked.size(), 10u);
  }
}

// maxeval holds for every algorithm, AUGLAG's subsidiary searches included.
TEST(NloptOptimizer, NoAlgorithmAsksPastMaxeval) {
  for (const AlgorithmInfo& row : kAlgorithmTable) {
    SCOPED_TRACE(std::string(row.name));
    for (int budget : {5, 7, 40}) {
      FunctionProblem problem(rosenbrock);
      const auto optimizer = make_nlopt_optimizer(row.algorithm, {budget, 0.0, 0.0, 0.0}, spec_for(Algorithm::Bobyqa));
      const OptimizerRun run = optimizer->minimize({{-2.0, -2.0}, {2.0, 2.0}}, {-1.2, 1.0}, {}, problem);
      EXPECT_LE(problem.asked.size(), static_cast<std::size_t>(budget)) << budget;
      EXPECT_EQ(run.result, OptimizerResult::MaxevalReached) << budget << " " << run.message;
    }
  }
}

TEST(NloptOptimizer, AFailingProblemIsRethrown) {
  FunctionProblem problem(rosenbrock);
  problem.throw_at = 5;
  const auto optimizer = make_nlopt_optimizer(Algorithm::Sbplx, {1000, 0.0, 0.0, 1e-8}, spec_for(Algorithm::Bobyqa));
  EXPECT_THROW(optimizer->minimize({{-2.0, -2.0}, {2.0, 2.0}}, {-1.2, 1.0}, {}, problem), std::runtime_error);
  EXPECT_EQ(problem.asked.size(), 5u);
}

TEST(NloptOptimizer, TheSameSeedAsksTheSamePoints) {
  for (Algorithm algorithm : {Algorithm::Crs2Lm, Algorithm::Isres, Algorithm::Esch, Algorithm::Mlsl}) {
    SCOPED_TRACE(std::string(to_string(algorithm)));
    const auto run = [algorithm] {
      FunctionProblem problem(rosenbrock);
      make_nlopt_optimizer(algorithm, {300, 0.0, 0.0, 0.0}, spec_for(Algorithm::Bobyqa))
          ->minimize({{-2.0, -2.0}, {2.0, 2.0}}, {-1.2, 1.0}, {}, problem);
      return problem.asked;
    };
    EXPECT_EQ(run(), run());
  }
}

}  // namespace
}  // namespace floatarm::study
