// The multi-objective study (pareto_scan.hpp) on a two-objective problem whose
// front is known in closed form (issue 14 §9): two quadratics in (a0, c1)
// with minima at (40, 60) and (60, 70),
//   f1 = ((a0 − 40)/10)² + ((c1 − 60)/10)²,   f2 = ((a0 − 60)/10)² + ((c1 − 70)/10)²,
// whose Pareto set is the segment between the minima, so on the front
// √f1 + √f2 = √5. Also the weight lattice, the scalarisations, the
// hypervolume against a quadrature of the true front, the knee, refusals and
// a resumed scan.

#include "floatarm/study/pareto_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/study.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::field_of;

class TwoQuadratics final : public Objective {
 public:
  ObjectiveValue evaluate(const CoefficientValues& values, const CancellationToken&) override {
    double a0 = 0.0, c1 = 0.0;
    for (const CoefficientValue& v : values) {
      if (v.name == Coefficient::A0) a0 = v.value;
      if (v.name == Coefficient::C1) c1 = v.value;
    }
    ObjectiveValue out;
    out.components.first_error_mean_m = f1(a0, c1);
    out.components.mean_energy_J = std::pow((a0 - 60.0) / 10.0, 2) + std::pow((c1 - 70.0) / 10.0, 2);
    out.value = out.components.first_error_mean_m;  // the study replaces it by the scalarisation
    return out;
  }
  static double f1(double a0, double c1) { return std::pow((a0 - 40.0) / 10.0, 2) + std::pow((c1 - 60.0) / 10.0, 2); }
};

std::vector<CoefficientSpec> a0_c1() { return {{Coefficient::A0, {}, {}, {}}, {Coefficient::C1, {}, {}, {}}}; }

ParetoSpec two_objectives(Scalarisation method) {
  ParetoSpec spec;
  spec.objectives = {Metric::FirstErrorMean, Metric::MeanEnergy};
  spec.method = method;
  spec.divisions = 10;
  return spec;
}

OptimizerSpec bobyqa(int max_evaluations) {
  OptimizerSpec spec;
  spec.algorithm = Algorithm::Bobyqa;
  spec.stopping = {max_evaluations, 0.0, 0.0, 1e-8};
  return spec;
}

// The true front's hypervolume in the normalised units, by the midpoint rule:
// f2(f1) = (√5 − √f1)² for f1 in [0, 5], reference (r1, r2), scales (s1, s2).
double true_hypervolume(double r1, double r2, double s1, double s2) {
  const int n = 200000;
  double area = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f1 = (i + 0.5) * r1 / n;
    const double f2 = f1 <= 5.0 ? std::pow(std::sqrt(5.0) - std::sqrt(f1), 2) : 0.0;
    area += std::max(0.0, r2 - f2) * r1 / n;
  }
  return area / (s1 * s2);
}

struct Scan {
  StudyResult result;
  std::vector<EvaluationRecord> records;
};

Scan scan(const ParetoSpec& spec, const OptimizerSpec& optimizer, StudyOptions options = {}) {
  TwoQuadratics objective;
  InMemoryEvaluationStore own;
  if (options.store == nullptr) options.store = &own;
  Scan out{run_study(a0_c1(), optimizer, objective, nullptr, options, {}, &spec), {}};
  out.records = options.store->load();
  return out;
}

