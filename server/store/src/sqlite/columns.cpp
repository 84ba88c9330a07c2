// Result rows -> public structs, column by column in the order of rows.hpp.
#include "columns.hpp"

#include <stdexcept>

namespace floatarm::server::store {

State read_state(const sqlite::Statement& statement, int column) {
  const std::string name = statement.column_text(column);
  const auto state = state_from_string(name);
  // The CHECK constraints make this unreachable unless the file was edited by hand.
  if (!state) throw std::runtime_error("unknown state '" + name + "' in the database");
  return *state;
}

void read_unit(const sqlite::Statement& s, UnitRow& row) {
  row.id = s.column_int64(0);
  row.state = read_state(s, 1);
  row.spec_json = s.column_text(2);
  row.created_ms = s.column_int64(3);
  row.started_ms = s.column_int64(4);
  row.finished_ms = s.column_int64(5);
  row.attempts = s.column_int(6);
  row.worker = s.column_text(7);
  row.lease_expires_ms = s.column_int64(8);
  row.cancel_requested = s.column_int(9) != 0;
  row.error = s.column_text(10);
  row.error_field = s.column_text(11);
  row.result_json = s.column_text(12);
}

JobRow read_job(const sqlite::Statement& s) {
  JobRow row;
  read_unit(s, row);
  row.summary_json = s.column_text(kUnitColumnCount);
  return row;
}

SweepRow read_sweep(const sqlite::Statement& s) {
  SweepRow row;
  row.id = s.column_int64(0);
  row.state = read_state(s, 1);
  row.spec_json = s.column_text(2);
  row.total_points = s.column_uint64(3);
  row.created_ms = s.column_int64(4);
  row.started_ms = s.column_int64(5);
  row.finished_ms = s.column_int64(6);
  row.cancel_requested = s.column_int(7) != 0;
  row.counts.queued = s.column_uint64(8);
  row.counts.running = s.column_uint64(9);
  row.counts.succeeded = s.column_uint64(10);
  row.counts.failed = s.column_uint64(11);
  row.counts.cancelled = s.column_uint64(12);
  row.study_id = s.column_int64(13);
  return row;
}

PointRow read_point(const sqlite::Statement& s) {
  PointRow row;
  row.sweep_id = s.column_int64(0);
  row.index = s.column_uint64(1);
  row.point.index = row.index;
  row.state = read_state(s, 2);
  row.attempts = s.column_int(3);
  row.worker = s.column_text(4);
  row.point.mass_ratio = s.column_double_or_nan(5);
  row.point.target_x_m = s.column_double_or_nan(6);
  row.point.target_y_m = s.column_double_or_nan(7);
  row.point.target_z_m = s.column_double_or_nan(8);
  row.point.schedule_index = s.column_int(9);
  row.error = s.column_text(10);
  row.error_field = s.column_text(11);
  row.result_json = s.column_text(12);
  row.wall_time_s = s.column_double_or_nan(13);
  row.cached = s.column_int(14) != 0;
  row.started_ms = s.column_int64(15);
  row.finished_ms = s.column_int64(16);
  row.lease_expires_ms = s.column_int64(17);
  return row;
}

StudyRow read_study(const sqlite::Statement& s) {
  StudyRow row;
  read_unit(s, row);
  row.evaluations = s.column_uint64(kUnitColumnCount);
  row.maxeval = s.column_uint64(kUnitColumnCount + 1);
  row.best_objective = s.column_optional_double(kUnitColumnCount + 2);
  row.best_json = s.column_text(kUnitColumnCount + 3);
  return row;
}

EvaluationRow read_evaluation(const sqlite::Statement& s) {
  EvaluationRow row;
  row.index = s.column_uint64(0);
  row.phase = s.column_int(1);
  row.coefficients_json = s.column_text(2);
  row.objective = s.column_double_or_nan(3);
  row.components_json = s.column_text(4);
  row.wall_time_s = s.column_double_or_nan(5);
  row.failed = s.column_int(6) != 0;
  row.message = s.column_text(7);
  return row;
}

}  // namespace floatarm::server::store
