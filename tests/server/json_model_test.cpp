// The model codec: defaults are the paper's set-up, every spec round-trips,
// and every bad input is refused with the path of the offending field.

#include "floatarm/server/codec/json_model.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "random_models.hpp"
#include "spec_compare.hpp"

namespace floatarm::server::codec {
namespace {

using core::BaseType;
using core::JointType;
using core::Mat3;
using core::ModelSpec;
using core::SpecError;
using core::Vec3;
using server::testing::expect_spec_eq;

ModelSpec decode(std::string_view text) { return model_spec_from_json(parse_json(text)); }

// The error load_model (decoding + core validation) gives for `text`.
SpecError load_error(std::string_view text) {
  try {
    load_model(parse_json(text));
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return SpecError("", "");
}

TEST(JsonModel, EmptyObjectIsThePaperSystem) {
  expect_spec_eq(decode("{}"), core::paper_model_spec(core::kPaperMassRatio), 0.0);
}

TEST(JsonModel, PaperShorthand) {
  expect_spec_eq(decode(R"({"paper": {"mass_ratio": 25}})"), core::paper_model_spec(25.0), 0.0);
  expect_spec_eq(decode(R"({"paper": {}})"), core::paper_model_spec(3.0), 0.0);
}

TEST(JsonModel, PaperShorthandStartsFromThePaperConfiguration) {
  const LoadedModel paper = load_model(parse_json(R"({"paper": {}})"));
  EXPECT_EQ(paper.default_configuration, core::paper_initial_configuration(paper.model));
  // The same system written out in full starts from the neutral configuration.
  const LoadedModel full = load_model(model_spec_to_json(core::paper_model_spec()));
  EXPECT_EQ(full.default_configuration, full.model.neutral_configuration());
}

TEST(JsonModel, RoundTripsThePaperSystem) {
  for (double mass_ratio : {3.0, 25.0, 100.0}) {
    const ModelSpec spec = core::paper_model_spec(mass_ratio);
    expect_spec_eq(model_spec_from_json(model_spec_to_json(spec)), spec, 0.0);
  }
}

TEST(JsonModel, RoundTripsRandomModelsThroughText) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int links = 1 + trial % 6;
    const ModelSpec spec = trial % 2 == 0 ? floatarm::testing::random_planar_spec(rng, links, 4.0)
                                          : floatarm::testing::random_spatial_spec(rng, links, 4.0);
    const ModelSpec back = model_spec_from_json(parse_json(format_json(model_spec_to_json(spec))));
    expect_spec_eq(back, spec, 1e-14);
    EXPECT_NO_THROW(core::RobotModel{back});
  }
}

TEST(JsonModel, RoundTripsLimitsAndPrismaticJoints) {
  ModelSpec spec = core::paper_model_spec();
  spec.links[0].limits = {-std::numbers::pi, std::numbers::pi, 2.0, 500.0};
  spec.links[1].limits.torque_max = 30.0;  // the other bounds stay infinite
  spec.links[1].joint = JointType::Prismatic;
  spec.links[1].axis = Vec3(1, 0, 0);
  const Json json = model_spec_to_json(spec);
  EXPECT_TRUE(json["links"][1]["limits"]["position_min"].is_null());
  expect_spec_eq(model_spec_from_json(json), spec, 0.0);
}

TEST(JsonModel, InertiaForms) {
  const ModelSpec spec = decode(R"({"links": [
      {"body": {"mass_kg": 10, "inertia_kgm2": 4}},
      {"body": {"mass_kg": 10, "inertia_kgm2": [1, 2, 3]}},
      {"body": {"mass_kg": 10, "inertia_kgm2": [[2, 0.1, 0], [0.1, 3, 0], [0, 0, 4]]}}]})");
  // A number is the planar I_zz, with the other axes of a thin plate in the x-y plane.
  EXPECT_EQ(spec.links[0].body.inertia_kgm2, Mat3(Vec3(2, 2, 4).asDiagonal()));
  EXPECT_EQ(spec.links[1].body.inertia_kgm2, Mat3(Vec3(1, 2, 3).asDiagonal()));
  EXPECT_EQ(spec.links[2].body.inertia_kgm2(0, 1), 0.1);
  EXPECT_EQ(spec.links[2].body.inertia_kgm2(1, 0), 0.1);
  EXPECT_NO_THROW(core::RobotModel{spec});
}

