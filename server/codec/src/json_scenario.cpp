#include "floatarm/server/codec/json_scenario.hpp"

#include <cmath>

#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_integrator.hpp"
#include "floatarm/server/codec/json_model.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_schedule.hpp"

namespace floatarm::server::codec {
namespace {

using core::SpecError;

// A limit: a positive number, or null / absent for none (infinity inside).
void read_limit(ObjectReader& reader, std::string_view key, double& out) {
  const Json* value = reader.get(key);
  if (value == nullptr) return;
  out = value->is_null() ? core::kInfinity : read_number(*value, reader.path_of(key));
}

Json limit_to_json(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

void read_controller(const Json& value, core::ControllerSpec& c) {
  ObjectReader in(value, "controller");
  in.read_number("omega_n", c.omega_n);
  in.read_number("zeta", c.zeta);
  in.read_number("ki_per_unit", c.ki_per_unit);
  if (const Json* mode = in.get("update_offset")) {
    c.update_offset = read_enum<core::UpdateOffsetMode>(
        *mode, in.path_of("update_offset"),
        {{"last_torque", core::UpdateOffsetMode::LastTorque}, {"none", core::UpdateOffsetMode::None}});
  }
  in.finish();
}

void read_servoing(const Json& value, core::ServoingSpec& s) {
  ObjectReader in(value, "servoing");
  in.read_number("movement_time_s", s.movement_time_s);
  in.read_number("tolerance_m", s.tolerance_m);
  in.read_integer("max_servos", s.max_servos);
  if (const Json* schedule = in.get("schedule")) {
    if (!schedule->is_null()) {
      s.own_schedule = true;
      s.schedule = with_prefix("servoing.schedule", [&] { return schedule_from_json(*schedule); });
    }
  }
  in.finish();
}

void read_eoc(const Json& value, core::EocSpec& e) {
  ObjectReader in(value, "eoc");
  if (const Json* mode = in.get("mode")) {
    e.mode = read_enum<core::EocMode>(*mode, in.path_of("mode"),
                                      {{"off", core::EocMode::Off},
                                       {"always", core::EocMode::Always},
                                       {"paper_rule", core::EocMode::PaperRule}});
  }
  in.read_number("gain", e.gain);
  in.read_number("threshold_fraction", e.threshold_fraction);
  if (const Json* at = in.get("apply_at")) {
    e.apply_at = read_enum<core::EocApplication>(
        *at, in.path_of("apply_at"),
        {{"every_solve", core::EocApplication::EverySolve},
         {"movement_start", core::EocApplication::MovementStart}});
  }
  in.finish();
}

void read_ik(const Json& value, core::IkOptions& ik) {
  ObjectReader in(value, "ik");
  if (const Json* method = in.get("method")) {
    ik.method = read_enum<core::IkMethod>(*method, in.path_of("method"),
                                          {{"automatic", core::IkMethod::Automatic},
                                           {"closed_form", core::IkMethod::ClosedFormTwoLink},
                                           {"damped_least_squares", core::IkMethod::DampedLeastSquares}});
  }
  in.read_bool("enforce_joint_limits", ik.enforce_joint_limits);
  in.read_number("position_tolerance_m", ik.position_tolerance_m);
  in.read_integer("max_iterations", ik.max_iterations);
  in.read_number("initial_damping", ik.initial_damping);
  in.finish();
}

// core::validate_scenario's limit on a movement (core/src/scenario.cpp).
constexpr double kMaxControlPeriods = 1e7;

// core::validate_scenario's limits between a movement and the control period
// name control_period_s (it cannot know which the user wrote); checked here
// first, naming `movement`, unless only control_period_s was written.
void check_control_periods(double movement_s, const std::string& movement, bool wrote_movement,
                           double period_s, bool wrote_period, bool one_period_at_least) {
  if (!(std::isfinite(movement_s) && movement_s > 0.0 && std::isfinite(period_s) && period_s > 0.0)) {
    return;  // core names the value that is not a positive number
  }
  const bool blame_period = wrote_period && !wrote_movement;
  const std::string most = format_number(kMaxControlPeriods);
  if (movement_s / period_s > kMaxControlPeriods) {
    if (blame_period) {
      throw SpecError("control_period_s",
                      "must be at least " + movement + " / " + most + " (" +
                          format_number(movement_s / kMaxControlPeriods) +
                          " s): a movement is at most " + most + " control periods");
    }
    throw SpecError(movement, "must be at most " + most + " control periods (" +
                                  format_number(period_s * kMaxControlPeriods) +
                                  " s at control_period_s " + format_number(period_s) + " s)");
  }
  if (one_period_at_least && period_s > movement_s && !blame_period) {
    throw SpecError(movement, "must be at least control_period_s (" + format_number(period_s) + " s)");
  }
}

const char* ik_method_name(core::IkMethod method) {
  switch (method) {
    case core::IkMethod::Automatic: return "automatic";
    case core::IkMethod::ClosedFormTwoLink: return "closed_form";
    case core::IkMethod::DampedLeastSquares: return "damped_least_squares";
  }
  return "automatic";
}

}  // namespace

core::ScenarioSpec scenario_from_json(const Json& value) {
  core::ScenarioSpec spec;
  ObjectReader in(value, "");
  if (const Json* model = in.get("model")) {
    spec.model = with_prefix("model", [&] { return model_spec_from_json(*model); });
  }
  if (const Json* state = in.get("initial_state")) {
    ObjectReader s(*state, "initial_state");
    s.read_vector("q", spec.q0);
    s.read_vector("v", spec.v0);
    s.finish();
  }
  if (const Json* target = in.get("target_m")) {
    const core::VecX t = read_vector(*target, "target_m");
    if (t.size() != 2 && t.size() != 3) throw SpecError("target_m", "must have 2 (x, y) or 3 (x, y, z) values");
    spec.target_m = core::Vec3(t(0), t(1), t.size() == 3 ? t(2) : 0.0);
  }
  in.read_number("movement_time_s", spec.movement_time_s);
  if (const Json* s = in.get("servoing")) read_servoing(*s, spec.servoing);
  if (const Json* c = in.get("controller")) read_controller(*c, spec.controller);
  if (const Json* t = in.get("trajectory")) {
    ObjectReader tr(*t, "trajectory");
    read_limit(tr, "max_joint_velocity", spec.trajectory.max_joint_velocity);
    read_limit(tr, "max_movement_time_s", spec.trajectory.max_movement_time_s);
    tr.finish();
  }
  if (const Json* schedule = in.get("schedule")) {
    spec.schedule = with_prefix("schedule", [&] { return schedule_from_json(*schedule); });
  }
  in.read_number("mass_ratio_estimate", spec.mass_ratio_estimate);
  if (const Json* e = in.get("eoc")) read_eoc(*e, spec.eoc);
  if (const Json* ik = in.get("ik")) read_ik(*ik, spec.ik);
  in.read_number("control_period_s", spec.control_period_s);
  if (const Json* integrator = in.get("integrator")) {
    spec.integrator = with_prefix("integrator", [&] { return integrator_options_from_json(*integrator); });
  }
  if (const Json* record = in.get("record")) {
    ObjectReader r(*record, "record");
    r.read_bool("trajectory", spec.record.trajectory);
    r.read_number("sample_period_s", spec.record.sample_period_s);
    r.finish();
  }
  in.finish();
  const bool wrote_period = in.has("control_period_s");
  check_control_periods(spec.movement_time_s, "movement_time_s", in.has("movement_time_s"),
                        spec.control_period_s, wrote_period, true);
  const Json* servoing = in.get("servoing");
  check_control_periods(spec.servoing.movement_time_s, "servoing.movement_time_s",
                        servoing != nullptr && servoing->contains("movement_time_s"),
                        spec.control_period_s, wrote_period, false);
  core::validate_scenario(spec);
  return spec;
}

Json scenario_to_json(const core::ScenarioSpec& s) {
  Json out;
  out["model"] = model_spec_to_json(s.model);
  Json state = Json::object();
  if (s.q0.size()) state["q"] = std::vector<double>(s.q0.data(), s.q0.data() + s.q0.size());
  if (s.v0.size()) state["v"] = std::vector<double>(s.v0.data(), s.v0.data() + s.v0.size());
  out["initial_state"] = state;
  out["target_m"] = {s.target_m.x(), s.target_m.y(), s.target_m.z()};
  out["movement_time_s"] = s.movement_time_s;
  out["servoing"] = {{"movement_time_s", s.servoing.movement_time_s},
                     {"tolerance_m", s.servoing.tolerance_m},
                     {"max_servos", s.servoing.max_servos},
                     {"schedule", s.servoing.own_schedule ? schedule_to_json(s.servoing.schedule) : Json(nullptr)}};
  out["controller"] = {{"omega_n", s.controller.omega_n},
                       {"zeta", s.controller.zeta},
                       {"ki_per_unit", s.controller.ki_per_unit},
                       {"update_offset", s.controller.update_offset == core::UpdateOffsetMode::LastTorque
                                             ? "last_torque"
                                             : "none"}};
  out["trajectory"] = {{"max_joint_velocity", limit_to_json(s.trajectory.max_joint_velocity)},
                       {"max_movement_time_s", limit_to_json(s.trajectory.max_movement_time_s)}};
  out["schedule"] = schedule_to_json(s.schedule);
  out["mass_ratio_estimate"] = s.mass_ratio_estimate;
  out["eoc"] = {{"mode", core::to_string(s.eoc.mode)},
                {"gain", s.eoc.gain},
                {"threshold_fraction", s.eoc.threshold_fraction},
                {"apply_at", core::to_string(s.eoc.apply_at)}};
  out["ik"] = {{"method", ik_method_name(s.ik.method)},
               {"enforce_joint_limits", s.ik.enforce_joint_limits},
               {"position_tolerance_m", s.ik.position_tolerance_m},
               {"max_iterations", s.ik.max_iterations},
               {"initial_damping", s.ik.initial_damping}};
  out["control_period_s"] = s.control_period_s;
  out["integrator"] = integrator_options_to_json(s.integrator);
  out["record"] = {{"trajectory", s.record.trajectory}, {"sample_period_s", s.record.sample_period_s}};
  return out;
}

}  // namespace floatarm::server::codec
