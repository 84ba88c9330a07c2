#pragma once
// A sweep: a base scenario plus axes, as plain data with defaults, so a strict
// JSON codec maps 1:1 onto it (docs/study.md). Axes, in their expansion order:
//   mass_ratios  R_M = M_B / Σ m_link; sets the base mass and scales its inertia
//   targets      a grid of x × y (m) or a list of points
//   random       `count` seeded random points: mass ratio, target, joint offsets
//                (random_sampler.hpp); it may not draw what another axis sets
//   schedules    a list of update schedules (replaces base.schedule)
//   fields       any numeric scenario field by its path (field_registry.hpp)
// Product (default): every combination, the last axis varying fastest. Zip:
// the i-th point takes the i-th value of every axis (all axes the same length).

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "floatarm/core/scenario.hpp"
#include "floatarm/study/random_sampler.hpp"
#include "floatarm/study/values.hpp"

namespace floatarm::study {

// x_m × y_m (x outer, y inner) at height z_m. Default: the paper's 5 × 5 grid,
// x, y ∈ {−2, −1, 0, 1, 2} m.
struct TargetGrid {
  Values x_m = StepRange{-2.0, 2.0, 1.0};
  Values y_m = StepRange{-2.0, 2.0, 1.0};
  double z_m = 0.0;
};

using TargetList = std::vector<core::Vec3>;  // m, inertial frame
using Targets = std::variant<TargetGrid, TargetList>;

// A scenario field by path ("controller.omega_n", "schedule.coefficients.a0").
struct FieldAxis {
  std::string path;
  Values values;
};

enum class Combination { Product, Zip };

struct SweepAxes {
  std::optional<Values> mass_ratios;                           // absent: the base model's own
  std::optional<Targets> targets;                              // absent: base.target_m
  std::optional<RandomSampler> random;                         // absent: no random points
  std::optional<std::vector<core::UpdateSchedule>> schedules;  // absent: base.schedule
  std::vector<FieldAxis> fields;                               // applied in order, after the others
};

inline constexpr std::uint64_t kDefaultMaxPoints = 100000;

struct SweepSpec {
  core::ScenarioSpec base;
  SweepAxes axes;
  Combination combination = Combination::Product;
  std::uint64_t max_points = kDefaultMaxPoints;  // refused before anything runs when exceeded
};

// Validates the spec (base scenario, axes, combination, the point limit) and
// returns the number of points without expanding them. Throws SpecError naming
// the field path: `axes.mass_ratios.step`, `axes.fields[1].path`, `base.movement_time_s`,
// `axes.random.mass_ratios.from`,
// and `axes` for "... N points exceed the limit of M" (kind OverLimit).
std::uint64_t point_count(const SweepSpec& spec);

std::string to_string(Combination combination);

}  // namespace floatarm::study
