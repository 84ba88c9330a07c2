// Constraints as data (issue 14 §2) through the whole study: COBYLA, ISRES and
// AUGLAG reach a constrained optimum known in closed form, every evaluation
// carries its g_j and is counted infeasible where it should, thresholds
// relative to the paper's value, nothing feasible, refusals naming the field,
// and a resumed constrained study asking what an uninterrupted one asks.

#include "floatarm/study/constraints.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/study.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::field_of;

// J = ((a0 − 60)/10)² + ((c1 − 66)/10)², unconstrained optimum (60, 66), and
// two metrics that are plain functions of the coefficients:
//   mean_energy_J = a0, min_c_f_percent = c1 − 50.
class MeteredQuadratic final : public Objective {
 public:
  ObjectiveValue evaluate(const CoefficientValues& values, const CancellationToken&) override {
    ++evaluations;
    double a0 = 0.0, c1 = 0.0;
    for (const CoefficientValue& v : values) {
      if (v.name == Coefficient::A0) a0 = v.value;
      if (v.name == Coefficient::C1) c1 = v.value;
    }
    ObjectiveValue out;
    out.value = std::pow((a0 - 60.0) / 10.0, 2) + std::pow((c1 - 66.0) / 10.0, 2);
    out.components.error_m = out.value;
    out.components.mean_energy_J = a0;
    out.components.min_c_f_percent = c1 - 50.0;
    return out;
  }
  int evaluations = 0;
};

std::vector<CoefficientSpec> a0_c1() { return {{Coefficient::A0, {}, {}, {}}, {Coefficient::C1, {}, {}, {}}}; }

OptimizerSpec optimizer(Algorithm algorithm, int max_evaluations) {
  OptimizerSpec spec;
  spec.algorithm = algorithm;
  spec.stopping = {max_evaluations, 0.0, 0.0, 1e-8};
  spec.local_algorithm = Algorithm::Sbplx;
  spec.local_stopping = {500, 0.0, 1e-10, 1e-8};
  spec.seed = 3;
  return spec;
}

ConstraintSpec at_most(Metric metric, double limit, ConstraintReference reference = ConstraintReference::Absolute) {
  return {metric, ConstraintSense::AtMost, limit, reference};
}
ConstraintSpec at_least(Metric metric, double limit) {
  return {metric, ConstraintSense::AtLeast, limit, ConstraintReference::Absolute};
}

struct StudyRun {
  StudyResult result;
  std::vector<EvaluationRecord> records;
};

StudyRun run(const OptimizerSpec& spec, const std::vector<ConstraintSpec>& constraints) {
  MeteredQuadratic objective;
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  StudyRun out{run_study(a0_c1(), spec, objective, nullptr, options, constraints), {}};
  out.records = store.load();
  return out;
}

