#include "floatarm/study/scenario_batch.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/canonical_spec.hpp"
#include "floatarm/study/field_registry.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::study {
namespace {

// The fields a zipped sweep may vary besides targets and schedules: the
// registry's, except those inside a schedule (the schedules axis carries them).
std::vector<std::string_view> zippable_fields() {
  std::vector<std::string_view> paths;
  for (const FieldInfo& info : scenario_fields()) {
    if (info.slot == ScheduleSlot::None) paths.push_back(info.path);
  }
  return paths;
}

// Equal for two scenarios exactly when they differ at most in what a zipped
// sweep varies: their bytes with those members set to fixed values.
std::string group_key(core::ScenarioSpec spec, const std::vector<std::string_view>& fields) {
  spec.target_m = core::Vec3::Zero();
  spec.schedule = core::NoUpdates{};
  for (std::string_view path : fields) set_field(spec, path, 0.0);
  return canonical_bytes(spec);
}

// One zipped sweep whose i-th point is scenarios[members[i]].
SweepSpec zipped_sweep(const std::vector<core::ScenarioSpec>& scenarios,
                       const std::vector<std::size_t>& members,
                       const std::vector<std::string_view>& fields) {
  SweepSpec sweep;
  sweep.base = scenarios[members.front()];
  sweep.combination = Combination::Zip;
  sweep.max_points = std::max<std::uint64_t>(kDefaultMaxPoints, members.size());
  TargetList targets;
  std::vector<core::UpdateSchedule> schedules;
  for (std::size_t m : members) {
    targets.push_back(scenarios[m].target_m);
    schedules.push_back(scenarios[m].schedule);
  }
  sweep.axes.targets = std::move(targets);
  sweep.axes.schedules = std::move(schedules);
  for (std::string_view path : fields) {
    ValueList values;
    for (std::size_t m : members) values.push_back(get_field(scenarios[m], path));
    const bool varies = std::any_of(values.begin(), values.end(), [&values](double v) {
      return std::bit_cast<std::uint64_t>(v) != std::bit_cast<std::uint64_t>(values.front());
    });
    if (varies) sweep.axes.fields.push_back({std::string(path), std::move(values)});
  }
  return sweep;
}

class FailFast final : public PointSink {
 public:
  explicit FailFast(const std::vector<std::size_t>& members) : members_(members) {}
  void on_point(const PointResult& point) override {
    if (point.failed) {
      throw std::runtime_error("scenario " + std::to_string(members_[point.point.index]) + ": " +
                               point.error);
    }
  }

 private:
  const std::vector<std::size_t>& members_;
};

// The batch's progress across its sweeps: `before` scenarios of earlier sweeps are done.
class BatchProgress final : public SweepProgressSink {
 public:
  BatchProgress(const ScenarioBatchOptions& options, std::uint64_t before, std::uint64_t total)
      : options_(options), before_(before), total_(total) {}
  void on_progress(const SweepProgress& progress) override {
    options_.progress(before_ + progress.done, total_);
  }

 private:
  const ScenarioBatchOptions& options_;
  std::uint64_t before_;
  std::uint64_t total_;
};

// Invalid scenarios are refused here, by index, rather than by a sweep's validation of its base.
void validate_each(const std::vector<core::ScenarioSpec>& scenarios) {
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    try {
      core::validate_scenario(scenarios[i]);
    } catch (const core::SpecError& e) {
      throw std::runtime_error("scenario " + std::to_string(i) + ": " + e.what());
    }
  }
}

// The scenarios one zipped sweep can run: their indices, and the sweep.
struct Group {
  std::vector<std::size_t> members;
  std::optional<SweepGrid> grid;
};

// Groups in the order their first scenario comes, each point checked to be its scenario.
std::vector<Group> group_scenarios(const std::vector<core::ScenarioSpec>& scenarios) {
  const std::vector<std::string_view> fields = zippable_fields();
  std::vector<Group> groups;
  std::map<std::string, std::size_t> group_of_key;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const auto [at, added] =
        group_of_key.try_emplace(group_key(scenarios[i], fields), groups.size());
    if (added) groups.emplace_back();
    groups[at->second].members.push_back(i);
  }
  for (Group& group : groups) {
    group.grid.emplace(zipped_sweep(scenarios, group.members, fields));
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      if (canonical_bytes(group.grid->scenario(i)) !=
          canonical_bytes(scenarios[group.members[i]])) {
        throw std::logic_error("run_scenarios: scenario " + std::to_string(group.members[i]) +
                               " is not the point its sweep would run");
      }
    }
  }
  return groups;
}

}  // namespace

std::vector<core::ScenarioResult> run_scenarios(const std::vector<core::ScenarioSpec>& scenarios,
                                                const ScenarioBatchOptions& options) {
  validate_each(scenarios);
  const std::vector<Group> groups = group_scenarios(scenarios);
  std::vector<core::ScenarioResult> results(scenarios.size());
  std::uint64_t done = 0;
  for (const Group& group : groups) {
    FailFast sink(group.members);
    BatchProgress progress(options, done, scenarios.size());
    SweepOptions sweep;
    sweep.threads = options.threads;
    sweep.sink = &sink;
    if (options.progress) sweep.progress = &progress;
    SweepResult result = run_sweep(*group.grid, sweep);
    for (PointResult& point : result.points) {
      results[group.members[point.point.index]] = std::move(point.result);
    }
    done += group.members.size();
  }
  return results;
}

}  // namespace floatarm::study