TEST(JsonModel, LinkDefaults) {
  const ModelSpec spec = decode(R"({"links": [{"length_m": 1.5}, {"body": {"mass_kg": 40}}, {}]})");
  // Link 0 at the base origin, each later joint at the tip of the previous link.
  EXPECT_EQ(spec.links[0].origin.position, Vec3::Zero());
  EXPECT_EQ(spec.links[1].origin.position, Vec3(1.5, 0, 0));
  EXPECT_EQ(spec.links[2].origin.position, Vec3(core::kPaperLinkLength_m, 0, 0));
  EXPECT_EQ(spec.links[0].origin.rotation, Mat3::Identity());
  // A body defaults to a solid bar of the link's mass and length.
  const core::BodySpec bar0 = core::solid_bar(core::kPaperLinkMass_kg, 1.5);
  EXPECT_EQ(spec.links[0].body.inertia_kgm2, bar0.inertia_kgm2);
  EXPECT_EQ(spec.links[0].body.com_m, bar0.com_m);
  EXPECT_EQ(spec.links[1].body.inertia_kgm2,
            core::solid_bar(40.0, core::kPaperLinkLength_m).inertia_kgm2);
  EXPECT_EQ(spec.links[1].joint, JointType::Revolute);
  EXPECT_EQ(spec.links[1].axis, Vec3::UnitZ());
  EXPECT_TRUE(std::isinf(spec.links[2].limits.torque_max));
}

TEST(JsonModel, BaseDefaultsToThePaperPlateOfItsMass) {
  const ModelSpec spec = decode(R"({"base": {"body": {"mass_kg": 2000}}})");
  EXPECT_EQ(spec.base.type, BaseType::Planar);
  EXPECT_EQ(spec.base.body.inertia_kgm2, core::square_plate(2000.0, 2.0).inertia_kgm2);
  EXPECT_EQ(spec.links.size(), 2u);  // no links given: the paper's arm
}

