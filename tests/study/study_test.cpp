// The study machinery: NLopt reaching the known optimum of a synthetic
// objective, recording every evaluation, keeping the best, failed evaluations,
// cancellation, resuming from the store, the grid study's reports, and bad
// specs rejected with the field path.

#include "floatarm/study/study.hpp"

#include <gtest/gtest.h>
#include <nlopt.h>

#include <bit>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/quadratic_objective.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::field_of;

using core::SpecError;

// Optimum at a0 = 48, c1 = 66, inside the default box and away from the start (55, 60).
QuadraticObjective quadratic() {
  return QuadraticObjective({{Coefficient::A0, 48.0, 10.0}, {Coefficient::C1, 66.0, 10.0}}, 1.0);
}

std::vector<CoefficientSpec> a0_c1() {
  return {{Coefficient::A0, {}, {}, {}}, {Coefficient::C1, {}, {}, {}}};
}

OptimizerSpec optimizer(Algorithm algorithm, int max_evaluations) {
  OptimizerSpec spec;
  spec.algorithm = algorithm;
  spec.stopping.max_evaluations = max_evaluations;
  spec.stopping.xtol_rel = 1e-6;
  return spec;
}

double min_recorded(const std::vector<EvaluationRecord>& records) {
  double best = INFINITY;
  for (const EvaluationRecord& r : records) {
    if (!r.failed) best = std::min(best, r.objective);
  }
  return best;
}

TEST(Study, LocalAlgorithmsReachTheKnownOptimum) {
  for (Algorithm algorithm : {Algorithm::Bobyqa, Algorithm::Cobyla, Algorithm::Sbplx,
                              Algorithm::Newuoa, Algorithm::NelderMead, Algorithm::Praxis}) {
    SCOPED_TRACE(std::string(to_string(algorithm)));
    QuadraticObjective objective = quadratic();
    InMemoryEvaluationStore store;
    StudyOptions options;
    options.store = &store;
    const StudyResult r =
        run_study(a0_c1(), optimizer(algorithm, 400), objective, nullptr, options);
    ASSERT_TRUE(r.best.has_value());
    EXPECT_NEAR(r.fitted[0], 48.0, 0.05);
    EXPECT_NEAR(r.fitted[1], 66.0, 0.05);
    EXPECT_NEAR(r.best->objective, 1.0, 1e-4);
    EXPECT_EQ(r.fitted_coefficients.a0, r.fitted[0]);
    EXPECT_EQ(r.fitted_coefficients.a1, core::HeuristicCoefficients{}.a1);
    EXPECT_TRUE(is_success(r.result)) << to_string(r.result);
    // Every evaluation recorded, in order, and the best is the lowest of them.
    const std::vector<EvaluationRecord> records = store.load();
    ASSERT_EQ(records.size(), r.evaluations);
    EXPECT_EQ(static_cast<int>(records.size()), objective.evaluations() - 2);  // minus 2 reports
    for (std::size_t i = 0; i < records.size(); ++i) EXPECT_EQ(records[i].index, i);
    EXPECT_EQ(r.best->objective, min_recorded(records));
    EXPECT_EQ(records[0].coefficients, (std::vector<double>{55.0, 60.0}));  // the paper's start
    // Reports: the paper's coefficients and the fitted ones.
    ASSERT_TRUE(r.paper_training && r.fitted_training);
    EXPECT_DOUBLE_EQ(r.paper_training->value.value, 1.0 + 0.49 + 0.36);
    EXPECT_EQ(r.fitted_training->value.value, r.best->objective);
    EXPECT_FALSE(r.paper_validation.has_value());
  }
}

TEST(Study, GlobalSearchesWithAPolishReachTheOptimum) {
  for (Algorithm algorithm : {Algorithm::DirectL, Algorithm::Crs2Lm, Algorithm::Isres,
                              Algorithm::Esch, Algorithm::Mlsl}) {
    SCOPED_TRACE(std::string(to_string(algorithm)));
    QuadraticObjective objective = quadratic();
    OptimizerSpec spec = optimizer(algorithm, 300);
    spec.polish = Algorithm::Bobyqa;
    const StudyResult r = run_study(a0_c1(), spec, objective, nullptr);
    ASSERT_TRUE(r.best.has_value());
    EXPECT_NEAR(r.fitted[0], 48.0, 0.05);
    EXPECT_NEAR(r.fitted[1], 66.0, 0.05);
    ASSERT_TRUE(r.polish_result.has_value());
    EXPECT_EQ(r.result, OptimizerResult::MaxevalReached);
    EXPECT_GT(r.evaluations, 300u);  // the polish counts on
  }
}

