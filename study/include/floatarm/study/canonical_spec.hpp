#pragma once
// A canonical byte serialisation of a complete ScenarioSpec and its SHA-256
// digest: the key of the evaluation cache. Every field is written, in
// declaration order: doubles by their bit pattern (so −0.0 ≠ 0.0 and no
// rounding), integers and enums as 64-bit values, strings and vectors with their
// length, the schedule variants with their index. A field left out would make
// two different scenarios share a key, so canonical_spec_test checks that core's
// structs still have the members this serialisation was written against.

#include <cstddef>
#include <string>
#include <string_view>

#include "floatarm/core/scenario.hpp"

namespace floatarm::study {

// Bump whenever results for the same spec change (core physics, runner or
// metrics): cached results of an older version are then never used.
inline constexpr std::string_view kEvaluationVersion = "floatarm-evaluation-2";

// The bytes hashed for a spec (starts with `version`).
std::string canonical_bytes(const core::ScenarioSpec& spec,
                            std::string_view version = kEvaluationVersion);

// 64 lowercase hex digits: SHA-256 of canonical_bytes(spec, version).
std::string scenario_key(const core::ScenarioSpec& spec,
                         std::string_view version = kEvaluationVersion);

// SHA-256 of `bytes` as 64 lowercase hex digits (FIPS 180-4).
std::string sha256_hex(std::string_view bytes);

// The number of members of each struct canonical_bytes writes, as it was written
// against. canonical_spec_test counts the members of core's structs (aggregate
// initialisation) and fails when core gains or loses one: then update
// canonical_spec.cpp, bump kEvaluationVersion, then these.
struct CanonicalCoverage {
  static constexpr std::size_t scenario_spec = 15;
  static constexpr std::size_t model_spec = 2;
  static constexpr std::size_t base_spec = 2;
  static constexpr std::size_t body_spec = 3;
  static constexpr std::size_t link_spec = 7;
  static constexpr std::size_t joint_limits = 4;
  static constexpr std::size_t pose = 2;
  static constexpr std::size_t servoing_spec = 5;
  static constexpr std::size_t controller_spec = 4;
  static constexpr std::size_t trajectory_limits = 2;
  static constexpr std::size_t eoc_spec = 4;
  static constexpr std::size_t ik_options = 5;
  static constexpr std::size_t integrator_options = 4;
  static constexpr std::size_t record_spec = 3;
  static constexpr std::size_t heuristic_coefficients = 9;
  static constexpr std::size_t heuristic_updates = 2;
  static constexpr std::size_t fixed_updates = 3;
  static constexpr std::size_t single_update = 1;
  static constexpr std::size_t explicit_updates = 1;
  static constexpr std::size_t schedule_alternatives = 5;  // std::variant_size of UpdateSchedule
};

}  // namespace floatarm::study
