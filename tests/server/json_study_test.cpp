// The study codec: round trips, bad specs with their exact field paths, the
// examples, and a tiny end-to-end study through the codec.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

std::string error_field(const std::string& text) {
  try {
    study_document_from_json(parse_json(text));
  } catch (const core::SpecError& e) {
    return e.field();
  }
  return "<no error>";
}

Json read_example(const std::string& name) {
  std::ifstream in(std::string(FLOATARM_EXAMPLES_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return parse_json(text.str());
}

constexpr const char* kTiny = R"({
  "training": {"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}}, "axes": {"targets": [[1, 1], [-1, 2]]}},
  "validation": {"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}}, "axes": {"targets": [[0.5, 1.5]]}},
  "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
  "optimizer": {"algorithm": "BOBYQA", "maxeval": 3},
  "threads": 2})";

TEST(JsonStudy, DefaultsFromTheStructs) {
  const StudyDocument d = study_document_from_json(parse_json(R"({"training": {}})"));
  const study::OptimizerSpec defaults;
  EXPECT_EQ(d.study.optimizer.algorithm, defaults.algorithm);
  EXPECT_EQ(d.study.optimizer.stopping.max_evaluations, defaults.stopping.max_evaluations);
  EXPECT_EQ(d.study.optimizer.local_stopping.xtol_rel, defaults.local_stopping.xtol_rel);
  EXPECT_TRUE(d.study.coefficients.empty());
  EXPECT_FALSE(d.study.validation.has_value());
}

TEST(JsonStudy, RoundTripOfARepresentativeSpec) {
  const StudyDocument d = study_document_from_json(parse_json(R"({
    "training": {"axes": {"mass_ratios": [3, 25]}},
    "validation": {"axes": {"mass_ratios": [4], "targets": [[0.5, 0.5]]}},
    "coefficients": [{"name": "a0", "lower": 40, "upper": 70, "start": 55}, {"name": "k0"}],
    "objective": {"error": "final", "statistic": "p90", "servos_weight_m": 0.01},
    "optimizer": {"algorithm": "MLSL", "local_algorithm": "COBYLA", "maxeval": 50, "maxtime_s": 60,
                  "ftol_rel": 1e-6, "xtol_rel": 1e-3, "seed": 7, "population": 4,
                  "local_stopping": {"maxeval": 10}, "polish": "SBPLX"},
    "threads": 1})"));
  EXPECT_EQ(d.study.optimizer.algorithm, study::Algorithm::Mlsl);
  EXPECT_EQ(d.study.optimizer.local_algorithm, study::Algorithm::Cobyla);
  EXPECT_EQ(d.study.optimizer.local_stopping.max_evaluations, 10);
  EXPECT_EQ(d.study.optimizer.seed, 7u);
  ASSERT_EQ(d.study.coefficients.size(), 2u);
  EXPECT_EQ(d.study.coefficients[1].name, study::Coefficient::K0);
  EXPECT_FALSE(d.study.coefficients[1].lower.has_value());
  EXPECT_EQ(d.study.objective.statistic, study::Statistic::P90);
  const Json encoded = study_document_to_json(d);
  EXPECT_EQ(format_json(study_document_to_json(study_document_from_json(encoded))), format_json(encoded));
}

TEST(JsonStudy, BadSpecsNameTheirField) {
  EXPECT_EQ(error_field(R"({})"), "training");
  EXPECT_EQ(error_field(R"({"training": {}, "bogus": 1})"), "bogus");
  EXPECT_EQ(error_field(R"({"training": {"axes": {"bogus": []}}})"), "training.axes.bogus");
  EXPECT_EQ(error_field(R"({"training": {}, "validation": {"axes": {"mass_ratios": {"from": 1, "to": 2, "step": 0}}}})"),
            "validation.axes.mass_ratios.step");
  EXPECT_EQ(error_field(R"({"training": {"axes": {"mass_ratios": {"from": 1, "to": 1e9, "step": 1}}}})"),
            "training.axes");
  EXPECT_EQ(error_field(R"({"training": {"axes": {"fields": [{"path": "nope", "values": [1]}]}}})"),
            "training.axes.fields[0].path");
  EXPECT_EQ(error_field(R"({"training": {}, "optimizer": {"algorithm": "SIMPLEX"}})"), "optimizer.algorithm");
  EXPECT_EQ(error_field(R"({"training": {}, "optimizer": {"local_algorithm": 3}})"), "optimizer.local_algorithm");
  EXPECT_EQ(error_field(R"({"training": {}, "optimizer": {"maxeval": "200"}})"), "optimizer.maxeval");
  EXPECT_EQ(error_field(R"({"training": {}, "optimizer": {"polish_stopping": {"bogus": 1}}})"),
            "optimizer.polish_stopping.bogus");
  EXPECT_EQ(error_field(R"({"training": {}, "objective": {"statistic": "median"}})"), "objective.statistic");
  EXPECT_EQ(error_field(R"({"training": {}, "objective": {"servos_weight_m": -1}})"), "objective.servos_weight_m");
  EXPECT_EQ(error_field(R"({"training": {}, "coefficients": {"zz": {}}})"), "coefficients.zz");
  EXPECT_EQ(error_field(R"({"training": {}, "coefficients": {"a0": {"lower": "1"}}})"), "coefficients.a0.lower");
  EXPECT_EQ(error_field(R"({"training": {}, "coefficients": {"a0": {"bogus": 1}}})"), "coefficients.a0.bogus");
  EXPECT_EQ(error_field(R"({"training": {}, "coefficients": [{"lower": 1}]})"), "coefficients[0].name");
  EXPECT_EQ(error_field(R"({"training": {}, "coefficients": 3})"), "coefficients");
}

std::string error_message(const std::string& text);

TEST(JsonStudy, ConstraintsRoundTripAndNameTheirField) {
  const StudyDocument d = study_document_from_json(parse_json(R"({
    "training": {},
    "optimizer": {"algorithm": "AUGLAG", "local_algorithm": "SBPLX"},
    "constraints": [{"metric": "min_c_f_percent", "at_least": 1},
                    {"metric": "mean_energy_J", "at_most": 2, "reference": "paper"}]})"));
  ASSERT_EQ(d.study.constraints.size(), 2u);
  EXPECT_EQ(d.study.constraints[0].metric, study::Metric::MinCf);
  EXPECT_EQ(d.study.constraints[0].sense, study::ConstraintSense::AtLeast);
  EXPECT_EQ(d.study.constraints[0].limit, 1.0);
  EXPECT_EQ(d.study.constraints[0].reference, study::ConstraintReference::Absolute);
  EXPECT_EQ(d.study.constraints[1].sense, study::ConstraintSense::AtMost);
  EXPECT_EQ(d.study.constraints[1].reference, study::ConstraintReference::Paper);
  const Json encoded = study_document_to_json(d);
  EXPECT_EQ(format_json(study_document_to_json(study_document_from_json(encoded))), format_json(encoded));

  const std::string cobyla = R"("training": {}, "optimizer": {"algorithm": "COBYLA"}, )";
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": {}})"), "constraints");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"at_most": 1}]})"), "constraints[0].metric");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "speed", "at_most": 1}]})"),
            "constraints[0].metric");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "mean_energy_J"}]})"), "constraints[0]");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "mean_energy_J", "at_most": 1, "at_least": 0}]})"),
            "constraints[0]");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "mean_energy_J", "at_most": "1"}]})"),
            "constraints[0].at_most");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "mean_energy_J", "at_most": 1, "reference": "x"}]})"),
            "constraints[0].reference");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "mean_energy_J", "at_most": 0, "reference": "paper"}]})"),
            "constraints[0].limit");
  EXPECT_EQ(error_field("{" + cobyla + R"("constraints": [{"metric": "mean_energy_J", "at_most": 1, "bogus": 1}]})"),
            "constraints[0].bogus");
  EXPECT_EQ(error_field(R"({"training": {}, "constraints": [{"metric": "mean_energy_J", "at_most": 1}]})"),
            "optimizer.algorithm");  // BOBYQA, the default, takes no constraints
  std::string many = "{" + cobyla + R"("constraints": [)";
  for (int i = 0; i < 17; ++i) many += std::string(i ? "," : "") + R"({"metric": "mean_servos", "at_most": 1})";
  EXPECT_EQ(error_field(many + "]}"), "constraints");
  EXPECT_EQ(error_message(R"({"training": {}, "optimizer": {"algorithm": "SBPLX"},
                              "constraints": [{"metric": "mean_servos", "at_most": 1}]})"),
            "SBPLX does not handle constraints; choose COBYLA, ISRES or AUGLAG");
}