TEST(Study, AStochasticSearchIsReproducibleFromItsSeed) {
  std::vector<std::vector<double>> runs[3];
  for (int k = 0; k < 3; ++k) {
    QuadraticObjective objective = quadratic();
    InMemoryEvaluationStore store;
    OptimizerSpec spec = optimizer(Algorithm::Esch, 40);
    spec.seed = k < 2 ? 11 : 12;
    StudyOptions options;
    options.store = &store;
    run_study(a0_c1(), spec, objective, nullptr, options);
    for (const EvaluationRecord& r : store.load()) runs[k].push_back(r.coefficients);
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_NE(runs[0], runs[2]);
}

// Throws in one region, gives NaN in another, else the quadratic.
class Patchy final : public Objective {
 public:
  ObjectiveValue evaluate(const CoefficientValues& c, const CancellationToken& cancel) override {
    if (c[0].value > 60.0) throw std::runtime_error("no scenario ran");
    if (c[0].value < 30.0) return {std::nan(""), {}, {}, {}};
    return inner_.evaluate(c, cancel);
  }

 private:
  QuadraticObjective inner_ = quadratic();
};

TEST(Study, FailingEvaluationsAreRecordedAsFailedAndTheStudyGoesOn) {
  Patchy objective;
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  OptimizerSpec spec = optimizer(Algorithm::DirectL, 60);  // DIRECT samples the whole box
  spec.failed_objective = 777.0;
  const StudyResult r = run_study(a0_c1(), spec, objective, nullptr, options);
  const std::vector<EvaluationRecord> records = store.load();
  int thrown = 0, nan = 0;
  for (const EvaluationRecord& rec : records) {
    if (rec.coefficients[0] > 60.0) {
      EXPECT_TRUE(rec.failed);
      EXPECT_EQ(rec.message, "no scenario ran");
      EXPECT_EQ(rec.objective, 777.0);
      ++thrown;
    } else if (rec.coefficients[0] < 30.0) {
      EXPECT_TRUE(rec.failed);
      EXPECT_NE(rec.message.find("not finite"), std::string::npos);
      ++nan;
    } else {
      EXPECT_FALSE(rec.failed);
    }
  }
  EXPECT_GT(thrown, 0);
  EXPECT_GT(nan, 0);
  EXPECT_EQ(r.failed_evaluations, static_cast<std::uint64_t>(thrown + nan));
  ASSERT_TRUE(r.best.has_value());
  EXPECT_FALSE(r.best->failed);
  EXPECT_LT(r.best->objective, 2.0);
}

TEST(Study, CancellingStopsNloptAndKeepsTheBest) {
  struct CancelAfterFive final : StudyObserver {
    CancellationToken token;
    int calls = 0;
    void on_evaluation(const EvaluationRecord&, const EvaluationRecord* best) override {
      ASSERT_NE(best, nullptr);
      if (++calls == 5) token.cancel();
    }
  } observer;
  QuadraticObjective objective = quadratic();
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  options.observer = &observer;
  options.cancel = &observer.token;
  const StudyResult r =
      run_study(a0_c1(), optimizer(Algorithm::Cobyla, 200), objective, nullptr, options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.result, OptimizerResult::ForcedStop);
  EXPECT_EQ(r.evaluations, 5u);
  EXPECT_EQ(store.size(), 5u);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_EQ(r.best->objective, min_recorded(store.load()));
  EXPECT_FALSE(r.paper_training.has_value());
}

TEST(Study, AResumedStudyReplaysItsHistoryFromTheStore) {
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  QuadraticObjective first = quadratic();
  run_study(a0_c1(), optimizer(Algorithm::Bobyqa, 8), first, nullptr, options);
  ASSERT_EQ(store.size(), 8u);

  // The same study with a larger budget: the first 8 come from the store.
  QuadraticObjective second = quadratic();
  const StudyResult resumed =
      run_study(a0_c1(), optimizer(Algorithm::Bobyqa, 20), second, nullptr, options);
  EXPECT_EQ(resumed.replayed, 8u);
  EXPECT_EQ(resumed.discarded, 0u);
  EXPECT_EQ(second.evaluations(), 20 - 8 + 2);  // + the 2 reports
  EXPECT_EQ(store.size(), 20u);

  QuadraticObjective fresh_objective = quadratic();
  const StudyResult fresh =
      run_study(a0_c1(), optimizer(Algorithm::Bobyqa, 20), fresh_objective, nullptr);
  ASSERT_TRUE(fresh.best && resumed.best);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(fresh.best->objective),
            std::bit_cast<std::uint64_t>(resumed.best->objective));
  EXPECT_EQ(fresh.fitted, resumed.fitted);
}

