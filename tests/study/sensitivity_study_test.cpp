// Sensitivity studies (sensitivity_study.hpp) through run_study on a
// synthetic objective whose answer is known: over the unit-scaled inputs
// x1 = (a0 − 20)/45 and x2 = (c1 − 20)/70 (the default box),
//   first_error_mean_m = 2 x1 + x2        (additive: S = ST = 0.8, 0.2)
//   mean_energy_J      = x2               (a0 does not matter)
// and per mass ratio, R_M = 3 depends on a0 alone and R_M = 25 on c1 alone.

#include "floatarm/study/sensitivity_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/study.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::field_of;

class KnownSensitivities final : public Objective {
 public:
  ObjectiveValue evaluate(const CoefficientValues& values, const CancellationToken&) override {
    double a0 = 0.0, c1 = 0.0;
    for (const CoefficientValue& v : values) {
      if (v.name == Coefficient::A0) a0 = v.value;
      if (v.name == Coefficient::C1) c1 = v.value;
    }
    const double x1 = (a0 - 20.0) / 45.0, x2 = (c1 - 20.0) / 70.0;
    ObjectiveValue out;
    out.components.first_error_mean_m = 2.0 * x1 + x2;
    out.components.mean_energy_J = x2;
    out.value = out.components.first_error_mean_m;
    for (const auto& [mass_ratio, error] : {std::pair{3.0, x1}, std::pair{25.0, x2}}) {
      MassRatioMetrics g;
      g.mass_ratio = mass_ratio;
      g.points = 1;
      g.metrics.assign(kMetricTable.size(), 0.0);
      g.metrics[static_cast<std::size_t>(Metric::FirstErrorMean)] = error;
      out.components.by_mass_ratio.push_back(g);
    }
    return out;
  }
};

std::vector<CoefficientSpec> a0_c1() { return {{Coefficient::A0, {}, {}, {}}, {Coefficient::C1, {}, {}, {}}}; }

StudyResult run(const SensitivitySpec& spec, StudyOptions options = {}) {
  KnownSensitivities objective;
  StudyGoals goals;
  goals.sensitivity = spec;
  return run_study(a0_c1(), OptimizerSpec{}, objective, nullptr, options, goals);
}

const MetricSensitivity& find(const SensitivityResult& r, Metric metric, std::optional<double> mass_ratio) {
  for (const MetricSensitivity& m : r.indices) {
    if (m.metric == metric && m.mass_ratio == mass_ratio) return m;
  }
  throw std::logic_error("no such indices");
}

TEST(SensitivityStudy, MorrisFindsTheSlopesOverTheGridAndPerMassRatio) {
  SensitivitySpec spec;
  spec.metrics = {Metric::FirstErrorMean, Metric::MeanEnergy};
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  const StudyResult r = run(spec, options);
  ASSERT_TRUE(r.sensitivity.has_value());
  EXPECT_EQ(r.sensitivity->design_size, 10u * 3u);  // r (k + 1)
  EXPECT_EQ(store.size(), 30u);
  EXPECT_FALSE(r.best.has_value());  // nothing is optimised
  EXPECT_EQ(r.fitted, r.start);
  // Elementary effects per unit of the range: exactly the slopes, no spread.
  const MetricSensitivity& error = find(*r.sensitivity, Metric::FirstErrorMean, std::nullopt);
  ASSERT_TRUE(error.computed) << error.message;
  EXPECT_NEAR(error.morris.mu_star[0], 2.0, 1e-9);
  EXPECT_NEAR(error.morris.mu_star[1], 1.0, 1e-9);
  EXPECT_NEAR(error.morris.sigma[0], 0.0, 1e-9);
  const MetricSensitivity& energy = find(*r.sensitivity, Metric::MeanEnergy, std::nullopt);
  EXPECT_NEAR(energy.morris.mu_star[0], 0.0, 1e-12);  // a0 does not matter
  EXPECT_NEAR(energy.morris.mu_star[1], 1.0, 1e-9);
  // Per band: R_M = 3 on a0 alone, R_M = 25 on c1 alone.
  const MetricSensitivity& low = find(*r.sensitivity, Metric::FirstErrorMean, 3.0);
  const MetricSensitivity& high = find(*r.sensitivity, Metric::FirstErrorMean, 25.0);
  EXPECT_NEAR(low.morris.mu_star[0], 1.0, 1e-9);
  EXPECT_NEAR(low.morris.mu_star[1], 0.0, 1e-12);
  EXPECT_NEAR(high.morris.mu_star[0], 0.0, 1e-12);
  EXPECT_NEAR(high.morris.mu_star[1], 1.0, 1e-9);
}