TEST(JsonModel, OriginRotationForms) {
  const ModelSpec spec = decode(R"({"base": {"type": "spatial"}, "links": [
      {"origin": {"position_m": [0, 1, 0], "rpy_rad": [0, 0, 1.5707963267948966]}},
      {"origin": {"rotation": [0.7071067811865476, 0, 0, 0.7071067811865476]}}]})");
  const Mat3 expected = core::rotation_z(std::numbers::pi / 2);
  EXPECT_LE((spec.links[0].origin.rotation - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((spec.links[1].origin.rotation - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(spec.links[1].origin.position, Vec3(core::kPaperLinkLength_m, 0, 0));
  // Roll, pitch, yaw about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).
  const ModelSpec rpy = decode(R"({"links": [{"origin": {"rpy_rad": [0.1, 0.2, 0.3]}}]})");
  const Mat3 r = (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY()) *
                  Eigen::AngleAxisd(0.1, Vec3::UnitX()))
                     .toRotationMatrix();
  EXPECT_LE((rpy.links[0].origin.rotation - r).cwiseAbs().maxCoeff(), 1e-15);
}

struct BadModel {
  const char* name;
  const char* json;
  const char* field;
  const char* message;  // a substring of the message; "" = any
};

class JsonModelRejects : public ::testing::TestWithParam<BadModel> {};

TEST_P(JsonModelRejects, NamingTheField) {
  const BadModel& bad = GetParam();
  const SpecError e = load_error(bad.json);
  EXPECT_EQ(e.field(), bad.field) << e.what();
  EXPECT_NE(e.message().find(bad.message), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, JsonModelRejects,
    ::testing::Values(
        BadModel{"NegativeMass", R"({"links": [{}, {"body": {"mass_kg": -5}}]})",
                 "links[1].body.mass_kg", "must be > 0"},
        BadModel{"ZeroBaseMass", R"({"base": {"body": {"mass_kg": 0}}})", "base.body.mass_kg",
                 "must be > 0"},
        BadModel{"NotPositiveDefinite",
                 R"({"links": [{"body": {"inertia_kgm2": [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}}]})",
                 "links[0].body.inertia_kgm2", "positive definite"},
        BadModel{"Asymmetric",
                 R"({"links": [{"body": {"inertia_kgm2": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}}]})",
                 "links[0].body.inertia_kgm2", "symmetric"},
        BadModel{"TriangleOnSpatial",
                 R"({"base": {"type": "spatial", "body": {"inertia_kgm2": [1, 1, 5]}}})",
                 "base.body.inertia_kgm2", "triangle"},
        BadModel{"NoLinks", R"({"links": []})", "links", "at least one link"},
        BadModel{"TooManyLinks",
                 R"({"links": [{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}]})", "links",
                 "at most"},
        BadModel{"NanAsString", R"({"links": [{"length_m": "NaN"}]})", "links[0].length_m",
                 "JSON has no NaN or Infinity"},
        BadModel{"InfinityInVector", R"({"links": [{"axis": [0, 0, "Infinity"]}]})",
                 "links[0].axis[2]", "JSON has no NaN or Infinity"},
        BadModel{"WrongType", R"({"links": [{"body": {"mass_kg": "heavy"}}]})",
                 "links[0].body.mass_kg", "must be a number, not a string"},
        BadModel{"LinksNotArray", R"({"links": {}})", "links", "must be an array"},
        BadModel{"LinkNotObject", R"({"links": [{}, 3]})", "links[1]", "must be an object"},
        BadModel{"ModelNotObject", R"([1, 2])", "", "must be an object"},
        BadModel{"ZeroAxis", R"({"links": [{"axis": [0, 0, 0]}]})", "links[0].axis", "zero-length"},
        BadModel{"PlanarAxis", R"({"links": [{"axis": [1, 0, 0]}]})", "links[0].axis", "z axis"},
        BadModel{"ShortVector", R"({"links": [{"body": {"com_m": [1, 0]}}]})",
                 "links[0].body.com_m", "expected 3 values, got 2"},
        BadModel{"NegativeLength", R"({"links": [{"length_m": -1}]})", "links[0].length_m", ">= 0"},
        BadModel{"UnknownTop", R"({"lnks": []})", "lnks", "unknown field"},
        BadModel{"UnknownLink", R"({"links": [{"lenght_m": 2}]})", "links[0].lenght_m",
                 "unknown field"},
        BadModel{"UnknownBody", R"({"links": [{}, {"body": {"mass": 2}}]})", "links[1].body.mass",
                 "unknown field"},
        BadModel{"UnknownBase", R"({"base": {"kind": "planar"}})", "base.kind", "unknown field"},
        BadModel{"UnknownOrigin", R"({"links": [{"origin": {"position": [0, 0, 0]}}]})",
                 "links[0].origin.position", "unknown field"},
        BadModel{"UnknownLimit", R"({"links": [{"limits": {"torque_limit": 3}}]})",
                 "links[0].limits.torque_limit", "unknown field"},
        BadModel{"UnknownPaper", R"({"paper": {"ratio": 3}})", "paper.ratio", "unknown field"},
        BadModel{"PaperWithLinks", R"({"paper": {}, "links": []})", "links", "shorthand"},
        BadModel{"PaperBadRatio", R"({"paper": {"mass_ratio": -1}})", "paper.mass_ratio", "> 0"},
        BadModel{"BaseType", R"({"base": {"type": "floating"}})", "base.type",
                 R"(must be one of "planar", "spatial")"},
        BadModel{"JointType", R"({"links": [{"joint": "ball"}]})", "links[0].joint", "revolute"},
        BadModel{"NumberInertiaOnSpatial",
                 R"({"base": {"type": "spatial", "body": {"inertia_kgm2": 3}}})",
                 "base.body.inertia_kgm2", "planar base"},
        BadModel{"InertiaShape", R"({"links": [{"body": {"inertia_kgm2": [[1, 0, 0], 1, 1]}}]})",
                 "links[0].body.inertia_kgm2", "3x3"},
        BadModel{"InertiaRowElement",
                 R"({"links": [{"body": {"inertia_kgm2": [[1, 0, 0], [0, 1, 0], [0, 0, "x"]]}}]})",
                 "links[0].body.inertia_kgm2[2][2]", "must be a number"},
        BadModel{"NonUnitQuaternion", R"({"links": [{"origin": {"rotation": [1, 0, 0, 0.5]}}]})",
                 "links[0].origin.rotation", "unit quaternion"},
        BadModel{"ZeroQuaternion", R"({"links": [{"origin": {"rotation": [0, 0, 0, 0]}}]})",
                 "links[0].origin.rotation", "zero quaternion"},
        BadModel{"RotationAndRpy",
                 R"({"links": [{"origin": {"rotation": [1, 0, 0, 0], "rpy_rad": [0, 0, 0]}}]})",
                 "links[0].origin.rpy_rad", "not both"},
        BadModel{"PlanarTilt", R"({"links": [{"origin": {"rpy_rad": [0.1, 0, 0]}}]})",
                 "links[0].origin.rotation", "planar"},
        BadModel{"BadLimitOrder",
                 R"({"links": [{"limits": {"position_min": 1, "position_max": 0}}]})",
                 "links[0].limits.position_min", "< position_max"},
        BadModel{"NegativeVelocityLimit", R"({"links": [{"limits": {"velocity_max": -1}}]})",
                 "links[0].limits.velocity_max", "> 0"},
        BadModel{"NameType", R"({"links": [{"name": 7}]})", "links[0].name", "must be a string"}),
    [](const ::testing::TestParamInfo<BadModel>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace floatarm::server::codec