TEST(Study, AStoreFromAnotherPathIsDiscardedWhereItDiverges) {
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  QuadraticObjective objective = quadratic();
  run_study(a0_c1(), optimizer(Algorithm::Bobyqa, 10), objective, nullptr, options);
  // Another start: the very first request differs.
  std::vector<CoefficientSpec> other = a0_c1();
  other[0].start = 50.0;
  const StudyResult r =
      run_study(other, optimizer(Algorithm::Bobyqa, 10), objective, nullptr, options);
  EXPECT_EQ(r.replayed, 0u);
  EXPECT_EQ(r.discarded, 10u);
  EXPECT_EQ(store.size(), 10u);
  EXPECT_EQ(store.load()[0].coefficients[0], 50.0);
}

TEST(Study, BadSpecsAreRejectedWithTheFieldPath) {
  QuadraticObjective objective = quadratic();
  const auto study = [&](std::vector<CoefficientSpec> c, OptimizerSpec o) {
    return [&objective, c, o] { run_study(c, o, objective, nullptr); };
  };
  const OptimizerSpec good = optimizer(Algorithm::Cobyla, 10);
  std::vector<CoefficientSpec> c = a0_c1();
  c[1].start = 95.0;
  EXPECT_EQ(field_of(study(c, good)), "coefficients[1].start");
  c = a0_c1();
  c[0].lower = 60.0;
  c[0].upper = 40.0;
  EXPECT_EQ(field_of(study(c, good)), "coefficients[0].upper");
  c = a0_c1();
  c[1].name = Coefficient::A0;
  EXPECT_EQ(field_of(study(c, good)), "coefficients[1].name");
  c = {{Coefficient::A0, 0.0, 100.0, 80.0}};  // a0 + a1 = 115 % at the start
  EXPECT_EQ(field_of(study(c, good)), "coefficients");

  const std::vector<CoefficientSpec> one = {{Coefficient::A0, {}, {}, {}}};
  EXPECT_EQ(field_of(study(one, optimizer(Algorithm::Bobyqa, 10))), "optimizer.algorithm");
  EXPECT_EQ(field_of(study(one, good)), "");
  OptimizerSpec polish = good;
  polish.polish = Algorithm::Isres;
  EXPECT_EQ(field_of(study(a0_c1(), polish)), "optimizer.polish");
  OptimizerSpec unbounded = optimizer(Algorithm::DirectL, 0);
  EXPECT_EQ(field_of(study(a0_c1(), unbounded)), "optimizer.stopping");
  OptimizerSpec mlsl = optimizer(Algorithm::Mlsl, 10);
  mlsl.local_algorithm = Algorithm::Esch;
  EXPECT_EQ(field_of(study(a0_c1(), mlsl)), "optimizer.local_algorithm");
  OptimizerSpec penalty = good;
  penalty.failed_objective = INFINITY;
  EXPECT_EQ(field_of(study(a0_c1(), penalty)), "optimizer.failed_objective");
}

// A cliff like a failed region's penalty: 1000 for a0 > 50, a flat 1e-20 · c1 below.
class Cliff final : public Objective {
 public:
  ObjectiveValue evaluate(const CoefficientValues& c, const CancellationToken&) override {
    return {c[0].value > 50.0 ? 1e3 : 1e-20 * c[1].value, {}, {}, {}};
  }
};

