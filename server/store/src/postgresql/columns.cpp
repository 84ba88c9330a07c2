// Result rows -> public structs, column by column in the order of columns.hpp.
#include "columns.hpp"

#include <stdexcept>

namespace floatarm::server::store::pg {

State read_state(const Result& result, int row, int column) {
  const std::string name = result.text(row, column);
  const auto state = state_from_string(name);
  // The CHECK constraints make this unreachable unless a row was edited by hand.
  if (!state) throw std::runtime_error("unknown state '" + name + "' in the database");
  return *state;
}

void read_unit(const Result& r, int i, UnitRow& unit) {
  unit.id = r.int64(i, 0);
  unit.state = read_state(r, i, 1);
  unit.spec_json = r.text(i, 2);
  unit.created_ms = r.int64(i, 3);
  unit.started_ms = r.int64(i, 4);
  unit.finished_ms = r.int64(i, 5);
  unit.attempts = r.int32(i, 6);
  unit.worker = r.text(i, 7);
  unit.cancel_requested = r.boolean(i, 8);
  unit.error = r.text(i, 9);
  unit.error_field = r.text(i, 10);
  unit.lease_expires_ms = r.int64(i, 11);
  unit.result_json = r.text(i, 12);
}

JobRow read_job(const Result& r, int i) {
  JobRow row;
  read_unit(r, i, row);
  row.summary_json = r.text(i, kUnitColumnCount);
  return row;
}

SweepRow read_sweep(const Result& r, int i) {
  SweepRow row;
  row.id = r.int64(i, 0);
  row.state = read_state(r, i, 1);
  row.spec_json = r.text(i, 2);
  row.total_points = r.uint64(i, 3);
  row.created_ms = r.int64(i, 4);
  row.started_ms = r.int64(i, 5);
  row.finished_ms = r.int64(i, 6);
  row.cancel_requested = r.boolean(i, 7);
  row.counts.queued = r.uint64(i, 8);
  row.counts.running = r.uint64(i, 9);
  row.counts.succeeded = r.uint64(i, 10);
  row.counts.failed = r.uint64(i, 11);
  row.counts.cancelled = r.uint64(i, 12);
  row.study_id = r.int64(i, 13);
  return row;
}

PointRow read_point(const Result& r, int i) {
  PointRow row;
  row.sweep_id = r.int64(i, 0);
  row.index = r.uint64(i, 1);
  row.point.index = row.index;
  row.state = read_state(r, i, 2);
  row.attempts = r.int32(i, 3);
  row.worker = r.text(i, 4);
  row.point.mass_ratio = r.double_or_nan(i, 5);
  row.point.target_x_m = r.double_or_nan(i, 6);
  row.point.target_y_m = r.double_or_nan(i, 7);
  row.point.target_z_m = r.double_or_nan(i, 8);
  row.point.schedule_index = r.int32(i, 9);
  row.error = r.text(i, 10);
  row.error_field = r.text(i, 11);
  row.result_json = r.text(i, 12);
  row.wall_time_s = r.double_or_nan(i, 13);
  row.cached = r.boolean(i, 14);
  row.started_ms = r.int64(i, 15);
  row.finished_ms = r.int64(i, 16);
  row.lease_expires_ms = r.int64(i, 17);
  return row;
}

StudyRow read_study(const Result& r, int i) {
  StudyRow row;
  read_unit(r, i, row);
  row.evaluations = r.uint64(i, kUnitColumnCount);
  row.maxeval = r.uint64(i, kUnitColumnCount + 1);
  row.best_objective = r.optional_double(i, kUnitColumnCount + 2);
  row.best_json = r.text(i, kUnitColumnCount + 3);
  return row;
}

EvaluationRow read_evaluation(const Result& r, int i) {
  EvaluationRow row;
  row.index = r.uint64(i, 0);
  row.phase = r.int32(i, 1);
  row.coefficients_json = r.text(i, 2);
  row.objective = r.double_or_nan(i, 3);
  row.components_json = r.text(i, 4);
  row.wall_time_s = r.double_or_nan(i, 5);
  row.failed = r.boolean(i, 6);
  row.message = r.text(i, 7);
  return row;
}

}  // namespace floatarm::server::store::pg
