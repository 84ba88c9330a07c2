#pragma once
// One scenario of the paper's motion-control method as plain data: the system,
// where it starts, where the end-effector must go, and every setting of the
// updating algorithm (§4–10). Every field has a default: the defaults are the
// paper's set-up, with the project's choices where the paper is silent
// (docs/paper-reading.md; docs/scenario.md lists them with units).

#include <cstddef>
#include <string>

#include "floatarm/core/inverse_kinematics.hpp"
#include "floatarm/core/integrator.hpp"
#include "floatarm/core/joint_servo.hpp"
#include "floatarm/core/model_spec.hpp"
#include "floatarm/core/paper_system.hpp"
#include "floatarm/core/update_schedule.hpp"

namespace floatarm::core {

struct ControllerSpec {
  double omega_n = 10.0;       // rad/s, joint error ω_n (eqs 34–36); docs/paper-reading.md §6
  double zeta = 1.0;           // damping ratio, 1 = critical (eq 37)
  double ki_per_unit = 0.0;    // 1/s³, integral gain per unit inertia; 0 = PD (the paper's)
  UpdateOffsetMode update_offset = UpdateOffsetMode::LastTorque;  // τ_update of §6
};

struct TrajectoryLimits {
  // Velocity time scaling (§5): a movement is stretched until no joint's planned
  // peak speed exceeds this (rad/s or m/s; infinity = off).
  double max_joint_velocity = kInfinity;
  // The paper's "minimum velocity so that the movement is completed in a specified
  // time": an upper bound on the stretched movement time, s (infinity = none).
  double max_movement_time_s = kInfinity;
};

enum class EocMode { Off, Always, PaperRule };
enum class EocApplication { EverySolve, MovementStart };

// Endpoint overcompensation (§8.3, §10): the IK target becomes p_d + g (p_d − p_ee).
struct EocSpec {
  EocMode mode = EocMode::PaperRule;
  double gain = 1.0;                  // g, (0, 1]
  double threshold_fraction = 0.25;   // PaperRule: on when error after movement 1 > this × arm length
  EocApplication apply_at = EocApplication::EverySolve;
};

// Endpoint servoing (§8.3, §10): further, shorter movements until the tolerance.
struct ServoingSpec {
  double movement_time_s = 6.0;   // each servo movement, s
  double tolerance_m = 0.01;      // 1.0 cm in the tables
  int max_servos = 5;
  bool own_schedule = false;      // false: servos use the scenario's schedule
  UpdateSchedule schedule = HeuristicUpdates{};  // used when own_schedule
};

struct RecordSpec {
  bool trajectory = false;        // keep the sampled trajectory
  double sample_period_s = 0.1;   // rounded to a whole number of control periods
  // At most this many samples are held while the run goes on (0 = no cap, else >= 2):
  // when full, every other one is dropped and the spacing doubles, so they stay evenly
  // spaced from t = 0 and the last state is kept (trajectory_recorder.hpp). Not a field
  // of the scenario document: the caller sets it (the server, its stored-sample cap).
  std::size_t max_samples = 0;
};

struct ScenarioSpec {
  ModelSpec model = paper_model_spec();
  VecX q0;                       // nq; empty = default_initial_configuration(model)
  VecX v0;                       // nv; empty = at rest
  Vec3 target_m = Vec3(0.0, 1.0, 0.0);  // desired end-effector position, inertial frame
  double movement_time_s = 30.0;        // first movement, s
  ServoingSpec servoing;
  ControllerSpec controller;
  TrajectoryLimits trajectory;
  UpdateSchedule schedule = HeuristicUpdates{};
  // R_M the heuristic is told (the paper: dynamic parameters "need not be known"
  // exactly). 0 = the model's true mass ratio; otherwise > 0.
  double mass_ratio_estimate = 0.0;
  EocSpec eoc;
  IkOptions ik;
  // Joint servo period (200 Hz), torques held over it. At 100 Hz the discrete PD with the
  // straight-arm gains goes unstable when the arm folds (docs/paper-reading.md §7).
  double control_period_s = 0.005;
  IntegratorOptions integrator;
  RecordSpec record;
};

// The default start of docs/paper-reading.md §2 for a two-link planar arm of the paper's
// kind; the neutral configuration for any other model.
VecX default_initial_configuration(const RobotModel& model);

// Throws SpecError naming the invalid field (`controller.omega_n: must be > 0`).
void validate_scenario(const ScenarioSpec& spec);

std::string to_string(EocMode mode);
std::string to_string(EocApplication application);

}  // namespace floatarm::core