TEST(Study, RoundoffLimitedIsReportedAsSuchAndTheBestIsKept) {
  // NLopt 2.7.1's BOBYQA gives up on this cliff with NLOPT_ROUNDOFF_LIMITED, which its
  // C++ API throws as nlopt::roundoff_limited.
  Cliff objective;
  OptimizerSpec spec = optimizer(Algorithm::Bobyqa, 200);
  spec.stopping.xtol_rel = 1e-12;
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  const StudyResult r = run_study(a0_c1(), spec, objective, nullptr, options);
  EXPECT_EQ(r.result, OptimizerResult::RoundoffLimited);
  EXPECT_EQ(to_string(r.result), "roundoff_limited");
  EXPECT_FALSE(r.cancelled);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_LE(r.best->coefficients[0], 50.0);  // below the cliff
  EXPECT_EQ(r.best->objective, min_recorded(store.load()));
  EXPECT_EQ(store.size(), r.evaluations);
  EXPECT_LT(r.evaluations, 200u);
}

TEST(OptimizerNames, TheAlgorithmTableNamesNloptsAlgorithms) {
  const std::vector<std::string_view> names = {"BOBYQA",     "COBYLA", "SBPLX",    "NEWUOA",
                                               "NELDERMEAD", "PRAXIS", "DIRECT_L", "CRS2_LM",
                                               "ISRES",      "ESCH",   "MLSL",     "AUGLAG"};
  ASSERT_EQ(kAlgorithmTable.size(), names.size());
  for (std::size_t i = 0; i < kAlgorithmTable.size(); ++i) {
    const AlgorithmInfo& row = kAlgorithmTable[i];
    EXPECT_EQ(row.name, names[i]);
    EXPECT_EQ(algorithm_from_name(row.name), row.algorithm);
    EXPECT_EQ(to_string(row.algorithm), row.name);
    // NLopt knows the name, and its prefix agrees: L(ocal) or G(lobal), N(o derivatives).
    EXPECT_GE(nlopt_algorithm_from_string(std::string(row.nlopt).c_str()), 0) << row.nlopt;
    if (row.algorithm != Algorithm::Auglag) {  // NLopt's AUGLAG has no prefix: its local search decides
      EXPECT_EQ(row.nlopt.front(), row.global ? 'G' : 'L') << row.nlopt;
    }
    EXPECT_TRUE(!row.stochastic || row.global) << row.name;
    EXPECT_FALSE(row.description.empty()) << row.name;
  }
  EXPECT_EQ(info(Algorithm::Newuoa).nlopt, "LN_NEWUOA_BOUND");
  EXPECT_EQ(info(Algorithm::Mlsl).nlopt, "G_MLSL_LDS");
  for (Algorithm a : {Algorithm::Bobyqa, Algorithm::Newuoa, Algorithm::Praxis}) {
    EXPECT_EQ(min_dimension(a), 2) << to_string(a);
  }
  for (Algorithm a : {Algorithm::Crs2Lm, Algorithm::Isres, Algorithm::Esch, Algorithm::Mlsl}) {
    EXPECT_TRUE(is_stochastic(a)) << to_string(a);
  }
  EXPECT_FALSE(is_stochastic(Algorithm::DirectL));
  EXPECT_TRUE(is_global(Algorithm::DirectL));
  EXPECT_FALSE(is_global(Algorithm::Sbplx));
  for (const AlgorithmInfo& row : kAlgorithmTable) {
    const bool constrained = row.algorithm == Algorithm::Cobyla || row.algorithm == Algorithm::Isres ||
                             row.algorithm == Algorithm::Auglag;
    EXPECT_EQ(handles_constraints(row.algorithm), constrained) << row.name;
    EXPECT_EQ(runs_local(row.algorithm), row.algorithm == Algorithm::Mlsl || row.algorithm == Algorithm::Auglag)
        << row.name;
  }
}

TEST(OptimizerNames, EveryAlgorithmAndResultHasItsNloptName) {
  EXPECT_EQ(algorithm_from_name("NELDERMEAD"), Algorithm::NelderMead);
  EXPECT_EQ(algorithm_from_name("CRS2_LM"), Algorithm::Crs2Lm);
  EXPECT_FALSE(algorithm_from_name("bobyqa").has_value());
  EXPECT_EQ(to_string(optimizer_result_from_nlopt(-4)), "roundoff_limited");
  EXPECT_EQ(to_string(optimizer_result_from_nlopt(-5)), "forced_stop");
  EXPECT_EQ(to_string(optimizer_result_from_nlopt(5)), "maxeval_reached");
  EXPECT_EQ(to_string(optimizer_result_from_nlopt(4)), "xtol_reached");
  EXPECT_FALSE(is_success(OptimizerResult::RoundoffLimited));
}

