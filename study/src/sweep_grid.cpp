#include "floatarm/study/sweep_grid.hpp"

#include <cmath>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/field_registry.hpp"
#include "floatarm/study/mass_ratio.hpp"

namespace floatarm::study {
namespace {

std::vector<core::Vec3> expand_targets(const Targets& targets) {
  if (const auto* list = std::get_if<TargetList>(&targets)) return *list;
  const auto& grid = std::get<TargetGrid>(targets);
  const std::vector<double> xs = expand_values(grid.x_m, "axes.targets.x_m");
  const std::vector<double> ys = expand_values(grid.y_m, "axes.targets.y_m");
  std::vector<core::Vec3> out;
  out.reserve(xs.size() * ys.size());
  for (double x : xs) {
    for (double y : ys) out.emplace_back(x, y, grid.z_m);
  }
  return out;
}

}  // namespace

SweepGrid::SweepGrid(SweepSpec spec) : spec_(std::move(spec)) {
  size_ = point_count(spec_);  // validates and refuses an oversized sweep before expanding
  base_mass_ratio_ = mass_ratio_of(spec_.base.model);
  const SweepAxes& axes = spec_.axes;
  if (axes.mass_ratios) {
    mass_ratios_ = expand_values(*axes.mass_ratios, "axes.mass_ratios");
    axes_.push_back({AxisKind::MassRatio, "mass_ratios", mass_ratios_.size()});
  }
  if (axes.targets) {
    targets_ = expand_targets(*axes.targets);
    axes_.push_back({AxisKind::Target, "targets", targets_.size()});
  }
  if (axes.random) {
    random_.emplace(*axes.random, spec_.base, "axes.random");
    axes_.push_back({AxisKind::Random, "random", axes.random->count});
  }
  if (axes.schedules) {
    axes_.push_back({AxisKind::Schedule, "schedules", axes.schedules->size()});
  }
  for (std::size_t i = 0; i < axes.fields.size(); ++i) {
    const std::string path = "axes.fields[" + std::to_string(i) + "].values";
    field_values_.push_back(expand_values(axes.fields[i].values, path));
    const FieldInfo* info = find_field(axes.fields[i].path);
    if (info->type == FieldType::Integer) {
      for (std::size_t j = 0; j < field_values_.back().size(); ++j) {
        const double v = field_values_.back()[j];
        if (std::trunc(v) != v || std::abs(v) > 2147483647.0) {
          throw core::SpecError(path + "[" + std::to_string(j) + "]",
                                "must be an integer for " + axes.fields[i].path);
        }
      }
    }
    axes_.push_back({AxisKind::Field, axes.fields[i].path, field_values_.back().size()});
  }
}

int SweepGrid::axis_position(AxisKind kind) const {
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    if (axes_[k].kind == kind) return static_cast<int>(k);
  }
  return -1;
}

SweepPoint SweepGrid::point(std::uint64_t index) const {
  if (index >= size_) {
    throw core::SpecError("index", "point " + std::to_string(index) + " is outside the sweep of " +
                                       std::to_string(size_) + " points");
  }
  SweepPoint p;
  p.index = index;
  p.coordinates.assign(axes_.size(), 0);
  if (spec_.combination == Combination::Zip) {
    for (auto& c : p.coordinates) c = index;
  } else {
    // Mixed radix, the last axis varying fastest.
    std::uint64_t rest = index;
    for (std::size_t k = axes_.size(); k-- > 0;) {
      p.coordinates[k] = rest % axes_[k].size;
      rest /= axes_[k].size;
    }
  }
  p.mass_ratio = base_mass_ratio_;
  p.target_m = spec_.base.target_m;
  std::size_t field = 0;
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    const std::uint64_t c = p.coordinates[k];
    switch (axes_[k].kind) {
      case AxisKind::MassRatio:
        p.mass_ratio = mass_ratios_[c];
        break;
      case AxisKind::Target:
        p.target_m = targets_[c];
        break;
      case AxisKind::Random: {
        RandomDraw draw = random_->draw(c);
        if (draw.mass_ratio) p.mass_ratio = *draw.mass_ratio;
        if (draw.target_m) p.target_m = *draw.target_m;
        p.joint_offsets = std::move(draw.joint_offsets);
        break;
      }
      case AxisKind::Schedule:
        p.schedule_index = static_cast<int>(c);
        break;
      case AxisKind::Field:
        p.field_values.push_back(field_values_[field++][c]);
        break;
    }
  }
  return p;
}

core::ScenarioSpec SweepGrid::scenario(const SweepPoint& point) const {
  core::ScenarioSpec s = spec_.base;
  const bool random_mass_ratio = random_ && random_->sampler().mass_ratios;
  if (!mass_ratios_.empty() || random_mass_ratio) set_mass_ratio(s.model, point.mass_ratio);
  s.target_m = point.target_m;
  if (!point.joint_offsets.empty() && random_) {
    s.q0 = random_->start_configuration();
    auto joints = s.q0.tail(static_cast<Eigen::Index>(point.joint_offsets.size()));
    for (std::size_t j = 0; j < point.joint_offsets.size(); ++j) {
      joints(static_cast<Eigen::Index>(j)) += point.joint_offsets[j];
    }
  }
  if (point.schedule_index >= 0) s.schedule = (*spec_.axes.schedules)[point.schedule_index];
  for (std::size_t i = 0; i < point.field_values.size(); ++i) {
    set_field(s, spec_.axes.fields[i].path, point.field_values[i]);
  }
  return s;
}

std::vector<SweepPoint> SweepGrid::points() const {
  std::vector<SweepPoint> out;
  out.reserve(size_);
  for (std::uint64_t i = 0; i < size_; ++i) out.push_back(point(i));
  return out;
}

}  // namespace floatarm::study
