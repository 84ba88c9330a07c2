#include "floatarm/server/codec/json_state.hpp"

#include <string>

#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_writer.hpp"

namespace floatarm::server::codec {
namespace {

using core::SpecError;
using core::VecX;

// Reads `key` if present and checks its size against the model; `layout` says what goes where.
void read_sized(ObjectReader& in, std::string_view key, Eigen::Index size,
                const std::string& layout, VecX& out) {
  const Json* value = in.get(key);
  if (value == nullptr) return;
  VecX read = read_vector(*value, in.path_of(key));
  if (read.size() != size) {
    throw SpecError(in.path_of(key), "expected " + std::to_string(size) + " values (" + layout +
                                         "), got " + std::to_string(read.size()));
  }
  out = std::move(read);
}

std::string joints(const core::RobotModel& model, const std::string& what) {
  return std::to_string(model.num_links()) + " joint " + what;
}

}  // namespace

State state_from_json(const Json& value, const LoadedModel& loaded) {
  const core::RobotModel& model = loaded.model;
  const bool planar = model.planar();
  ObjectReader in(value, "");
  State state{loaded.default_configuration, VecX::Zero(model.nv()), VecX::Zero(model.num_links())};
  read_sized(in, "q", model.nq(),
             (planar ? "base x, y, phi, then " : "base x, y, z, quaternion w, x, y, z, then ") +
                 joints(model, "positions"),
             state.q);
  read_sized(in, "v", model.nv(),
             (planar ? "base vx, vy, omega, then "
                     : "base velocity (inertial frame), angular velocity (base frame), then ") +
                 joints(model, "velocities"),
             state.v);
  read_sized(in, "joint_torque", model.num_links(), "one per joint", state.joint_torque);
  in.finish();
  if (!planar) {
    auto quaternion = state.q.segment<4>(3);
    if (quaternion.norm() < 1e-9)
      throw SpecError("q", "the base quaternion q[3..6] must not be zero");
    quaternion.normalize();
  }
  return state;
}

Json state_to_json(const State& state) {
  return Json{{"q", vector_to_json(state.q)},
              {"v", vector_to_json(state.v)},
              {"joint_torque", vector_to_json(state.joint_torque)}};
}

}  // namespace floatarm::server::codec
