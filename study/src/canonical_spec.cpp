// Every field of a ScenarioSpec, in declaration order, as bytes. When core's
// structs change, canonical_spec_test fails until this file follows
// (CanonicalCoverage in the header).

#include "floatarm/study/canonical_spec.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <variant>

#include "floatarm/study/coefficients.hpp"

namespace floatarm::study {
namespace {

using namespace floatarm::core;

class Writer {
 public:
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void boolean(bool v) { out_.push_back(v ? '\1' : '\0'); }
  void real(double v) { u64(std::bit_cast<std::uint64_t>(v)); }  // the bit pattern, little-endian
  template <class Enum>
  void enumeration(Enum v) {
    i64(static_cast<std::int64_t>(v));
  }
  void text(std::string_view s) {
    u64(s.size());
    out_.append(s);
  }
  void vec3(const Vec3& v) {
    for (int i = 0; i < 3; ++i) real(v(i));
  }
  void mat3(const Mat3& m) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) real(m(r, c));
    }
  }
  void vecx(const VecX& v) {
    u64(static_cast<std::uint64_t>(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) real(v(i));
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void write(Writer& w, const BodySpec& b) {
  w.real(b.mass_kg);
  w.vec3(b.com_m);
  w.mat3(b.inertia_kgm2);
}

void write(Writer& w, const Pose& p) {
  w.vec3(p.position);
  w.mat3(p.rotation);
}

void write(Writer& w, const JointLimits& l) {
  w.real(l.position_min);
  w.real(l.position_max);
  w.real(l.velocity_max);
  w.real(l.torque_max);
}

void write(Writer& w, const LinkSpec& l) {
  w.text(l.name);
  w.enumeration(l.joint);
  w.vec3(l.axis);
  write(w, l.origin);
  w.real(l.length_m);
  write(w, l.body);
  write(w, l.limits);
}

void write(Writer& w, const ModelSpec& m) {
  w.enumeration(m.base.type);
  write(w, m.base.body);
  w.u64(m.links.size());
  for (const LinkSpec& link : m.links) write(w, link);
}

void write(Writer& w, const HeuristicCoefficients& c) {
  for (const CoefficientInfo& info : kCoefficientTable) w.real(c.*info.member);
}

void write(Writer& w, const UpdateSchedule& schedule) {
  w.u64(schedule.index());
  std::visit(
      [&w](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, SingleUpdate>) {
          w.real(s.at_percent);
        } else if constexpr (std::is_same_v<S, FixedUpdates>) {
          w.real(s.start_percent);
          w.real(s.every_percent);
          w.real(s.until_percent);
        } else if constexpr (std::is_same_v<S, HeuristicUpdates>) {
          write(w, s.coefficients);
          w.enumeration(s.negative_shift);
        } else if constexpr (std::is_same_v<S, ExplicitUpdates>) {
          w.u64(s.at_percent.size());
          for (double t : s.at_percent) w.real(t);
        }
      },
      schedule);
}

}  // namespace

std::string canonical_bytes(const ScenarioSpec& s, std::string_view version) {
  Writer w;
  w.text(version);
  write(w, s.model);
  w.vecx(s.q0);
  w.vecx(s.v0);
  w.vec3(s.target_m);
  w.real(s.movement_time_s);
  w.real(s.servoing.movement_time_s);
  w.real(s.servoing.tolerance_m);
  w.i64(s.servoing.max_servos);
  w.boolean(s.servoing.own_schedule);
  write(w, s.servoing.schedule);
  w.real(s.controller.omega_n);
  w.real(s.controller.zeta);
  w.real(s.controller.ki_per_unit);
  w.enumeration(s.controller.update_offset);
  w.real(s.trajectory.max_joint_velocity);
  w.real(s.trajectory.max_movement_time_s);
  write(w, s.schedule);
  w.real(s.mass_ratio_estimate);
  w.enumeration(s.eoc.mode);
  w.real(s.eoc.gain);
  w.real(s.eoc.threshold_fraction);
  w.enumeration(s.eoc.apply_at);
  w.enumeration(s.ik.method);
  w.boolean(s.ik.enforce_joint_limits);
  w.real(s.ik.position_tolerance_m);
  w.i64(s.ik.max_iterations);
  w.real(s.ik.initial_damping);
  w.real(s.control_period_s);
  w.enumeration(s.integrator.kind);
  w.i64(s.integrator.substeps);
  w.real(s.integrator.absolute_tolerance);
  w.real(s.integrator.relative_tolerance);
  w.boolean(s.record.trajectory);
  w.real(s.record.sample_period_s);
  w.u64(s.record.max_samples);
  return w.take();
}

std::string scenario_key(const ScenarioSpec& spec, std::string_view version) {
  return sha256_hex(canonical_bytes(spec, version));
}

}  // namespace floatarm::study
