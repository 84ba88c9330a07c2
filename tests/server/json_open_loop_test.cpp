// The open-loop and integrator codecs: defaults, round trips, and the core's
// validation reached through the document's paths.

#include "floatarm/server/codec/json_open_loop.hpp"

#include <gtest/gtest.h>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/server/codec/json_integrator.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

using core::IntegratorKind;
using core::SpecError;
using core::VecX;

SpecError input_error(std::string_view text) {
  try {
    open_loop_input_from_json(parse_json(text));
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return SpecError("", "");
}

TEST(JsonOpenLoop, DefaultsForThePaperShorthand) {
  const OpenLoopInput input = open_loop_input_from_json(parse_json(R"({"model": {"paper": {}}})"));
  EXPECT_EQ(input.spec.q0, core::paper_initial_configuration(input.model.model));
  EXPECT_EQ(input.spec.v0, VecX::Zero(5));
  EXPECT_EQ(input.spec.duration_s, kDefaultDuration_s);
  const core::OpenLoopSpec core_defaults;
  EXPECT_EQ(input.spec.control_period_s, core_defaults.control_period_s);
  EXPECT_EQ(input.spec.sample_every, core_defaults.sample_every);
  EXPECT_EQ(input.spec.integrator.kind, IntegratorKind::RungeKutta4);
  EXPECT_TRUE(input.spec.torque_profile.empty());
}

TEST(JsonOpenLoop, FullModelStartsNeutral) {
  const OpenLoopInput input = open_loop_input_from_json(parse_json(R"({"model": {}})"));
  EXPECT_EQ(input.spec.q0, input.model.model.neutral_configuration());
}

TEST(JsonOpenLoop, RoundTrips) {
  const LoadedModel model = load_model(parse_json(R"({"paper": {"mass_ratio": 5}})"));
  core::OpenLoopSpec spec;
  spec.q0 = VecX::LinSpaced(5, -0.5, 0.5);
  spec.v0 = VecX::LinSpaced(5, 0.01, 0.05);
  spec.torque_profile = {{0.0, VecX::Constant(2, 10.0)},
                         {0.75, (VecX(2) << -3.5, 1e-3).finished()}};
  spec.duration_s = 2.5;
  spec.control_period_s = 0.02;
  spec.sample_every = 5;
  spec.integrator = {IntegratorKind::DormandPrince5, 3, 1e-9, 1e-8};
  const core::OpenLoopSpec back =
      open_loop_spec_from_json(parse_json(format_json(open_loop_spec_to_json(spec))), model);
  EXPECT_EQ(back.q0, spec.q0);
  EXPECT_EQ(back.v0, spec.v0);
  ASSERT_EQ(back.torque_profile.size(), 2u);
  EXPECT_EQ(back.torque_profile[1].time_s, 0.75);
  EXPECT_EQ(back.torque_profile[1].torque, spec.torque_profile[1].torque);
  EXPECT_EQ(back.duration_s, spec.duration_s);
  EXPECT_EQ(back.control_period_s, spec.control_period_s);
  EXPECT_EQ(back.sample_every, spec.sample_every);
  EXPECT_EQ(back.integrator.kind, spec.integrator.kind);
  EXPECT_EQ(back.integrator.substeps, 3);
  EXPECT_EQ(back.integrator.absolute_tolerance, 1e-9);
  EXPECT_EQ(back.integrator.relative_tolerance, 1e-8);
}

TEST(JsonIntegrator, DecodesAndValidates) {
  const core::IntegratorOptions options = integrator_options_from_json(
      parse_json(R"({"method": "dopri5", "relative_tolerance": 1e-6})"));
  EXPECT_EQ(options.kind, IntegratorKind::DormandPrince5);
  EXPECT_EQ(options.relative_tolerance, 1e-6);
  EXPECT_EQ(options.absolute_tolerance, core::IntegratorOptions{}.absolute_tolerance);
  EXPECT_EQ(integrator_options_to_json(options)["method"], "dopri5");
  try {
    integrator_options_from_json(parse_json(R"({"substeps": 0})"));
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "substeps");
  }
}

struct BadInput {
  const char* name;
  const char* json;
  const char* field;
  const char* message;
};

class JsonOpenLoopRejects : public ::testing::TestWithParam<BadInput> {};

TEST_P(JsonOpenLoopRejects, NamingTheField) {
  const SpecError e = input_error(GetParam().json);
  EXPECT_EQ(e.field(), GetParam().field) << e.what();
  EXPECT_NE(e.message().find(GetParam().message), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, JsonOpenLoopRejects,
    ::testing::Values(
        BadInput{"NoModel", R"({"duration_s": 1})", "model", "is required"},
        BadInput{"ModelField", R"({"model": {"base": {"body": {"mass_kg": 0}}}})",
                 "model.base.body.mass_kg", "must be > 0"},
        BadInput{"Q0Size", R"({"model": {"paper": {}}, "q0": [0, 0]})", "q0", "expected 5"},
        BadInput{"V0Size", R"({"model": {"paper": {}}, "v0": [0]})", "v0", "expected 5"},
        BadInput{"Duration", R"({"model": {"paper": {}}, "duration_s": 0})", "duration_s", "> 0"},
        BadInput{"DurationString", R"({"model": {"paper": {}}, "duration_s": "30"})", "duration_s",
                 "must be a number, not a string"},
        BadInput{"Period", R"({"model": {"paper": {}}, "control_period_s": -0.01})",
                 "control_period_s", "> 0"},
        BadInput{"SampleEveryFloat", R"({"model": {"paper": {}}, "sample_every": 1.5})",
                 "sample_every", "integer"},
        BadInput{"SampleEveryZero", R"({"model": {"paper": {}}, "sample_every": 0})",
                 "sample_every", ">= 1"},
        BadInput{"KnotTorqueSize",
                 R"({"model": {"paper": {}}, "torque_profile": [{"time_s": 0, "torque": [1]}]})",
                 "torque_profile[0].torque", "expected 2"},
        BadInput{"KnotOrder",
                 R"({"model": {"paper": {}}, "torque_profile": [{"time_s": 1}, {"time_s": 0.5}]})",
                 "torque_profile[1].time_s", "increasing"},
        BadInput{"KnotUnknown", R"({"model": {"paper": {}}, "torque_profile": [{"t": 1}]})",
                 "torque_profile[0].t", "unknown field"},
        BadInput{"ProfileNotArray", R"({"model": {"paper": {}}, "torque_profile": {}})",
                 "torque_profile", "must be an array"},
        BadInput{"Method", R"({"model": {"paper": {}}, "integrator": {"method": "euler"}})",
                 "integrator.method", R"("rk4", "dopri5")"},
        BadInput{"Substeps", R"({"model": {"paper": {}}, "integrator": {"substeps": 0}})",
                 "integrator.substeps", ">= 1"},
        BadInput{"Tolerance",
                 R"({"model": {"paper": {}}, "integrator": {"absolute_tolerance": -1}})",
                 "integrator.absolute_tolerance", "> 0"},
        BadInput{"IntegratorUnknown", R"({"model": {"paper": {}}, "integrator": {"steps": 2}})",
                 "integrator.steps", "unknown field"},
        BadInput{"UnknownTop", R"({"model": {"paper": {}}, "duraton_s": 3})", "duraton_s",
                 "unknown field"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace floatarm::server::codec