// a0 <= 50 and c1 − 50 >= 20: the optimum moves from (60, 66) to (50, 70).
TEST(Constraints, EachConstrainedAlgorithmReachesTheConstrainedOptimum) {
  const std::vector<ConstraintSpec> constraints = {at_most(Metric::MeanEnergy, 50.0),
                                                   at_least(Metric::MinCf, 20.0)};
  for (const auto& [algorithm, budget, tolerance] :
       {std::tuple{Algorithm::Cobyla, 400, 1e-3}, std::tuple{Algorithm::Isres, 6000, 0.3},
        std::tuple{Algorithm::Auglag, 6000, 1e-2}}) {
    SCOPED_TRACE(std::string(to_string(algorithm)));
    const StudyRun r = run(optimizer(algorithm, budget), constraints);
    ASSERT_TRUE(r.result.best.has_value()) << r.result.message;
    EXPECT_NEAR(r.result.fitted[0], 50.0, tolerance);
    EXPECT_NEAR(r.result.fitted[1], 70.0, tolerance);
    EXPECT_TRUE(r.result.best->feasible);
    EXPECT_EQ(r.result.constraint_thresholds, (std::vector<double>{50.0, 20.0}));
    // Every evaluation carries g_j = a0 − 50 and 20 − (c1 − 50), and is counted.
    std::uint64_t infeasible = 0;
    for (const EvaluationRecord& e : r.records) {
      ASSERT_EQ(e.constraint_violations.size(), 2u);
      EXPECT_EQ(e.constraint_violations[0], e.coefficients[0] - 50.0);
      EXPECT_EQ(e.constraint_violations[1], 20.0 - (e.coefficients[1] - 50.0));
      const bool feasible = e.constraint_violations[0] <= 50.0 * kConstraintRelativeTolerance &&
                            e.constraint_violations[1] <= 20.0 * kConstraintRelativeTolerance;
      EXPECT_EQ(e.feasible, feasible) << e.index;
      if (!feasible) ++infeasible;
      // The best is the lowest objective among the feasible ones.
      if (feasible) {
        EXPECT_GE(e.objective, r.result.best->objective);
      }
    }
    EXPECT_GT(infeasible, 0u);  // the search met the boundary from outside too: shown, not hidden
    EXPECT_EQ(r.result.infeasible_evaluations, infeasible);
    // The reports carry g against the same thresholds: the paper's (55, 60) breaks both.
    ASSERT_TRUE(r.result.paper_training.has_value());
    EXPECT_FALSE(r.result.paper_training->feasible);
    EXPECT_EQ(r.result.paper_training->constraint_violations, (std::vector<double>{5.0, 10.0}));
    ASSERT_TRUE(r.result.fitted_training.has_value());
    EXPECT_TRUE(r.result.fitted_training->feasible);
  }
}

// EN_j at most 0.9 × the paper's: the paper's a0 = 55 gives a threshold of 49.5.
TEST(Constraints, AThresholdRelativeToThePapersValue) {
  const StudyRun r = run(optimizer(Algorithm::Cobyla, 400), {at_most(Metric::MeanEnergy, 0.9, ConstraintReference::Paper)});
  ASSERT_EQ(r.result.constraint_thresholds.size(), 1u);
  EXPECT_DOUBLE_EQ(r.result.constraint_thresholds[0], 0.9 * 55.0);
  ASSERT_TRUE(r.result.best.has_value());
  EXPECT_NEAR(r.result.fitted[0], 49.5, 1e-3);
  EXPECT_NEAR(r.result.fitted[1], 66.0, 1e-3);
}

TEST(Constraints, WhenNothingIsFeasibleTheStartStandsAndTheMessageSaysSo) {
  const StudyRun r = run(optimizer(Algorithm::Cobyla, 60), {at_least(Metric::MeanEnergy, 1000.0)});
  EXPECT_FALSE(r.result.best.has_value());
  EXPECT_EQ(r.result.fitted, r.result.start);
  EXPECT_NE(r.result.message.find("no evaluation satisfied the constraints"), std::string::npos) << r.result.message;
  EXPECT_EQ(r.result.infeasible_evaluations, r.records.size());
  EXPECT_FALSE(r.records.empty());
}

TEST(Constraints, NoConstraintsMeansEveryEvaluationIsFeasible) {
  const StudyRun r = run(optimizer(Algorithm::Cobyla, 100), {});
  for (const EvaluationRecord& e : r.records) {
    EXPECT_TRUE(e.constraint_violations.empty());
    EXPECT_TRUE(e.feasible);
  }
  EXPECT_EQ(r.result.infeasible_evaluations, 0u);
  EXPECT_NEAR(r.result.fitted[0], 60.0, 1e-3);
}