TEST(SensitivityStudy, SobolFindsTheVarianceShares) {
  SensitivitySpec spec;
  spec.method = SensitivityMethod::Sobol;
  spec.samples = 1024;
  spec.metrics = {Metric::FirstErrorMean};
  const StudyResult r = run(spec);
  ASSERT_TRUE(r.sensitivity.has_value());
  EXPECT_EQ(r.sensitivity->design_size, 1024u * 4u);  // N (k + 2)
  const MetricSensitivity& error = find(*r.sensitivity, Metric::FirstErrorMean, std::nullopt);
  ASSERT_TRUE(error.computed) << error.message;
  // 2 x1 + x2 with uniform inputs: V = 4/12 + 1/12, S1 = 0.8, S2 = 0.2 (additive: ST = S).
  for (std::size_t i = 0; i < 2; ++i) {
    const double truth = i == 0 ? 0.8 : 0.2;
    // Within the sampling error the bootstrap states (conservative: quasi-random rows).
    EXPECT_NEAR(error.sobol.first_order[i].value, truth, 4 * error.sobol.first_order[i].standard_error) << i;
    EXPECT_NEAR(error.sobol.total[i].value, truth, 4 * error.sobol.total[i].standard_error) << i;
    EXPECT_LT(error.sobol.first_order[i].standard_error, 0.15) << i;
    EXPECT_NEAR(error.sobol.first_order[i].value, truth, 0.03) << i;  // actual errors 0.010, 0.001
    EXPECT_LE(error.sobol.first_order[i].low, truth) << i;
    EXPECT_GE(error.sobol.first_order[i].high, truth) << i;
  }
  EXPECT_NEAR(error.sobol.variance, 5.0 / 12.0, 0.01);
  // R_M = 25 depends on c1 alone.
  const MetricSensitivity& high = find(*r.sensitivity, Metric::FirstErrorMean, 25.0);
  EXPECT_NEAR(high.sobol.total[0].value, 0.0, 1e-9);
  EXPECT_NEAR(high.sobol.first_order[1].value, 1.0, 4 * high.sobol.first_order[1].standard_error + 1e-9);
}

// Stopped after 7 design points and run again on the same store, the study
// replays them and ends with the indices of an uninterrupted run.
TEST(SensitivityStudy, AResumedDesignGivesTheSameIndices) {
  SensitivitySpec spec;
  spec.metrics = {Metric::FirstErrorMean};
  const StudyResult whole = run(spec);

  testing::StopAfter stop(7);
  InMemoryEvaluationStore store;
  StudyOptions options;
  options.store = &store;
  options.observer = &stop;
  options.cancel = &stop.token;
  const StudyResult first = run(spec, options);
  EXPECT_TRUE(first.cancelled);
  EXPECT_EQ(store.size(), 7u);
  EXPECT_FALSE(find(*first.sensitivity, Metric::FirstErrorMean, std::nullopt).computed);
  options.observer = nullptr;
  options.cancel = nullptr;
  const StudyResult resumed = run(spec, options);
  EXPECT_EQ(resumed.replayed, 7u);
  const MetricSensitivity& a = find(*resumed.sensitivity, Metric::FirstErrorMean, std::nullopt);
  const MetricSensitivity& b = find(*whole.sensitivity, Metric::FirstErrorMean, std::nullopt);
  EXPECT_EQ(a.morris.mu, b.morris.mu);
  EXPECT_EQ(a.morris.sigma, b.morris.sigma);
}

TEST(SensitivityStudy, BadDesignsAreRefusedNamingTheField) {
  SensitivitySpec odd;
  odd.levels = 3;
  EXPECT_EQ(field_of([&] { validate(odd, 9); }), "sensitivity.levels");
  SensitivitySpec one;
  one.trajectories = 1;
  EXPECT_EQ(field_of([&] { validate(one, 9); }), "sensitivity.trajectories");
  SensitivitySpec none;
  none.metrics.clear();
  EXPECT_EQ(field_of([&] { validate(none, 9); }), "sensitivity.metrics");
  SensitivitySpec big;
  big.method = SensitivityMethod::Sobol;
  big.samples = 2000;  // 2000 × 11 = 22 000 grids
  try {
    validate(big, 9);
    ADD_FAILURE() << "a 22 000-grid design is over the limit";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "sensitivity.samples");
    EXPECT_EQ(e.kind(), core::SpecError::Kind::OverLimit);
    EXPECT_NE(std::string(e.what()).find("22000 grid evaluations"), std::string::npos) << e.what();
  }
  EXPECT_EQ(design_size(big, 9), 22000u);
  // Not with a Pareto scan or constraints.
  KnownSensitivities objective;
  StudyGoals both;
  both.sensitivity = SensitivitySpec{};
  both.pareto = ParetoSpec{};
  both.pareto->objectives = {Metric::FirstErrorMean, Metric::MeanEnergy};
  EXPECT_EQ(field_of([&] { run_study(a0_c1(), OptimizerSpec{}, objective, nullptr, {}, both); }), "sensitivity");
  StudyGoals constrained;
  constrained.sensitivity = SensitivitySpec{};
  constrained.constraints = {{Metric::MeanEnergy, ConstraintSense::AtMost, 1.0, ConstraintReference::Absolute}};
  OptimizerSpec cobyla;
  cobyla.algorithm = Algorithm::Cobyla;
  EXPECT_EQ(field_of([&] { run_study(a0_c1(), cobyla, objective, nullptr, {}, constrained); }), "constraints");
}

}  // namespace
}  // namespace floatarm::study