TEST(JsonStudy, AParetoScanRoundTripsAndNamesItsField) {
  const StudyDocument d = study_document_from_json(parse_json(R"({
    "training": {},
    "pareto": {"objectives": ["first_error_mean_m", "mean_energy_J"], "method": "weighted_sum",
               "divisions": 4, "augmentation": 0.01, "reference": [0.5, 30000]}})"));
  ASSERT_TRUE(d.study.pareto.has_value());
  EXPECT_EQ(d.study.pareto->objectives, (std::vector<study::Metric>{study::Metric::FirstErrorMean,
                                                                    study::Metric::MeanEnergy}));
  EXPECT_EQ(d.study.pareto->method, study::Scalarisation::WeightedSum);
  EXPECT_EQ(d.study.pareto->divisions, 4);
  EXPECT_EQ(d.study.pareto->reference, (std::vector<double>{0.5, 30000.0}));
  const Json encoded = study_document_to_json(d);
  EXPECT_EQ(format_json(study_document_to_json(study_document_from_json(encoded))), format_json(encoded));
  EXPECT_EQ(study::max_evaluations(d.study), 200u * 5u);  // maxeval per weight

  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {}})"), "pareto.objectives");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_energy_J"]}})"), "pareto.objectives");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_energy_J", "x"]}})"),
            "pareto.objectives[1]");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_energy_J", "mean_energy_J"]}})"),
            "pareto.objectives[1]");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_servos", "mean_energy_J"], "method": "x"}})"),
            "pareto.method");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_servos", "mean_energy_J"], "divisions": 1.5}})"),
            "pareto.divisions");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_servos", "mean_energy_J"], "divisions": 500}})"),
            "pareto.divisions");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_servos", "mean_energy_J"], "reference": [1]}})"),
            "pareto.reference");
  EXPECT_EQ(error_field(R"({"training": {}, "pareto": {"objectives": ["mean_servos", "mean_energy_J"], "bogus": 1}})"),
            "pareto.bogus");
  // The server's budget counts every weight's run.
  const StudyDocument big = study_document_from_json(parse_json(R"({
    "training": {"axes": {"mass_ratios": [3, 25]}},
    "optimizer": {"maxeval": 100},
    "pareto": {"objectives": ["first_error_mean_m", "mean_energy_J"]}})"));
  const std::uint64_t points = study::point_count(big.study.training);
  EXPECT_NO_THROW(check_evaluation_budget(big.study, 100 * 11 * points));
  try {
    check_evaluation_budget(big.study, 100 * 11 * points - 1);
    ADD_FAILURE() << "100 evaluations x 11 weights of the grid are over the limit";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "optimizer.maxeval");
    EXPECT_NE(std::string(e.what()).find("11 weights"), std::string::npos) << e.what();
  }
}

