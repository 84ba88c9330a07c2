// The same study under several optimisers (algorithm_comparison.hpp), on the
// tiny grid: one row per algorithm, each the study run with that algorithm
// alone (its own cache), and refusals.

#include "floatarm/study/algorithm_comparison.hpp"

#include <gtest/gtest.h>

#include "floatarm/core/spec_error.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

StudySpec tiny() {
  StudySpec spec;
  spec.training = testing::tiny_sweep();
  spec.coefficients = {{Coefficient::A0, 40.0, 70.0, {}}, {Coefficient::C1, {}, {}, {}}};
  spec.optimizer.stopping.max_evaluations = 6;
  return spec;
}

TEST(AlgorithmComparison, EachRowIsThatAlgorithmsOwnStudy) {
  const std::vector<Algorithm> algorithms = {Algorithm::Bobyqa, Algorithm::Cobyla, Algorithm::Sbplx};
  StudyOptions options;
  options.threads = 2;
  const std::vector<AlgorithmComparison> rows = compare_algorithms(tiny(), algorithms, options);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(std::string(to_string(algorithms[i])));
    EXPECT_EQ(rows[i].algorithm, algorithms[i]);
    StudySpec alone = tiny();
    alone.optimizer.algorithm = algorithms[i];
    const StudyResult r = run_study(alone, options);
    ASSERT_TRUE(r.best && rows[i].best_objective);
    EXPECT_EQ(*rows[i].best_objective, r.best->objective);
    EXPECT_EQ(rows[i].evaluations, r.evaluations);
    EXPECT_EQ(rows[i].fitted, r.fitted);
    EXPECT_EQ(rows[i].result, r.result);
    EXPECT_GT(rows[i].wall_time_s, 0.0);
    EXPECT_LE(rows[i].evaluations, 6u);
  }
}

TEST(AlgorithmComparison, AStudyAnAlgorithmCannotRunIsRefusedBeforeAnyRuns) {
  StudySpec constrained = tiny();
  constrained.optimizer.algorithm = Algorithm::Cobyla;
  constrained.constraints = {{Metric::MeanEnergy, ConstraintSense::AtMost, 1e6, ConstraintReference::Absolute}};
  try {
    compare_algorithms(constrained, {Algorithm::Cobyla, Algorithm::Bobyqa});
    ADD_FAILURE() << "BOBYQA takes no constraints";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "optimizer.algorithm");
  }
  StudySpec pareto = tiny();
  pareto.pareto = ParetoSpec{};
  pareto.pareto->objectives = {Metric::FirstErrorMean, Metric::MeanEnergy};
  EXPECT_THROW(compare_algorithms(pareto, {Algorithm::Sbplx}), core::SpecError);
}

}  // namespace
}  // namespace floatarm::study
