#pragma once
// The column lists of each row type and the readers that turn a result row
// into the public structs, so every SELECT or RETURNING of a row type reads
// it the same way (the SQLite backend's columns.hpp, with each row's lease).
#include "floatarm/server/store/rows.hpp"
#include "pg_connection.hpp"

namespace floatarm::server::store::pg {

// Reads the state column (throws on a name the code does not know).
State read_state(const Result& result, int row, int column);

// The lifecycle's columns, the same first columns of every unit table (jobs,
// studies); `result` is the result column or '' for lists. A macro so that
// each table's list is one string literal.
#define FLOATARM_PG_UNIT_COLUMNS(result)                                                 \
  "id, state, spec_json, created_ms, started_ms, finished_ms, attempts, worker, "        \
  "cancel_requested, error, error_field, lease_expires_ms, " result
inline constexpr int kUnitColumnCount = 13;
void read_unit(const Result& result, int row, UnitRow& unit);

inline constexpr const char* kJobColumns = FLOATARM_PG_UNIT_COLUMNS("result_json") ", summary_json";
inline constexpr const char* kJobListColumns = FLOATARM_PG_UNIT_COLUMNS("''") ", summary_json";
JobRow read_job(const Result& result, int row);

inline constexpr const char* kSweepColumns =
    "id, state, spec_json, total_points, created_ms, started_ms, finished_ms, cancel_requested, "
    "queued, running, succeeded, failed, cancelled, study_id";
SweepRow read_sweep(const Result& result, int row);

inline constexpr const char* kPointColumns =
    "sweep_id, point_index, state, attempts, worker, mass_ratio, target_x_m, target_y_m, "
    "target_z_m, schedule_index, error, error_field, result_json, wall_time_s, cached, "
    "started_ms, finished_ms, lease_expires_ms";
PointRow read_point(const Result& result, int row);

inline constexpr const char* kStudyColumns =
    FLOATARM_PG_UNIT_COLUMNS("result_json") ", evaluations, maxeval, best_objective, best_json";
StudyRow read_study(const Result& result, int row);

inline constexpr const char* kEvaluationColumns =
    "eval_index, phase, coefficients_json, objective, components_json, wall_time_s, failed, "
    "message";
EvaluationRow read_evaluation(const Result& result, int row);

}  // namespace floatarm::server::store::pg
