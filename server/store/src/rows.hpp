#pragma once
// The column lists of each row type and the readers that turn a result row
// into the public structs, so every SELECT of a row type reads it the same way.
#include "floatarm/server/store/store.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

// Reads the state column (throws on a name the code does not know).
State read_state(const sqlite::Statement& statement, int column);

// jobs: kJobColumns in order; kJobListColumns leaves result_json empty
// (lists need only the summary, and results may be large).
inline constexpr const char* kJobColumns =
    "id, state, spec_json, created_ms, started_ms, finished_ms, attempts, worker, "
    "cancel_requested, error, error_field, summary_json, result_json";
inline constexpr const char* kJobListColumns =
    "id, state, spec_json, created_ms, started_ms, finished_ms, attempts, worker, "
    "cancel_requested, error, error_field, summary_json, ''";
JobRow read_job(const sqlite::Statement& statement);

inline constexpr const char* kSweepColumns =
    "id, state, spec_json, total_points, created_ms, started_ms, finished_ms, cancel_requested, "
    "queued, running, succeeded, failed, cancelled";
SweepRow read_sweep(const sqlite::Statement& statement);

inline constexpr const char* kPointColumns =
    "sweep_id, point_index, state, attempts, worker, mass_ratio, target_x_m, target_y_m, "
    "target_z_m, schedule_index, error, error_field, termination, final_error_m, "
    "errors_cm_json, movements_json, servos, num_updates, energy_j, wall_time_s, cached, "
    "started_ms, finished_ms";
PointRow read_point(const sqlite::Statement& statement);

inline constexpr const char* kStudyColumns =
    "id, state, spec_json, created_ms, started_ms, finished_ms, attempts, worker, "
    "cancel_requested, evaluations, maxeval, best_objective, best_json, result_json, error, "
    "error_field";
StudyRow read_study(const sqlite::Statement& statement);

inline constexpr const char* kEvaluationColumns =
    "eval_index, phase, coefficients_json, objective, components_json, wall_time_s, failed, "
    "message";
EvaluationRow read_evaluation(const sqlite::Statement& statement);

}  // namespace floatarm::server::store
