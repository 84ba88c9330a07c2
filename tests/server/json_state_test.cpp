// States and the `dynamics` input document: defaults, sizes, the spatial
// quaternion, and paths prefixed by where the value sits in the document.

#include "floatarm/server/codec/json_state.hpp"

#include <gtest/gtest.h>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/server/codec/json_dynamics.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

using core::SpecError;
using core::VecX;

LoadedModel paper() { return load_model(parse_json(R"({"paper": {}})")); }

LoadedModel spatial() {
  return load_model(parse_json(R"({"base": {"type": "spatial"}, "links": [{}, {}, {}]})"));
}

SpecError dynamics_error(std::string_view text) {
  try {
    dynamics_input_from_json(parse_json(text));
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return SpecError("", "");
}

TEST(JsonState, Defaults) {
  const LoadedModel model = paper();
  const State state = state_from_json(Json::object(), model);
  EXPECT_EQ(state.q, core::paper_initial_configuration(model.model));
  EXPECT_EQ(state.v, VecX::Zero(5));
  EXPECT_EQ(state.joint_torque, VecX::Zero(2));
}

TEST(JsonState, RoundTrips) {
  const LoadedModel model = paper();
  State state{VecX::LinSpaced(5, -1, 1), VecX::LinSpaced(5, 0.1, 0.5), VecX::Constant(2, 3.0)};
  const State back = state_from_json(parse_json(format_json(state_to_json(state))), model);
  EXPECT_EQ(back.q, state.q);
  EXPECT_EQ(back.v, state.v);
  EXPECT_EQ(back.joint_torque, state.joint_torque);
}

TEST(JsonState, SpatialQuaternionIsNormalised) {
  const LoadedModel model = spatial();
  EXPECT_EQ(model.model.nq(), 10);
  const State state = state_from_json(
      parse_json(
          R"({"q": [0, 0, 0, 2, 0, 0, 0, 0.1, 0.2, 0.3], "v": [1, 2, 3, 4, 5, 6, 7, 8, 9]})"),
      model);
  EXPECT_EQ(state.q.segment<4>(3), Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_EQ(state.v.size(), 9);
  EXPECT_EQ(state_from_json(Json::object(), model).q, model.model.neutral_configuration());
}

TEST(JsonState, ZeroQuaternionIsRefused) {
  try {
    state_from_json(parse_json(R"({"q": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]})"), spatial());
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_EQ(e.field(), "q");
    EXPECT_NE(e.message().find("quaternion"), std::string::npos);
  }
}

TEST(JsonDynamicsInput, Decodes) {
  const DynamicsInput input = dynamics_input_from_json(parse_json(
      R"({"model": {"paper": {"mass_ratio": 10}}, "states": [{}, {"joint_torque": [1, -1]}]})"));
  EXPECT_DOUBLE_EQ(input.model.model.mass_ratio(), 10.0);
  ASSERT_EQ(input.states.size(), 2u);
  EXPECT_EQ(input.states[1].joint_torque, (VecX(2) << 1, -1).finished());
}

struct BadDocument {
  const char* name;
  const char* json;
  const char* field;
  const char* message;
};

class JsonDynamicsRejects : public ::testing::TestWithParam<BadDocument> {};

TEST_P(JsonDynamicsRejects, NamingTheField) {
  const SpecError e = dynamics_error(GetParam().json);
  EXPECT_EQ(e.field(), GetParam().field) << e.what();
  EXPECT_NE(e.message().find(GetParam().message), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, JsonDynamicsRejects,
    ::testing::Values(
        BadDocument{"ModelMass",
                    R"({"model": {"links": [{}, {"body": {"mass_kg": -1}}]}, "states": [{}]})",
                    "model.links[1].body.mass_kg", "must be > 0"},
        BadDocument{"ModelTypo", R"({"model": {"links": [{"lenght_m": 1}]}, "states": [{}]})",
                    "model.links[0].lenght_m", "unknown field"},
        BadDocument{"ShortQ", R"({"model": {"paper": {}}, "states": [{}, {"q": [0, 0, 0, 0]}]})",
                    "states[1].q", "expected 5 values"},
        BadDocument{"LongV", R"({"model": {"paper": {}}, "states": [{"v": [0, 0, 0, 0, 0, 0]}]})",
                    "states[0].v", "expected 5 values"},
        BadDocument{"TorqueSize", R"({"model": {"paper": {}}, "states": [{"joint_torque": [1]}]})",
                    "states[0].joint_torque", "expected 2 values (one per joint), got 1"},
        BadDocument{"StateElement",
                    R"({"model": {"paper": {}}, "states": [{"v": [0, 0, "NaN", 0, 0]}]})",
                    "states[0].v[2]", "NaN"},
        BadDocument{"UnknownStateField", R"({"model": {"paper": {}}, "states": [{"qd": []}]})",
                    "states[0].qd", "unknown field"},
        BadDocument{"UnknownTop", R"({"model": {"paper": {}}, "states": [{}], "extra": 1})",
                    "extra", "unknown field"},
        BadDocument{"NoModel", R"({"states": [{}]})", "model", "is required"},
        BadDocument{"NoStates", R"({"model": {"paper": {}}})", "states", "is required"},
        BadDocument{"EmptyStates", R"({"model": {"paper": {}}, "states": []})", "states",
                    "at least one"},
        BadDocument{"StateNotObject", R"({"model": {"paper": {}}, "states": [[]]})", "states[0]",
                    "must be an object"},
        BadDocument{"ModelNotObject", R"({"model": 3, "states": [{}]})", "model",
                    "must be an object"},
        BadDocument{"DocumentNotObject", R"([])", "", "must be an object"}),
    [](const ::testing::TestParamInfo<BadDocument>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace floatarm::server::codec