// The grid study on 2 scenarios: the paper against the fit, training and validation.
StudySpec tiny_study() {
  StudySpec spec;
  spec.training = testing::tiny_sweep();
  spec.validation = testing::tiny_sweep();
  spec.validation->axes.targets = TargetList{core::Vec3(0.5, 0.5, 0.0)};
  spec.coefficients = {{Coefficient::A0, {}, {}, {}}, {Coefficient::A1, {}, {}, {}}};
  spec.optimizer = optimizer(Algorithm::Bobyqa, 6);
  return spec;
}

TEST(GridStudy, TheFitIsNoWorseThanThePapersCoefficientsOnTheTrainingGrid) {
  InMemoryEvaluationCache cache;
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.threads = 2;
  options.cache = &cache;
  options.store = &store;
  const StudyResult r = run_study(tiny_study(), options);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_EQ(r.evaluations, 6u);
  EXPECT_EQ(r.result, OptimizerResult::MaxevalReached);
  ASSERT_TRUE(r.paper_training && r.fitted_training && r.paper_validation && r.fitted_validation);
  EXPECT_FALSE(r.paper_training->failed);
  // The first evaluation is the paper's start, so the best cannot be worse.
  EXPECT_EQ(store.load()[0].objective, r.paper_training->value.value);
  EXPECT_LE(r.fitted_training->value.value, r.paper_training->value.value);
  EXPECT_EQ(r.fitted_training->value.value, r.best->objective);
  EXPECT_EQ(r.fitted_training->value.components.points, 2u);
  EXPECT_EQ(r.paper_validation->value.components.points, 1u);
  // The reports were served by the cache: the paper's start and the best were computed already.
  EXPECT_GE(cache.hits(), 4u);
  // The changes: the reports' own error statistics, paired scenario by scenario.
  ASSERT_EQ(r.training_changes.size(), 1u);  // one mass ratio: no groups
  const ChangeEstimate& change = r.training_changes[0];
  EXPECT_EQ(change.scenarios, 2u);
  EXPECT_EQ(change.paper, r.paper_training->value.components.error_m);
  EXPECT_EQ(change.fitted, r.fitted_training->value.components.error_m);
  EXPECT_EQ(change.difference, change.fitted - change.paper);
  EXPECT_LE(change.low, change.difference);
  EXPECT_GE(change.high, change.difference);
  ASSERT_EQ(r.validation_changes.size(), 1u);
  EXPECT_EQ(r.validation_changes[0].scenarios, 1u);
  EXPECT_EQ(r.paper_training->value.point_errors.size(), 2u);
}

TEST(GridStudy, CancellingInsideAnEvaluationRecordsNothingOfIt) {
  struct CancelOnSecondEvaluation final : SweepProgressSink {
    CancellationToken token;
    int points = 0;
    void on_progress(const SweepProgress&) override {
      if (++points == 3) token.cancel();  // the first point of the second evaluation
    }
  } progress;
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.threads = 1;
  options.store = &store;
  options.sweep_progress = &progress;
  options.cancel = &progress.token;
  const StudyResult r = run_study(tiny_study(), options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.result, OptimizerResult::ForcedStop);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(r.evaluations, 1u);
  ASSERT_TRUE(r.best.has_value());
}

TEST(GridStudy, BadStudySpecsNameTheField) {
  StudySpec fixed = tiny_study();
  fixed.training.axes.schedules = std::vector<core::UpdateSchedule>{core::FixedUpdates{}};
  EXPECT_EQ(field_of([&] { validate(fixed); }), "training");

  StudySpec conflict = tiny_study();
  conflict.training.axes.fields.push_back({"schedule.coefficients.a1", ValueList{30.0}});
  EXPECT_EQ(field_of([&] { validate(conflict); }), "training.axes.fields[0].path");

  StudySpec bad_axis = tiny_study();
  bad_axis.validation->axes.mass_ratios = ValueList{-3.0};
  EXPECT_EQ(field_of([&] { validate(bad_axis); }), "validation.axes.mass_ratios[0]");

  StudySpec bad_objective = tiny_study();
  bad_objective.objective.num_updates_weight_m = NAN;
  EXPECT_EQ(field_of([&] { validate(bad_objective); }), "objective.num_updates_weight_m");

  StudySpec ok = tiny_study();
  EXPECT_EQ(field_of([&] { validate(ok); }), "");
}

}  // namespace
}  // namespace floatarm::study