TEST(Constraints, BadConstraintsAndAlgorithmsThatCannotTakeThemAreRefused) {
  const auto refused = [](const OptimizerSpec& spec, const std::vector<ConstraintSpec>& constraints) {
    return field_of([&] { validate(constraints, spec); });
  };
  const std::vector<ConstraintSpec> one = {at_most(Metric::MeanEnergy, 50.0)};
  for (Algorithm a : {Algorithm::Bobyqa, Algorithm::Sbplx, Algorithm::DirectL, Algorithm::Mlsl, Algorithm::Esch}) {
    EXPECT_EQ(refused(optimizer(a, 10), one), "optimizer.algorithm") << to_string(a);
    EXPECT_EQ(refused(optimizer(a, 10), {}), "") << to_string(a);  // no constraints: any algorithm
  }
  OptimizerSpec polished = optimizer(Algorithm::Isres, 10);
  polished.polish = Algorithm::Bobyqa;
  EXPECT_EQ(refused(polished, one), "optimizer.polish");
  polished.polish = Algorithm::Cobyla;
  EXPECT_EQ(refused(polished, one), "");
  EXPECT_EQ(refused(optimizer(Algorithm::Cobyla, 10), {at_most(Metric::MeanEnergy, NAN)}), "constraints[0].limit");
  EXPECT_EQ(refused(optimizer(Algorithm::Cobyla, 10),
                    {one[0], at_most(Metric::MeanEnergy, -1.0, ConstraintReference::Paper)}),
            "constraints[1].limit");
  EXPECT_EQ(refused(optimizer(Algorithm::Cobyla, 10), std::vector<ConstraintSpec>(kMaxConstraints + 1, one[0])),
            "constraints");
  // run_study checks them too.
  MeteredQuadratic objective;
  EXPECT_EQ(field_of([&] { run_study(a0_c1(), optimizer(Algorithm::Bobyqa, 10), objective, nullptr, {}, one); }),
            "optimizer.algorithm");
  EXPECT_EQ(objective.evaluations, 0);
}

// Stopped after 12 evaluations and run again on the same store, the study
// replays them (g from the stored components) and then asks exactly what an
// uninterrupted run asks.
TEST(Constraints, AResumedConstrainedStudyAsksWhatAnUninterruptedOneAsks) {
  const std::vector<ConstraintSpec> constraints = {at_most(Metric::MeanEnergy, 50.0), at_least(Metric::MinCf, 20.0)};
  for (Algorithm algorithm : {Algorithm::Cobyla, Algorithm::Isres, Algorithm::Auglag}) {
    SCOPED_TRACE(std::string(to_string(algorithm)));
    const OptimizerSpec spec = optimizer(algorithm, 1000);
    const StudyRun whole = run(spec, constraints);

    testing::StopAfter stop(12);
    InMemoryEvaluationStore store;
    MeteredQuadratic objective;
    StudyOptions options;
    options.store = &store;
    options.observer = &stop;
    options.cancel = &stop.token;
    const StudyResult first = run_study(a0_c1(), spec, objective, nullptr, options, constraints);
    EXPECT_TRUE(first.cancelled);
    ASSERT_EQ(store.size(), 12u);

    options.observer = nullptr;
    options.cancel = nullptr;
    const StudyResult resumed = run_study(a0_c1(), spec, objective, nullptr, options, constraints);
    EXPECT_EQ(resumed.replayed, 12u);
    EXPECT_EQ(resumed.discarded, 0u);
    const std::vector<EvaluationRecord> records = store.load();
    ASSERT_EQ(records.size(), whole.records.size());
    for (std::size_t i = 0; i < records.size(); ++i) {
      EXPECT_EQ(records[i].coefficients, whole.records[i].coefficients) << i;
      EXPECT_EQ(records[i].feasible, whole.records[i].feasible) << i;
    }
    ASSERT_TRUE(resumed.best && whole.result.best);
    EXPECT_EQ(resumed.fitted, whole.result.fitted);
    EXPECT_EQ(resumed.infeasible_evaluations, whole.result.infeasible_evaluations);
  }
}

}  // namespace
}  // namespace floatarm::study