TEST(ParetoScan, TheWeightLatticeCoversTheSimplex) {
  const auto two = weight_vectors(2, 10);
  ASSERT_EQ(two.size(), 11u);
  EXPECT_EQ(two.front(), (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(two.back(), (std::vector<double>{0.0, 1.0}));
  const auto three = weight_vectors(3, 4);
  EXPECT_EQ(three.size(), 15u);  // C(6, 2)
  EXPECT_EQ(weight_count(3, 4), 15u);
  EXPECT_EQ(weight_count(4, 3), 20u);  // C(6, 3)
  for (const auto& w : three) {
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
    for (double v : w) EXPECT_GE(v, 0.0);
  }
  EXPECT_DOUBLE_EQ(scalarise({2.0, 1.0}, {0.25, 0.75}, Scalarisation::WeightedSum, 0.0), 1.25);
  EXPECT_DOUBLE_EQ(scalarise({2.0, 1.0}, {0.25, 0.75}, Scalarisation::Chebyshev, 0.1), 0.75 + 0.125);
}

// BOBYQA for the smooth weighted sum; SBPLX for the Chebyshev form, whose max
// is not smooth (a quadratic model fits it badly).
TEST(ParetoScan, BothScalarisationsTraceTheKnownFront) {
  for (Scalarisation method : {Scalarisation::WeightedSum, Scalarisation::Chebyshev}) {
    SCOPED_TRACE(to_string(method));
    OptimizerSpec optimizer = bobyqa(80);
    if (method == Scalarisation::Chebyshev) {
      optimizer.algorithm = Algorithm::Sbplx;
      optimizer.stopping = {400, 0.0, 0.0, 1e-10};
    }
    const Scan s = scan(two_objectives(method), optimizer);
    ASSERT_TRUE(s.result.pareto.has_value());
    const ParetoResult& p = *s.result.pareto;
    // The paper's (55, 60): f = (2.25, 1.25), the scales and half the default reference.
    EXPECT_DOUBLE_EQ(p.paper_point[0], 2.25);
    EXPECT_DOUBLE_EQ(p.paper_point[1], 1.25);
    EXPECT_EQ(p.scales, p.paper_point);
    EXPECT_EQ(p.reference, (std::vector<double>{4.5, 2.5}));
    ASSERT_EQ(p.runs.size(), 11u);
    // Each run's best is on the front, and they are spread along it.
    std::vector<double> f1s;
    for (const ParetoRun& run : p.runs) {
      ASSERT_TRUE(run.best_index.has_value());
      const EvaluationRecord& best = s.records[*run.best_index];
      EXPECT_EQ(best.phase, &run - p.runs.data());
      const double f1 = best.components.first_error_mean_m, f2 = best.components.mean_energy_J;
      EXPECT_NEAR(std::sqrt(f1) + std::sqrt(f2), std::sqrt(5.0), 2e-3) << f1 << ", " << f2;
      f1s.push_back(f1);
    }
    std::sort(f1s.begin(), f1s.end());
    f1s.erase(std::unique(f1s.begin(), f1s.end(), [](double a, double b) { return std::abs(a - b) < 1e-3; }),
              f1s.end());
    EXPECT_GE(f1s.size(), 10u);  // at least 10 distinct front points
    EXPECT_NEAR(f1s.front(), 0.0, 1e-4);
    EXPECT_NEAR(f1s.back(), 5.0, 1e-2);
    // The front: non-dominated, sorted by f1, none beyond the true front (it
    // also holds evaluations between the runs' optima that nothing dominates).
    ASSERT_GE(p.front.size(), 10u);
    for (std::size_t i = 0; i < p.front.size(); ++i) {
      const ParetoPoint& q = p.front[i];
      EXPECT_GE(std::sqrt(q.objectives[0]) + std::sqrt(q.objectives[1]), std::sqrt(5.0) - 1e-9);
      if (i > 0) {
        EXPECT_LE(p.front[i - 1].objectives[0], q.objectives[0]);
        EXPECT_GE(p.front[i - 1].objectives[1], q.objectives[1]);
      }
    }
    // The hypervolume: below the true front's, and close to it (eleven points
    // of a curved front leave gaps: 96 % of it for eleven evenly weighted optima).
    const double truth = true_hypervolume(4.5, 2.5, 2.25, 1.25);
    EXPECT_LE(p.hypervolume, truth + 1e-6);
    EXPECT_GE(p.hypervolume, 0.95 * truth) << truth;
    EXPECT_NEAR(p.paper_hypervolume, 1.0, 1e-12);  // (2 − 1)(2 − 1)
    ASSERT_EQ(p.hypervolume_history.size(), 11u);
    for (std::size_t i = 1; i < p.hypervolume_history.size(); ++i) {
      EXPECT_GE(p.hypervolume_history[i].second, p.hypervolume_history[i - 1].second);
      EXPECT_GT(p.hypervolume_history[i].first, p.hypervolume_history[i - 1].first);
    }
    EXPECT_EQ(p.hypervolume_history.back().first, s.records.size());
    EXPECT_DOUBLE_EQ(p.hypervolume_history.back().second, p.hypervolume);
    // The knee is on the front and is the study's fitted point.
    ASSERT_TRUE(p.knee_index.has_value());
    ASSERT_TRUE(s.result.best.has_value());
    EXPECT_EQ(s.result.best->index, *p.knee_index);
    EXPECT_EQ(s.result.fitted, s.result.best->coefficients);
  }
}

// Warm starts: each run after the first starts where the one before ended.
TEST(ParetoScan, EachRunStartsFromTheBestOfTheRunBefore) {
  const Scan s = scan(two_objectives(Scalarisation::Chebyshev), bobyqa(40));
  const ParetoResult& p = *s.result.pareto;
  EXPECT_EQ(p.runs[0].start, s.result.start);
  for (std::size_t i = 1; i < p.runs.size(); ++i) {
    ASSERT_TRUE(p.runs[i - 1].best_index.has_value());
    EXPECT_EQ(p.runs[i].start, s.records[*p.runs[i - 1].best_index].coefficients) << i;
  }
}

// Stopped in the fourth run and run again on the same store, the scan replays
// and then asks exactly what an uninterrupted one asks.
TEST(ParetoScan, AResumedScanAsksWhatAnUninterruptedOneAsks) {
  const ParetoSpec spec = two_objectives(Scalarisation::Chebyshev);
  const Scan whole = scan(spec, bobyqa(30));

  testing::StopAfter stop(100);
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  options.observer = &stop;
  options.cancel = &stop.token;
  const Scan first = scan(spec, bobyqa(30), options);
  EXPECT_TRUE(first.result.cancelled);
  ASSERT_EQ(store.size(), 100u);
  options.observer = nullptr;
  options.cancel = nullptr;
  const Scan resumed = scan(spec, bobyqa(30), options);
  EXPECT_EQ(resumed.result.replayed, 100u);
  EXPECT_EQ(resumed.result.discarded, 0u);
  ASSERT_EQ(resumed.records.size(), whole.records.size());
  for (std::size_t i = 0; i < whole.records.size(); ++i) {
    EXPECT_EQ(resumed.records[i].coefficients, whole.records[i].coefficients) << i;
    EXPECT_EQ(resumed.records[i].phase, whole.records[i].phase) << i;
  }
  EXPECT_EQ(resumed.result.pareto->hypervolume, whole.result.pareto->hypervolume);
  EXPECT_EQ(resumed.result.fitted, whole.result.fitted);
}

// With a constraint a0 >= 50, the front is the part of the segment with a0 >= 50.
TEST(ParetoScan, ConstraintsCutTheFront) {
  OptimizerSpec cobyla = bobyqa(200);
  cobyla.algorithm = Algorithm::Cobyla;
  TwoQuadratics objective;
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  const ParetoSpec spec = two_objectives(Scalarisation::Chebyshev);
  // mean_servos is 0 here, so the constraint is on a metric the objective sets: a0 via f1.
  const std::vector<ConstraintSpec> a0_at_least_50 = {
      {Metric::FirstErrorMean, ConstraintSense::AtLeast, 1.25, ConstraintReference::Absolute}};  // f1 >= 1.25
  const StudyResult r = run_study(a0_c1(), cobyla, objective, nullptr, options, a0_at_least_50, &spec);
  ASSERT_TRUE(r.pareto.has_value());
  ASSERT_FALSE(r.pareto->front.empty());
  for (const ParetoPoint& q : r.pareto->front) {
    EXPECT_GE(q.objectives[0], 1.25 * (1.0 - 1e-6));
  }
  EXPECT_GT(r.infeasible_evaluations, 0u);
}

TEST(ParetoScan, BadScansAreRefusedNamingTheField) {
  const OptimizerSpec o = bobyqa(10);
  const auto refused = [&](ParetoSpec spec, OptimizerSpec optimizer) {
    return field_of([&] { validate(spec, optimizer); });
  };
  ParetoSpec one = two_objectives(Scalarisation::Chebyshev);
  one.objectives.pop_back();
  EXPECT_EQ(refused(one, o), "pareto.objectives");
  ParetoSpec twice = two_objectives(Scalarisation::Chebyshev);
  twice.objectives[1] = twice.objectives[0];
  EXPECT_EQ(refused(twice, o), "pareto.objectives[1]");
  ParetoSpec cf = two_objectives(Scalarisation::Chebyshev);
  cf.objectives[1] = Metric::MinCf;
  EXPECT_EQ(refused(cf, o), "pareto.objectives[1]");
  ParetoSpec many = two_objectives(Scalarisation::Chebyshev);
  many.objectives = {Metric::FirstErrorMean, Metric::MeanEnergy, Metric::MeanNumUpdates, Metric::MeanServos};
  many.divisions = 10;  // C(13, 3) = 286 weights
  EXPECT_EQ(refused(many, o), "pareto.divisions");
  ParetoSpec zero = two_objectives(Scalarisation::Chebyshev);
  zero.divisions = 0;
  EXPECT_EQ(refused(zero, o), "pareto.divisions");
  ParetoSpec rho = two_objectives(Scalarisation::Chebyshev);
  rho.augmentation = -1.0;
  EXPECT_EQ(refused(rho, o), "pareto.augmentation");
  ParetoSpec reference = two_objectives(Scalarisation::Chebyshev);
  reference.reference = std::vector<double>{1.0};
  EXPECT_EQ(refused(reference, o), "pareto.reference");
  reference.reference = std::vector<double>{1.0, 0.0};
  EXPECT_EQ(refused(reference, o), "pareto.reference[1]");
  OptimizerSpec polished = o;
  polished.polish = Algorithm::Sbplx;
  EXPECT_EQ(refused(two_objectives(Scalarisation::Chebyshev), polished), "optimizer.polish");
}

}  // namespace
}  // namespace floatarm::study
