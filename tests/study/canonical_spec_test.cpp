// The cache key: SHA-256 against the standard's vectors, the canonical bytes
// covering every member of core's structs, and a different key for a change of
// any one field.

#include "floatarm/study/canonical_spec.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <utility>

namespace floatarm::study {
namespace {

using core::ScenarioSpec;
using core::Vec3;

// Members of an aggregate, counted by how many initialisers it accepts.
struct AnyField {
  template <class T>
  operator T() const;
};

template <class T, std::size_t... I>
constexpr bool accepts(std::index_sequence<I...>) {
  return requires { T{(void(I), AnyField{})...}; };
}

template <class T, std::size_t N = 0>
constexpr std::size_t member_count() {
  if constexpr (accepts<T>(std::make_index_sequence<N + 1>{})) {
    return member_count<T, N + 1>();
  } else {
    return N;
  }
}

TEST(Sha256, MatchesTheStandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklm"
                 "nopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PadsEveryLengthAroundABlockBoundary) {
  // From coreutils' sha256sum: lengths where the padding needs one or two extra blocks.
  const std::map<std::size_t, std::string> expected = {
      {55, "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318"},
      {56, "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a"},
      {63, "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34"},
      {64, "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb"},
      {119, "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb"},
      {120, "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c"}};
  for (const auto& [n, digest] : expected) EXPECT_EQ(sha256_hex(std::string(n, 'a')), digest) << n;
}

// Fails when core gains or loses a member: canonical_spec.cpp must then follow.
TEST(CanonicalSpec, CoversEveryMemberOfCoresStructs) {
  using C = CanonicalCoverage;
  EXPECT_EQ(member_count<ScenarioSpec>(), C::scenario_spec);
  EXPECT_EQ(member_count<core::ModelSpec>(), C::model_spec);
  EXPECT_EQ(member_count<core::BaseSpec>(), C::base_spec);
  EXPECT_EQ(member_count<core::BodySpec>(), C::body_spec);
  EXPECT_EQ(member_count<core::LinkSpec>(), C::link_spec);
  EXPECT_EQ(member_count<core::JointLimits>(), C::joint_limits);
  EXPECT_EQ(member_count<core::Pose>(), C::pose);
  EXPECT_EQ(member_count<core::ServoingSpec>(), C::servoing_spec);
  EXPECT_EQ(member_count<core::ControllerSpec>(), C::controller_spec);
  EXPECT_EQ(member_count<core::TrajectoryLimits>(), C::trajectory_limits);
  EXPECT_EQ(member_count<core::EocSpec>(), C::eoc_spec);
  EXPECT_EQ(member_count<core::IkOptions>(), C::ik_options);
  EXPECT_EQ(member_count<core::IntegratorOptions>(), C::integrator_options);
  EXPECT_EQ(member_count<core::RecordSpec>(), C::record_spec);
  EXPECT_EQ(member_count<core::HeuristicCoefficients>(), C::heuristic_coefficients);
  EXPECT_EQ(member_count<core::HeuristicUpdates>(), C::heuristic_updates);
  EXPECT_EQ(member_count<core::FixedUpdates>(), C::fixed_updates);
  EXPECT_EQ(member_count<core::SingleUpdate>(), C::single_update);
  EXPECT_EQ(member_count<core::ExplicitUpdates>(), C::explicit_updates);
  EXPECT_EQ(std::variant_size_v<core::UpdateSchedule>, C::schedule_alternatives);
}

TEST(CanonicalSpec, EqualSpecsHaveEqualKeys) {
  const ScenarioSpec a;
  const ScenarioSpec b = a;
  EXPECT_EQ(scenario_key(a), scenario_key(b));
  EXPECT_EQ(scenario_key(a).size(), 64u);
  EXPECT_NE(scenario_key(a), scenario_key(a, "another-version"));
}

TEST(CanonicalSpec, ChangingAnyOneFieldChangesTheKey) {
  using Change = std::function<void(ScenarioSpec&)>;
  const std::vector<std::pair<const char*, Change>> changes = {
      {"model.base.type", [](ScenarioSpec& s) { s.model.base.type = core::BaseType::Spatial; }},
      {"model.base.body.mass_kg", [](ScenarioSpec& s) { s.model.base.body.mass_kg += 1; }},
      {"model.base.body.com_m", [](ScenarioSpec& s) { s.model.base.body.com_m.y() = 0.1; }},
      {"model.base.body.inertia",
       [](ScenarioSpec& s) { s.model.base.body.inertia_kgm2(2, 2) += 1; }},
      {"model.links (one fewer)", [](ScenarioSpec& s) { s.model.links.pop_back(); }},
      {"links[0].name", [](ScenarioSpec& s) { s.model.links[0].name = "arm"; }},
      {"links[1].joint",
       [](ScenarioSpec& s) { s.model.links[1].joint = core::JointType::Prismatic; }},
      {"links[1].axis", [](ScenarioSpec& s) { s.model.links[1].axis = -Vec3::UnitZ(); }},
      {"links[0].origin.position",
       [](ScenarioSpec& s) { s.model.links[0].origin.position.x() = 0.1; }},
      {"links[0].origin.rotation",
       [](ScenarioSpec& s) { s.model.links[0].origin.rotation = core::rotation_z(0.1); }},
      {"links[1].length_m", [](ScenarioSpec& s) { s.model.links[1].length_m = 2.5; }},
      {"links[1].body.mass_kg", [](ScenarioSpec& s) { s.model.links[1].body.mass_kg = 90; }},
      {"links[0].body.com_m", [](ScenarioSpec& s) { s.model.links[0].body.com_m.x() = 0.9; }},
      {"links[0].limits.position_min",
       [](ScenarioSpec& s) { s.model.links[0].limits.position_min = -3; }},
      {"links[0].limits.position_max",
       [](ScenarioSpec& s) { s.model.links[0].limits.position_max = 3; }},
      {"links[1].limits.velocity_max",
       [](ScenarioSpec& s) { s.model.links[1].limits.velocity_max = 2; }},
      {"links[1].limits.torque_max",
       [](ScenarioSpec& s) { s.model.links[1].limits.torque_max = 900; }},
      {"q0 given", [](ScenarioSpec& s) { s.q0 = core::VecX::Zero(5); }},
      {"v0 given", [](ScenarioSpec& s) { s.v0 = core::VecX::Zero(5); }},
      {"target_m.x", [](ScenarioSpec& s) { s.target_m.x() = 0.5; }},
      {"target_m.y", [](ScenarioSpec& s) { s.target_m.y() = -1.0; }},
      {"target_m.z", [](ScenarioSpec& s) { s.target_m.z() = 0.25; }},
      {"movement_time_s", [](ScenarioSpec& s) { s.movement_time_s = 31; }},
      {"servoing.movement_time_s", [](ScenarioSpec& s) { s.servoing.movement_time_s = 7; }},
      {"servoing.tolerance_m", [](ScenarioSpec& s) { s.servoing.tolerance_m = 0.02; }},
      {"servoing.max_servos", [](ScenarioSpec& s) { s.servoing.max_servos = 4; }},
      {"servoing.own_schedule", [](ScenarioSpec& s) { s.servoing.own_schedule = true; }},
      {"servoing.schedule", [](ScenarioSpec& s) { s.servoing.schedule = core::NoUpdates{}; }},
      {"controller.omega_n", [](ScenarioSpec& s) { s.controller.omega_n = 9; }},
      {"controller.zeta", [](ScenarioSpec& s) { s.controller.zeta = 0.9; }},
      {"controller.ki_per_unit", [](ScenarioSpec& s) { s.controller.ki_per_unit = 1; }},
      {"controller.update_offset",
       [](ScenarioSpec& s) { s.controller.update_offset = core::UpdateOffsetMode::None; }},
      {"trajectory.max_joint_velocity",
       [](ScenarioSpec& s) { s.trajectory.max_joint_velocity = 1; }},
      {"trajectory.max_movement_time_s",
       [](ScenarioSpec& s) { s.trajectory.max_movement_time_s = 60; }},
      {"schedule none", [](ScenarioSpec& s) { s.schedule = core::NoUpdates{}; }},
      {"schedule single", [](ScenarioSpec& s) { s.schedule = core::SingleUpdate{}; }},
      {"schedule fixed", [](ScenarioSpec& s) { s.schedule = core::FixedUpdates{}; }},
      {"schedule explicit, none", [](ScenarioSpec& s) { s.schedule = core::ExplicitUpdates{}; }},
      {"schedule explicit", [](ScenarioSpec& s) { s.schedule = core::ExplicitUpdates{{80.0}}; }},
      {"schedule explicit, two",
       [](ScenarioSpec& s) { s.schedule = core::ExplicitUpdates{{80.0, 90.0}}; }},
      {"schedule fixed until",
       [](ScenarioSpec& s) {
         s.schedule = core::FixedUpdates{80, 2.5, 97.5};
       }},
      {"schedule.coefficients.a0",
       [](ScenarioSpec& s) { std::get<3>(s.schedule).coefficients.a0 = 54; }},
      {"schedule.coefficients.k1",
       [](ScenarioSpec& s) { std::get<3>(s.schedule).coefficients.k1 = 0.001; }},
      {"schedule.coefficients.t_last",
       [](ScenarioSpec& s) { std::get<3>(s.schedule).coefficients.t_last = 97; }},
      {"schedule.negative_shift",
       [](ScenarioSpec& s) {
         std::get<3>(s.schedule).negative_shift = core::NegativeShift::ShiftLater;
       }},
      {"mass_ratio_estimate", [](ScenarioSpec& s) { s.mass_ratio_estimate = 3; }},
      {"eoc.mode", [](ScenarioSpec& s) { s.eoc.mode = core::EocMode::Off; }},
      {"eoc.gain", [](ScenarioSpec& s) { s.eoc.gain = 0.5; }},
      {"eoc.threshold_fraction", [](ScenarioSpec& s) { s.eoc.threshold_fraction = 0.3; }},
      {"eoc.apply_at",
       [](ScenarioSpec& s) { s.eoc.apply_at = core::EocApplication::MovementStart; }},
      {"ik.method", [](ScenarioSpec& s) { s.ik.method = core::IkMethod::DampedLeastSquares; }},
      {"ik.enforce_joint_limits", [](ScenarioSpec& s) { s.ik.enforce_joint_limits = true; }},
      {"ik.position_tolerance_m", [](ScenarioSpec& s) { s.ik.position_tolerance_m = 1e-8; }},
      {"ik.max_iterations", [](ScenarioSpec& s) { s.ik.max_iterations = 100; }},
      {"ik.initial_damping", [](ScenarioSpec& s) { s.ik.initial_damping = 1e-2; }},
      {"control_period_s", [](ScenarioSpec& s) { s.control_period_s = 0.002; }},
      {"integrator.kind",
       [](ScenarioSpec& s) { s.integrator.kind = core::IntegratorKind::DormandPrince5; }},
      {"integrator.substeps", [](ScenarioSpec& s) { s.integrator.substeps = 2; }},
      {"integrator.absolute_tolerance",
       [](ScenarioSpec& s) { s.integrator.absolute_tolerance = 1e-9; }},
      {"integrator.relative_tolerance",
       [](ScenarioSpec& s) { s.integrator.relative_tolerance = 1e-9; }},
      {"record.trajectory", [](ScenarioSpec& s) { s.record.trajectory = true; }},
      {"record.sample_period_s", [](ScenarioSpec& s) { s.record.sample_period_s = 0.2; }},
      {"record.max_samples", [](ScenarioSpec& s) { s.record.max_samples = 2000; }},
      {"negative zero", [](ScenarioSpec& s) { s.target_m.z() = -0.0; }},
      {"the smallest step in a double",
       [](ScenarioSpec& s) { s.movement_time_s = std::nextafter(30.0, 31.0); }},
  };
  const ScenarioSpec base;
  std::map<std::string, std::string> seen = {{scenario_key(base), "the default"}};
  for (const auto& [name, change] : changes) {
    ScenarioSpec s = base;
    change(s);
    const auto [it, inserted] = seen.emplace(scenario_key(s), name);
    EXPECT_TRUE(inserted) << name << " has the key of " << it->second;
  }
}

}  // namespace
}  // namespace floatarm::study