TEST(JsonStudy, ASensitivityStudyRoundTripsNamesItsFieldAndIsBudgeted) {
  const StudyDocument d = study_document_from_json(parse_json(R"({
    "training": {}, "coefficients": {"a0": {}, "k0": {}},
    "sensitivity": {"method": "sobol", "samples": 32, "bootstrap": 50, "seed": 4,
                    "metrics": ["first_error_max_m"]}})"));
  ASSERT_TRUE(d.study.sensitivity.has_value());
  EXPECT_EQ(d.study.sensitivity->method, study::SensitivityMethod::Sobol);
  EXPECT_EQ(d.study.sensitivity->samples, 32u);
  EXPECT_EQ(d.study.sensitivity->metrics, std::vector<study::Metric>{study::Metric::FirstErrorMax});
  EXPECT_EQ(study::max_evaluations(d.study), 32u * 4u);  // N (k + 2)
  const Json encoded = study_document_to_json(d);
  EXPECT_EQ(format_json(study_document_to_json(study_document_from_json(encoded))), format_json(encoded));

  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"method": "fast"}})"), "sensitivity.method");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"samples": 10}})"), "sensitivity.samples");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"method": "sobol", "levels": 4}})"), "sensitivity.levels");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"levels": 5}})"), "sensitivity.levels");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"trajectories": -1}})"), "sensitivity.trajectories");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"metrics": ["x"]}})"), "sensitivity.metrics[0]");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"metrics": []}})"), "sensitivity.metrics");
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {"method": "sobol", "samples": 5000}})"),
            "sensitivity.samples");  // 5000 × 11 grids
  EXPECT_EQ(error_field(R"({"training": {}, "sensitivity": {},
                            "pareto": {"objectives": ["mean_servos", "mean_energy_J"]}})"),
            "sensitivity");
  // The server's budget counts the design's grids, naming the field that sizes it.
  const std::uint64_t points = study::point_count(d.study.training);
  EXPECT_NO_THROW(check_evaluation_budget(d.study, 128 * points));
  try {
    check_evaluation_budget(d.study, 128 * points - 1);
    ADD_FAILURE() << "128 grids are over the limit";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "sensitivity.samples");
    EXPECT_EQ(e.kind(), core::SpecError::Kind::OverLimit);
  }
}

