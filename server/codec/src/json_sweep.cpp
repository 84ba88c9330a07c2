#include "floatarm/server/codec/json_sweep.hpp"

#include <cmath>
#include <utility>
#include <variant>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_schedule.hpp"

namespace floatarm::server::codec {
namespace {

constexpr const char* kTargetPointMessage = "must be [x, y] or [x, y, z] (m)";

template <class Decode>
auto prefixed(const std::string& prefix, Decode&& decode) -> decltype(decode()) {
  if (prefix.empty()) return decode();
  return with_prefix(prefix, std::forward<Decode>(decode));
}

study::TargetGrid target_grid_from_json(const Json& value, const std::string& path) {
  study::TargetGrid grid;
  ObjectReader reader(value, path);
  if (const Json* x = reader.get("x_m")) grid.x_m = values_from_json(*x, reader.path_of("x_m"));
  if (const Json* y = reader.get("y_m")) grid.y_m = values_from_json(*y, reader.path_of("y_m"));
  if (const Json* z = reader.get("z_m")) grid.z_m = read_number(*z, reader.path_of("z_m"));
  reader.finish();
  return grid;
}

study::TargetList target_list_from_json(const Json& value, const std::string& path) {
  study::TargetList targets;
  const Json& array = read_array(value, path);
  for (std::size_t i = 0; i < array.size(); ++i) {
    const std::string at = element_path(path, i);
    const Json& point = read_array(array[i], at);
    if (point.size() != 2 && point.size() != 3) {
      throw core::SpecError(at, kTargetPointMessage);
    }
    core::Vec3 p = core::Vec3::Zero();
    for (std::size_t k = 0; k < point.size(); ++k) {
      p[static_cast<Eigen::Index>(k)] = read_number(point[k], element_path(at, k));
    }
    targets.push_back(p);
  }
  return targets;
}

study::Targets targets_from_json(const Json& value, const std::string& path) {
  if (value.is_array()) return target_list_from_json(value, path);
  if (value.is_object()) return target_grid_from_json(value, path);
  throw core::SpecError(path, "must be an object {\"x_m\", \"y_m\", \"z_m\"} or an array of points");
}

Json targets_to_json(const study::Targets& targets) {
  if (const auto* grid = std::get_if<study::TargetGrid>(&targets)) {
    Json out = Json::object();
    out["x_m"] = values_to_json(grid->x_m);
    out["y_m"] = values_to_json(grid->y_m);
    out["z_m"] = grid->z_m;
    return out;
  }
  Json out = Json::array();
  for (const core::Vec3& p : std::get<study::TargetList>(targets)) out.push_back(Json::array({p.x(), p.y(), p.z()}));
  return out;
}

study::RandomRange random_range_from_json(const Json& value, const std::string& path) {
  study::RandomRange range;
  ObjectReader reader(value, path);
  range.from = read_number(reader.require("from"), reader.path_of("from"));
  range.to = read_number(reader.require("to"), reader.path_of("to"));
  reader.read_bool("log", range.log);
  reader.finish();
  return range;
}

Json random_range_to_json(const study::RandomRange& range) {
  Json out = Json::object();
  out["from"] = range.from;
  out["to"] = range.to;
  out["log"] = range.log;
  return out;
}

// "workspace", {"margin_fraction": ..} (the workspace with that margin) or
// {"r_min_m": .., "r_max_m": ..}.
study::RandomTargets random_targets_from_json(const Json& value, const std::string& path) {
  constexpr const char* kForms =
      "must be \"workspace\", {\"margin_fraction\"} or {\"r_min_m\", \"r_max_m\"}";
  if (value.is_string()) {
    if (value.get<std::string>() != "workspace") throw core::SpecError(path, kForms);
    return study::WorkspaceTargets{};
  }
  if (!value.is_object()) throw core::SpecError(path, kForms);
  ObjectReader reader(value, path);
  if (reader.has("margin_fraction")) {
    study::WorkspaceTargets workspace;
    reader.read_number("margin_fraction", workspace.margin_fraction);
    reader.forbid("r_min_m", "goes with r_max_m, not with margin_fraction");
    reader.forbid("r_max_m", "goes with r_min_m, not with margin_fraction");
    reader.finish();
    return workspace;
  }
  study::ShellTargets shell;
  shell.r_min_m = read_number(reader.require("r_min_m"), reader.path_of("r_min_m"));
  shell.r_max_m = read_number(reader.require("r_max_m"), reader.path_of("r_max_m"));
  reader.finish();
  return shell;
}

Json random_targets_to_json(const study::RandomTargets& targets) {
  Json out = Json::object();
  if (const auto* workspace = std::get_if<study::WorkspaceTargets>(&targets)) {
    out["margin_fraction"] = workspace->margin_fraction;
    return out;
  }
  const auto& shell = std::get<study::ShellTargets>(targets);
  out["r_min_m"] = shell.r_min_m;
  out["r_max_m"] = shell.r_max_m;
  return out;
}

study::RandomSampler random_from_json(const Json& value, const std::string& path) {
  study::RandomSampler random;
  ObjectReader reader(value, path);
  random.count = read_unsigned(reader.require("count"), reader.path_of("count"));
  if (const Json* seed = reader.get("seed")) random.seed = read_unsigned(*seed, reader.path_of("seed"));
  if (const Json* m = reader.get("mass_ratios")) {
    random.mass_ratios = random_range_from_json(*m, reader.path_of("mass_ratios"));
  }
  if (const Json* t = reader.get("targets")) random.targets = random_targets_from_json(*t, reader.path_of("targets"));
  if (const Json* q = reader.get("joint_offsets")) {
    random.joint_offsets = random_range_from_json(*q, reader.path_of("joint_offsets"));
  }
  reader.finish();
  return random;
}

Json random_to_json(const study::RandomSampler& random) {
  Json out = Json::object();
  out["count"] = random.count;
  out["seed"] = random.seed;
  if (random.mass_ratios) out["mass_ratios"] = random_range_to_json(*random.mass_ratios);
  if (random.targets) out["targets"] = random_targets_to_json(*random.targets);
  if (random.joint_offsets) out["joint_offsets"] = random_range_to_json(*random.joint_offsets);
  return out;
}

study::SweepAxes axes_from_json(const Json& value, const std::string& path) {
  study::SweepAxes axes;
  ObjectReader reader(value, path);
  if (const Json* m = reader.get("mass_ratios")) axes.mass_ratios = values_from_json(*m, reader.path_of("mass_ratios"));
  if (const Json* t = reader.get("targets")) axes.targets = targets_from_json(*t, reader.path_of("targets"));
  if (const Json* r = reader.get("random")) axes.random = random_from_json(*r, reader.path_of("random"));
  if (const Json* s = reader.get("schedules")) {
    const std::string at = reader.path_of("schedules");
    const Json& array = read_array(*s, at);
    std::vector<core::UpdateSchedule> schedules;
    for (std::size_t i = 0; i < array.size(); ++i) {
      schedules.push_back(with_prefix(element_path(at, i), [&] { return schedule_from_json(array[i]); }));
    }
    axes.schedules = std::move(schedules);
  }
  if (const Json* f = reader.get("fields")) {
    const std::string at = reader.path_of("fields");
    const Json& array = read_array(*f, at);
    for (std::size_t i = 0; i < array.size(); ++i) {
      ObjectReader field(array[i], element_path(at, i));
      study::FieldAxis axis;
      axis.path = read_string(field.require("path"), field.path_of("path"));
      // No field's path holds a control character; refused here so the
      // message can show the path whole (study's would end at a NUL).
      if (const std::string shown = escape_control(axis.path); shown != axis.path) {
        throw core::SpecError(field.path_of("path"),
                              "'" + shown + "' is not a numeric scenario field a sweep can set");
      }
      axis.values = values_from_json(field.require("values"), field.path_of("values"));
      field.finish();
      axes.fields.push_back(std::move(axis));
    }
  }
  reader.finish();
  return axes;
}

Json axes_to_json(const study::SweepAxes& axes) {
  Json out = Json::object();
  if (axes.mass_ratios) out["mass_ratios"] = values_to_json(*axes.mass_ratios);
  if (axes.targets) out["targets"] = targets_to_json(*axes.targets);
  if (axes.random) out["random"] = random_to_json(*axes.random);
  if (axes.schedules) {
    Json schedules = Json::array();
    for (const core::UpdateSchedule& s : *axes.schedules) schedules.push_back(schedule_to_json(s));
    out["schedules"] = std::move(schedules);
  }
  if (!axes.fields.empty()) {
    Json fields = Json::array();
    for (const study::FieldAxis& f : axes.fields) {
      Json field = Json::object();
      field["path"] = f.path;
      field["values"] = values_to_json(f.values);
      fields.push_back(std::move(field));
    }
    out["fields"] = std::move(fields);
  }
  return out;
}

void read_sweep_members(ObjectReader& reader, study::SweepSpec& sweep) {
  if (const Json* base = reader.get("base")) {
    sweep.base = with_prefix(reader.path_of("base"), [&] { return scenario_from_json(*base); });
  }
  if (const Json* axes = reader.get("axes")) sweep.axes = axes_from_json(*axes, reader.path_of("axes"));
  if (const Json* c = reader.get("combination")) {
    sweep.combination = read_enum<study::Combination>(
        *c, reader.path_of("combination"),
        {{"product", study::Combination::Product}, {"zip", study::Combination::Zip}});
  }
  if (const Json* m = reader.get("max_points")) {
    sweep.max_points = read_unsigned(*m, reader.path_of("max_points"));
  }
}

void validate_sweep(const study::SweepSpec& sweep, const std::string& path) {
  prefixed(path, [&] { return study::point_count(sweep); });
}

}  // namespace

void add_sweep_limits(ParseLimits& limits, const std::string& prefix, std::uint64_t max_points) {
  const std::string axes = member_path(prefix, "axes");
  const std::string n = std::to_string(max_points);
  const std::string over = "more than " + n + " entries: a sweep has at most " + n +
                           " points on this server, and each entry is one point at least";
  const auto most = static_cast<std::size_t>(max_points);
  for (const char* list :
       {"mass_ratios", "targets", "targets.x_m", "targets.y_m", "schedules", "fields[].values"}) {
    limits.arrays.push_back({member_path(axes, list), most, over, core::SpecError::Kind::OverLimit});
  }
  limits.arrays.push_back({member_path(axes, "targets[]"), 3, kTargetPointMessage,
                           core::SpecError::Kind::Invalid});
}

std::uint64_t read_unsigned(const Json& value, const std::string& path, std::uint64_t max) {
  // The parser gives a literal >= 0 as unsigned; a document built in code
  // (an encoded spec read back as a Json) holds a signed integer.
  if (value.is_number_integer()) {
    if (!value.is_number_unsigned() && value.get<std::int64_t>() < 0) {
      throw core::SpecError(path, "must be >= 0");
    }
    const auto n = value.get<std::uint64_t>();
    if (n <= max) return n;
    throw core::SpecError(path, "must be at most " + std::to_string(max));
  }
  if (value.is_number_float()) refuse_float_as_integer(value, path);
  throw core::SpecError(path, "must be a non-negative integer");
}

study::Values values_from_json(const Json& value, const std::string& path) {
  if (value.is_number()) return study::ValueList{read_number(value, path)};
  if (value.is_array()) {
    study::ValueList list;
    for (std::size_t i = 0; i < value.size(); ++i) list.push_back(read_number(value[i], element_path(path, i)));
    return list;
  }
  if (!value.is_object()) {
    throw core::SpecError(path, "must be an array of numbers, {\"from\", \"to\", \"step\"} or "
                                "{\"from\", \"to\", \"count\", \"log\"}");
  }
  ObjectReader reader(value, path);
  if (reader.has("step") && reader.has("count")) {
    throw core::SpecError(path, "takes \"step\" or \"count\", not both");
  }
  if (reader.has("step")) {
    study::StepRange range;
    range.from = read_number(reader.require("from"), reader.path_of("from"));
    range.to = read_number(reader.require("to"), reader.path_of("to"));
    range.step = read_number(reader.require("step"), reader.path_of("step"));
    reader.finish();
    study::value_count(range, path);
    return range;
  }
  if (reader.has("count")) {
    study::CountRange range;
    range.from = read_number(reader.require("from"), reader.path_of("from"));
    range.to = read_number(reader.require("to"), reader.path_of("to"));
    range.count = read_unsigned(reader.require("count"), reader.path_of("count"));
    reader.read_bool("log", range.log);
    reader.finish();
    study::value_count(range, path);
    return range;
  }
  reader.get("from");  // an unknown member first, then the missing one
  reader.get("to");
  reader.get("log");
  reader.finish();
  throw core::SpecError(path, "needs \"step\" or \"count\" beside \"from\" and \"to\"");
}

Json values_to_json(const study::Values& values) {
  if (const auto* list = std::get_if<study::ValueList>(&values)) {
    Json out = Json::array();
    for (double v : *list) out.push_back(v);
    return out;
  }
  Json out = Json::object();
  if (const auto* step = std::get_if<study::StepRange>(&values)) {
    out["from"] = step->from;
    out["to"] = step->to;
    out["step"] = step->step;
    return out;
  }
  const auto& count = std::get<study::CountRange>(values);
  out["from"] = count.from;
  out["to"] = count.to;
  out["count"] = count.count;
  out["log"] = count.log;
  return out;
}

study::SweepSpec sweep_from_json(const Json& value, const std::string& path) {
  study::SweepSpec sweep;
  ObjectReader reader(value, path);
  read_sweep_members(reader, sweep);
  reader.finish();
  validate_sweep(sweep, path);
  return sweep;
}

Json sweep_to_json(const study::SweepSpec& sweep) {
  Json out = Json::object();
  out["base"] = scenario_to_json(sweep.base);
  out["axes"] = axes_to_json(sweep.axes);
  out["combination"] = study::to_string(sweep.combination);
  out["max_points"] = sweep.max_points;
  return out;
}

SweepDocument sweep_document_from_json(const Json& value) {
  SweepDocument document;
  ObjectReader reader(value, "");
  read_sweep_members(reader, document.sweep);
  if (const Json* t = reader.get("threads")) {
    document.threads = static_cast<unsigned>(read_unsigned(*t, "threads", 4096));
  }
  reader.finish();
  validate_sweep(document.sweep, "");
  return document;
}

Json sweep_document_to_json(const SweepDocument& document) {
  Json out = sweep_to_json(document.sweep);
  out["threads"] = document.threads;
  return out;
}

}  // namespace floatarm::server::codec
