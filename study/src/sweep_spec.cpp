#include "floatarm/study/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/field_registry.hpp"
#include "floatarm/study/mass_ratio.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > kUncountable / a) return kUncountable;
  return a * b;
}

std::string count_text(std::uint64_t n) {
  return n == kUncountable ? "more than 10^19" : std::to_string(n);
}

std::string item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

bool planar(const core::ScenarioSpec& base) {
  return base.model.base.type == core::BaseType::Planar;
}

std::uint64_t count_mass_ratios(const Values& values) {
  const std::string path = "axes.mass_ratios";
  const std::uint64_t n = value_count(values, path);
  // Every value > 0: the list's items, or a range's smaller end (ranges are monotone).
  if (const auto* list = std::get_if<ValueList>(&values)) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      if (!((*list)[i] > 0.0)) throw SpecError(item(path, i), "must be > 0");
    }
  } else if (const auto* r = std::get_if<StepRange>(&values)) {
    if (!(r->from > 0.0)) throw SpecError(path + ".from", "must be > 0");
  } else {
    const auto& c = std::get<CountRange>(values);
    if (!(c.from > 0.0)) throw SpecError(path + ".from", "must be > 0");
    if (!(c.to > 0.0)) throw SpecError(path + ".to", "must be > 0");
  }
  return n;
}

std::uint64_t count_targets(const Targets& targets, const core::ScenarioSpec& base) {
  const std::string path = "axes.targets";
  if (const auto* grid = std::get_if<TargetGrid>(&targets)) {
    const std::uint64_t nx = value_count(grid->x_m, path + ".x_m");
    const std::uint64_t ny = value_count(grid->y_m, path + ".y_m");
    if (!std::isfinite(grid->z_m)) throw SpecError(path + ".z_m", "must be finite");
    if (planar(base) && grid->z_m != 0.0) {
      throw SpecError(path + ".z_m", "must be 0 for a planar base");
    }
    return saturating_product(nx, ny);
  }
  const auto& list = std::get<TargetList>(targets);
  if (list.empty()) throw SpecError(path, "must not be empty");
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].allFinite()) throw SpecError(item(path, i), "must be finite");
    if (planar(base) && list[i].z() != 0.0) {
      throw SpecError(item(path, i), "must have z = 0 for a planar base");
    }
  }
  return list.size();
}

// A random axis may not draw what another axis sets: the point would have two values.
std::uint64_t count_random(const SweepSpec& spec) {
  const RandomSampler& random = *spec.axes.random;
  if (random.mass_ratios && spec.axes.mass_ratios) {
    throw SpecError("axes.random.mass_ratios",
                    "draws the mass ratio, so axes.mass_ratios must be absent (give one or the other)");
  }
  if (random.targets && spec.axes.targets) {
    throw SpecError("axes.random.targets",
                    "draws the target, so axes.targets must be absent (give one or the other)");
  }
  const RandomSampling sampling(random, spec.base, "axes.random");
  return sampling.sampler().count;
}

std::uint64_t count_schedules(const std::vector<core::UpdateSchedule>& schedules) {
  if (schedules.empty()) throw SpecError("axes.schedules", "must not be empty");
  for (std::size_t i = 0; i < schedules.size(); ++i)
    core::validate(schedules[i], item("axes.schedules", i));
  return schedules.size();
}

// A schedule field needs every schedule it may meet to be of its kind.
void check_schedule_kind(const FieldInfo& info, const SweepSpec& spec, const std::string& path) {
  if (info.slot == ScheduleSlot::None) return;
  const auto mismatch = [&](const core::UpdateSchedule& schedule, const std::string& where) {
    if (static_cast<int>(schedule.index()) == info.schedule_kind) return;
    throw SpecError(path, std::string(info.path) + " applies only to " +
                              schedule_kind_name(info.schedule_kind) + " schedules; " + where +
                              " is " + schedule_kind_name(static_cast<int>(schedule.index())));
  };
  if (info.slot == ScheduleSlot::Servoing) {
    if (!spec.base.servoing.own_schedule) {
      throw SpecError(path, std::string(info.path) +
                                " changes nothing unless base.servoing.own_schedule is true");
    }
    mismatch(spec.base.servoing.schedule, "base.servoing.schedule");
  } else if (spec.axes.schedules) {
    for (std::size_t i = 0; i < spec.axes.schedules->size(); ++i) {
      mismatch((*spec.axes.schedules)[i], item("axes.schedules", i));
    }
  } else {
    mismatch(spec.base.schedule, "base.schedule");
  }
}

std::uint64_t count_field(const FieldAxis& axis, const SweepSpec& spec, const std::string& path) {
  const FieldInfo* info = find_field(axis.path);
  if (info == nullptr) {
    throw SpecError(path + ".path", "'" + axis.path +
                                        "' is not a numeric scenario field a sweep "
                                        "can set (docs/study.md lists the paths)");
  }
  check_schedule_kind(*info, spec, path + ".path");
  return value_count(axis.values, path + ".values");
}

}  // namespace

std::uint64_t point_count(const SweepSpec& spec) {
  if (spec.max_points < 1) throw SpecError("max_points", "must be >= 1");
  try {
    core::validate_scenario(spec.base);
  } catch (const SpecError& e) {
    throw e.prefixed("base");
  }
  std::vector<std::pair<std::string, std::uint64_t>> lengths;
  if (spec.axes.mass_ratios)
    lengths.emplace_back("mass_ratios", count_mass_ratios(*spec.axes.mass_ratios));
  if (spec.axes.targets)
    lengths.emplace_back("targets", count_targets(*spec.axes.targets, spec.base));
  if (spec.axes.random) lengths.emplace_back("random", count_random(spec));
  if (spec.axes.schedules) lengths.emplace_back("schedules", count_schedules(*spec.axes.schedules));
  std::set<std::string> paths;
  for (std::size_t i = 0; i < spec.axes.fields.size(); ++i) {
    const std::string path = item("axes.fields", i);
    const FieldAxis& axis = spec.axes.fields[i];
    lengths.emplace_back(axis.path, count_field(axis, spec, path));
    if (!paths.insert(axis.path).second) {
      throw SpecError(path + ".path", "'" + axis.path + "' has another axis already");
    }
  }

  std::uint64_t n = 1;
  if (spec.combination == Combination::Product) {
    for (const auto& [name, length] : lengths) n = saturating_product(n, length);
  } else if (!lengths.empty()) {
    n = lengths.front().second;
    const bool same = std::all_of(lengths.begin(), lengths.end(),
                                  [n](const auto& axis) { return axis.second == n; });
    if (!same) {
      std::string text;
      for (const auto& [name, length] : lengths) {
        text += (text.empty() ? "" : ", ") + name + " has " + count_text(length);
      }
      throw SpecError("axes", "zip needs axes of the same length: " + text);
    }
  }
  if (n > spec.max_points) {
    throw SpecError("axes",
                    count_text(n) + " points exceed the limit of " +
                        std::to_string(spec.max_points) + " (max_points)",
                    SpecError::Kind::OverLimit);
  }
  return n;
}

std::string to_string(Combination combination) {
  return combination == Combination::Product ? "product" : "zip";
}

}  // namespace floatarm::study
