#pragma once
// The column lists of each row type and the readers that turn a result row
// into the public structs, so every SELECT of a row type reads it the same way.
#include "floatarm/server/store/rows.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

// Reads the state column (throws on a name the code does not know).
State read_state(const sqlite::Statement& statement, int column);

// The lifecycle's columns, the same first columns of every unit table (jobs,
// studies), read by read_unit; `result` is the result column or '' for lists.
// A macro so that each table's list is one string literal.
#define FLOATARM_UNIT_COLUMNS(result)                                                        \
  "id, state, spec_json, created_ms, started_ms, finished_ms, attempts, worker, "            \
  "lease_expires_ms, cancel_requested, error, error_field, " result
inline constexpr int kUnitColumnCount = 13;
// Reads the lifecycle's columns into `row`.
void read_unit(const sqlite::Statement& statement, UnitRow& row);

// jobs: kJobListColumns leaves result_json empty (lists need only the
// summary, and results may be large).
inline constexpr const char* kJobColumns = FLOATARM_UNIT_COLUMNS("result_json") ", summary_json";
inline constexpr const char* kJobListColumns = FLOATARM_UNIT_COLUMNS("''") ", summary_json";
JobRow read_job(const sqlite::Statement& statement);

inline constexpr const char* kSweepColumns =
    "id, state, spec_json, total_points, created_ms, started_ms, finished_ms, cancel_requested, "
    "queued, running, succeeded, failed, cancelled, study_id";
SweepRow read_sweep(const sqlite::Statement& statement);

inline constexpr const char* kPointColumns =
    "sweep_id, point_index, state, attempts, worker, mass_ratio, target_x_m, target_y_m, "
    "target_z_m, schedule_index, error, error_field, result_json, wall_time_s, cached, "
    "started_ms, finished_ms, lease_expires_ms";
PointRow read_point(const sqlite::Statement& statement);

inline constexpr const char* kStudyColumns =
    FLOATARM_UNIT_COLUMNS("result_json") ", evaluations, maxeval, best_objective, best_json";
StudyRow read_study(const sqlite::Statement& statement);

inline constexpr const char* kEvaluationColumns =
    "eval_index, phase, coefficients_json, objective, components_json, wall_time_s, failed, "
    "message";
EvaluationRow read_evaluation(const sqlite::Statement& statement);

}  // namespace floatarm::server::store
