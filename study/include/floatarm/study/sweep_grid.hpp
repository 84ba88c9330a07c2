#pragma once
// A validated sweep with its axis values expanded (the axes, not the points):
// point(i) and scenario(i) build any point on demand, so a 100 000-point sweep
// never holds 100 000 scenarios. Deterministic: same spec, same points.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/core/scenario.hpp"
#include "floatarm/study/random_sampler.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study {

enum class AxisKind { MassRatio, Target, Random, Schedule, Field };

struct AxisInfo {
  AxisKind kind = AxisKind::Field;
  std::string name;        // "mass_ratios", "targets", "random", "schedules", or the field path
  std::uint64_t size = 0;  // number of values (random: its count; coordinate i is its point i)
};

// One point: its index, its coordinate on each axis, and the values those give.
struct SweepPoint {
  std::uint64_t index = 0;
  std::vector<std::uint64_t> coordinates;  // one per grid axis (SweepGrid::axes() order)
  double mass_ratio = 0.0;                 // R_M of the point's model (axis, random or base)
  core::Vec3 target_m = core::Vec3::Zero();  // inertial frame, m
  int schedule_index = -1;           // into axes.schedules; -1 = base.schedule
  std::vector<double> field_values;  // one per axes.fields, in order
  // Added to the start's joint coordinates (rad or m), one per joint, when
  // axes.random draws joint offsets; otherwise empty (the start as base.q0 has it).
  std::vector<double> joint_offsets;
};

class SweepGrid {
 public:
  // Validates (point_count) and expands the axis values. Throws SpecError.
  explicit SweepGrid(SweepSpec spec);

  const SweepSpec& spec() const { return spec_; }
  std::uint64_t size() const { return size_; }
  const std::vector<AxisInfo>& axes() const { return axes_; }

  // Axis values (empty when the axis is absent).
  const std::vector<double>& mass_ratios() const { return mass_ratios_; }
  const std::vector<core::Vec3>& targets() const { return targets_; }
  const std::vector<std::vector<double>>& field_values() const { return field_values_; }
  // The random axis' sampling, or nullptr when there is none.
  const RandomSampling* random() const { return random_ ? &*random_ : nullptr; }

  SweepPoint point(std::uint64_t index) const;  // index < size()
  core::ScenarioSpec scenario(const SweepPoint& point) const;
  core::ScenarioSpec scenario(std::uint64_t index) const { return scenario(point(index)); }
  std::vector<SweepPoint> points() const;  // all, in index order

  // Position of the axis of this kind in axes(), or -1 (fields: the first field axis).
  int axis_position(AxisKind kind) const;

 private:
  SweepSpec spec_;
  std::uint64_t size_ = 0;
  std::vector<AxisInfo> axes_;
  std::vector<double> mass_ratios_;
  std::vector<core::Vec3> targets_;
  std::vector<std::vector<double>> field_values_;
  std::optional<RandomSampling> random_;
  double base_mass_ratio_ = 0.0;
};

}  // namespace floatarm::study