std::string error_message(const std::string& text) {
  try {
    study_document_from_json(parse_json(text));
  } catch (const core::SpecError& e) {
    return e.message();
  }
  return "<no error>";
}

// The choices an error lists are the tables' (study/coefficients.hpp,
// study/optimizer_spec.hpp), in their order.
TEST(JsonStudy, AnUnknownNameListsTheChoices) {
  EXPECT_EQ(error_message(R"({"training": {}, "optimizer": {"algorithm": "SIMPLEX"}})"),
            R"(must be one of "BOBYQA", "COBYLA", "SBPLX", "NEWUOA", "NELDERMEAD", "PRAXIS", )"
            R"("DIRECT_L", "CRS2_LM", "ISRES", "ESCH", "MLSL", "AUGLAG" (got "SIMPLEX"))");
  EXPECT_EQ(error_message(R"({"training": {}, "coefficients": {"zz": {}}})"),
            R"(must be one of "a0", "a1", "a2", "k0", "k1", "c0", "c1", "divisor", "t_last" )"
            R"((got "zz"))");
}

TEST(JsonStudy, ExamplesDecode) {
  for (const char* name : {"studies/default-study.json", "studies/tiny-study.json", "studies/retune.json"}) {
    SCOPED_TRACE(name);
    const StudyDocument d = study_document_from_json(read_example(name));
    EXPECT_FALSE(d.study.coefficients.empty());
  }
  const StudyDocument d = study_document_from_json(read_example("studies/default-study.json"));
  EXPECT_EQ(study::point_count(d.study.training), 6u * 25);
  EXPECT_EQ(study::point_count(*d.study.validation), 3u * 16);
  EXPECT_EQ(d.study.optimizer.stopping.max_evaluations, 200);
  for (const char* name : {"sweeps/table-2-rm3.json", "sweeps/table-1-rm25.json"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(study::point_count(sweep_document_from_json(read_example(name)).sweep), 25u);
  }
}

TEST(JsonStudy, TinyEndToEndStudy) {
  const StudyDocument d = study_document_from_json(parse_json(kTiny));
  study::StudyOptions options;
  options.threads = d.threads;
  const study::StudyResult result = study::run_study(d.study, options);
  EXPECT_GT(result.evaluations, 0u);
  ASSERT_TRUE(result.best.has_value());
  ASSERT_TRUE(result.fitted_validation.has_value());
  const Json out = study_result_to_json(result);
  EXPECT_EQ(out["coefficients"].size(), 2u);
  EXPECT_EQ(out["coefficients"][0]["name"], "a0");
  EXPECT_TRUE(out["validation"]["fitted"].is_object());
  EXPECT_FALSE(format_json(out).empty());
}

}  // namespace
}  // namespace floatarm::server::codec
