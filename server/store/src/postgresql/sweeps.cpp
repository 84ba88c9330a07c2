// Sweeps and their points: submission, claims, results, cancellation and
// release. Every statement that moves points between states changes the
// sweep's counters (and state) in the same statement, as the SQLite backend
// does in the same transaction.
//
// Lock order: every write to a sweep's points first locks the sweep's row
// (FOR NO KEY UPDATE, in the statement's first CTE, which the point scan
// depends on), then the points. Claims, finishes, cancels, releases and
// lease expiry all need the counter row anyway; taking it first makes one
// order for all of them, so they never deadlock and a cancel cannot miss a
// point a concurrent release queues again. The points are still claimed FOR
// UPDATE SKIP LOCKED (renew_leases locks points without the sweep). Claims
// of one sweep are serialised on its row for the length of one statement.
// A study's row comes before its sweeps: its end locks the study, then
// cancels its sweeps (cancel_sweeps_of_studies); study_sweep locks the study
// only after inserting a sweep no other transaction can see yet.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "store_impl.hpp"

namespace floatarm::server::store {
namespace {

// Rows per INSERT when a sweep's points are stored (arrays of this many
// values per parameter; a 10^6-point sweep is 200 statements).
constexpr std::size_t kInsertBatch = 5000;

// "Ends the sweep when nothing is left", as SET clauses over new counter
// values given as SQL: the state and finished_ms columns. SET expressions
// read the row as it was, so a statement that requests the cancel itself
// says so through `cancelling`.
std::string settle_sql(const std::string& new_queued, const std::string& new_running,
                       const std::string& cancelling = "s.cancel_requested") {
  const std::string ends = "(" + new_queued + ") = 0 AND (" + new_running +
                           ") = 0 AND s.state IN ('queued', 'running')";
  return "state = CASE WHEN " + ends +
         " THEN CASE WHEN " + cancelling + " THEN 'cancelled' ELSE 'succeeded' END "
         "WHEN s.state = 'queued' AND (" + new_running + ") > 0 THEN 'running' ELSE s.state END, "
         "finished_ms = CASE WHEN " + ends + " THEN clock.ms ELSE s.finished_ms END";
}

void insert_points(pg::Connection& connection, std::int64_t sweep_id,
                   const std::vector<NewPoint>& points) {
  for (std::size_t begin = 0; begin < points.size(); begin += kInsertBatch) {
    const std::size_t end = std::min(points.size(), begin + kInsertBatch);
    pg::ArrayLiteral index, mass_ratio, target_x, target_y, target_z, schedule;
    for (std::size_t i = begin; i < end; ++i) {
      index.add(points[i].index);
      mass_ratio.add(points[i].mass_ratio);
      target_x.add(points[i].target_x_m);
      target_y.add(points[i].target_y_m);
      target_z.add(points[i].target_z_m);
      schedule.add(points[i].schedule_index);
    }
    connection.exec(
        "INSERT INTO sweep_points (sweep_id, point_index, mass_ratio, target_x_m, target_y_m, "
        "target_z_m, schedule_index) SELECT $1::bigint, * FROM unnest($2::bigint[], "
        "$3::float8[], $4::float8[], $5::float8[], $6::float8[], $7::int[])",
        pg::Params()
            .add(sweep_id)
            .add_array(index.finish())
            .add_array(mass_ratio.finish())
            .add_array(target_x.finish())
            .add_array(target_y.finish())
            .add_array(target_z.finish())
            .add_array(schedule.finish()));
  }
}

// Who a sweep belongs to: a user (study_id 0, the default) or one evaluation
// grid of a study, named by the study's key for it.
struct SweepOwner {
  std::int64_t study_id = 0;
  std::string grid_key;
};

// The sweep row and its points, queued (a sweep without points is done at
// once), in the caller's transaction; its id. Empty when the owning study
// already has a sweep under that grid key: then nothing is written. The
// partial unique index sweeps_by_study decides, so of concurrent inserts
// under one key exactly one writes (the others wait for it, then find its
// row); a user's sweep is outside that index and always inserted.
std::optional<std::int64_t> insert_sweep_rows(pg::Connection& connection,
                                              const std::string& spec_json,
                                              const std::vector<NewPoint>& points,
                                              const SweepOwner& owner = {}) {
  const pg::Result inserted = connection.exec(
      std::string("WITH ") + kClockCte +
          " INSERT INTO sweeps (spec_json, total_points, created_ms, queued, state, finished_ms, "
          "study_id, grid_key) "
          "SELECT $1, $2::bigint, clock.ms, $2::bigint, "
          "CASE WHEN $2::bigint = 0 THEN 'succeeded' ELSE 'queued' END, "
          "CASE WHEN $2::bigint = 0 THEN clock.ms ELSE 0 END, $3::bigint, $4 FROM clock "
          "ON CONFLICT (study_id, grid_key) WHERE study_id <> 0 DO NOTHING RETURNING id",
      pg::Params()
          .add(spec_json)
          .add(static_cast<std::uint64_t>(points.size()))
          .add(owner.study_id)
          .add(owner.grid_key));
  if (inserted.rows() == 0) return std::nullopt;
  const std::int64_t id = inserted.int64(0, 0);
  insert_points(connection, id, points);
  return id;
}

// The cancel of every sweep that `which` (a condition on sweeps over the
// statement's parameters, never user input) selects, as one statement's
// CTEs: the sweeps locked first (the lock order above), queued points
// cancelled at once, the cancel requested so that running points end the
// sweep cancelled as they finish or are released, and each sweep settled.
// Final sweeps are locked but not changed. The caller appends its SELECT over
// "sweep" (locked_id, old_state: each selected sweep as it was) and "changed"
// (id, state: each changed sweep as it is now).
std::string cancel_sweeps_sql(const std::string& which) {
  return std::string("WITH ") + kClockCte +
         ", sweep AS MATERIALIZED (SELECT id AS locked_id, state AS old_state FROM sweeps "
         "WHERE " + which + " ORDER BY id FOR NO KEY UPDATE), "
         "open_sweep AS (SELECT locked_id FROM sweep WHERE old_state IN ('queued', 'running')), "
         // ANY(ARRAY(...)): an index condition whatever the planner guesses of the CTE.
         "points AS (UPDATE sweep_points SET state = 'cancelled', finished_ms = clock.ms "
         "FROM clock WHERE sweep_id = ANY(ARRAY(SELECT locked_id FROM open_sweep)) "
         "AND state = 'queued' RETURNING sweep_id AS p_sweep), "
         "n AS (SELECT o.locked_id AS n_sweep, COUNT(p.p_sweep) AS c FROM open_sweep o "
         "LEFT JOIN points p ON p.p_sweep = o.locked_id GROUP BY o.locked_id), "
         "changed AS (UPDATE sweeps s SET cancel_requested = true, queued = s.queued - n.c, "
         "cancelled = s.cancelled + n.c, " +
         settle_sql("s.queued - n.c", "s.running", "true") +
         " FROM n, clock WHERE s.id = n.n_sweep RETURNING s.id, s.state) ";
}

// A sweep this large refreshes the planner's statistics of sweep_points
// when it is a tenth of the table or more (or the table was never analysed).
constexpr std::size_t kAnalyzeFromPoints = 1000;

// After a large sweep is stored: without statistics that count its queued
// points, the planner thinks the queued index holds a few rows and claims by
// reading and sorting every queued point of the sweep (65 ms for 8 of 200 000,
// against 0.7 ms through the index in order once analysed), until autovacuum
// analyses the table a minute or more later. ANALYZE samples a fixed number
// of rows (tens of milliseconds), runs after the commit (it holds no lock the
// workers need) and invalidates the prepared plans built without it.
void refresh_point_statistics(pg::Connection& connection, std::size_t inserted) {
  const pg::Result estimate =
      connection.exec("SELECT reltuples FROM pg_class WHERE oid = 'sweep_points'::regclass");
  const double rows = estimate.double_or_nan(0, 0);
  if (!(rows >= 0.0) || static_cast<double>(inserted) * 10.0 >= rows) {
    connection.exec_script("ANALYZE sweep_points");
  }
}

}  // namespace

std::uint64_t cancel_sweeps_of_studies(pg::Connection& connection,
                                       const std::vector<std::int64_t>& study_ids) {
  if (study_ids.empty()) return 0;
  pg::ArrayLiteral ids;
  for (const std::int64_t id : study_ids) ids.add(id);
  // "study_id <> 0" lets the partial index sweeps_by_study find them. A sweep
  // already cancelling has no queued point left to cancel.
  const pg::Result cancelled = connection.exec(
      cancel_sweeps_sql("study_id = ANY($1::bigint[]) AND study_id <> 0 "
                        "AND state IN ('queued', 'running') AND NOT cancel_requested") +
          "SELECT COUNT(*) FROM changed",
      pg::Params().add_array(ids.finish()));
  return cancelled.uint64(0, 0);
}

Admission PostgresStore::admit_sweep(const std::string& spec_json,
                                     const std::vector<NewPoint>& points,
                                     std::uint64_t queue_limit,
                                     const std::optional<IdempotencyKey>& key) {
  const Admission admission =
      admit(*impl_, points.size(), queue_limit, key, [&](pg::Connection& connection) {
        return *insert_sweep_rows(connection, spec_json, points);  // a user's: always inserted
      });
  if (admission.id && points.size() >= kAnalyzeFromPoints) {
    impl_->run([&](pg::Connection& connection) {
      refresh_point_statistics(connection, points.size());
      return 0;
    });
  }
  return admission;
}

std::int64_t PostgresStore::study_sweep(std::int64_t study_id, const std::string& grid_key,
                                        const std::string& spec_json,
                                        const std::vector<NewPoint>& points) {
  // Study ids start at 1; 0 would make a user's sweep.
  if (study_id <= 0) {
    throw std::invalid_argument("study_sweep: no study " + std::to_string(study_id));
  }
  return impl_->run([&](pg::Connection& connection) {
    pg::Transaction transaction(connection);
    const auto inserted =
        insert_sweep_rows(connection, spec_json, points, SweepOwner{study_id, grid_key});
    if (!inserted) {
      // The study made this grid before (a resumed run): its sweep as it is,
      // with the points already done.
      const pg::Result found = connection.exec(
          "SELECT id FROM sweeps WHERE study_id = $1 AND grid_key = $2",
          pg::Params().add(study_id).add(grid_key));
      transaction.commit();
      return found.int64(0, 0);
    }
    // The study's row read under a share lock after the insert: a study that
    // stopped (became final or was asked to cancel) before this point ran its
    // cascade without seeing the new sweep, so the sweep is cancelled here; a
    // study that stops later waits for this commit and its cascade sees it.
    const pg::Result study = connection.exec(
        "SELECT state IN ('succeeded', 'failed', 'cancelled') OR cancel_requested "
        "FROM studies WHERE id = $1 FOR SHARE",
        pg::Params().add(study_id));
    if (study.rows() == 0) {
      throw std::invalid_argument("study_sweep: no study " + std::to_string(study_id));
    }
    if (study.boolean(0, 0)) {
      cancel_sweeps_of_studies(connection, {study_id});
    } else if (!points.empty()) {
      connection.exec(kNotifyWork);  // idle workers everywhere wake at the commit
    }
    transaction.commit();
    return *inserted;
  });
}

std::vector<QueuedSweep> PostgresStore::queued_sweeps() {
  return impl_->run([](pg::Connection& connection) {
    const pg::Result found = connection.exec(
        "SELECT id, queued FROM sweeps WHERE state IN ('queued', 'running') AND queued > 0 "
        "AND NOT cancel_requested ORDER BY id");
    std::vector<QueuedSweep> sweeps;
    for (int i = 0; i < found.rows(); ++i) sweeps.push_back(QueuedSweep{found.int64(i, 0), found.uint64(i, 1)});
    return sweeps;
  });
}

std::vector<PointRow> PostgresStore::claim_points(std::int64_t sweep_id, const std::string& worker,
                                                  std::uint64_t limit) {
  if (limit == 0) return {};
  return impl_->run([&](pg::Connection& connection) {
    // One statement: the sweep's row, the lowest queued points (SKIP LOCKED),
    // the points running under the worker with their lease, and the counters.
    const pg::Result claimed = connection.exec(
        std::string("WITH ") + kClockCte +
            ", sweep AS MATERIALIZED (SELECT id AS locked_id FROM sweeps WHERE id = $1 "
            "FOR NO KEY UPDATE), "
            "picked AS MATERIALIZED (SELECT point_index AS picked_index FROM sweep_points "
            "WHERE sweep_id = (SELECT locked_id FROM sweep) AND state = 'queued' "
            "ORDER BY point_index LIMIT " + std::to_string(sql_limit(limit)) +
            " FOR UPDATE SKIP LOCKED), "
            "claimed AS (UPDATE sweep_points SET state = 'running', attempts = attempts + 1, "
            "worker = $2, started_ms = clock.ms, finished_ms = 0, "
            "lease_expires_ms = clock.ms + $3::bigint FROM picked, clock "
            "WHERE sweep_id = $1 AND point_index = picked.picked_index RETURNING " +
            pg::kPointColumns +
            "), n AS (SELECT COUNT(*) AS claimed_count FROM claimed), "
            "counted AS (UPDATE sweeps s SET queued = s.queued - n.claimed_count, "
            "running = s.running + n.claimed_count, "
            "state = CASE WHEN s.state = 'queued' THEN 'running' ELSE s.state END, "
            "started_ms = CASE WHEN s.state = 'queued' THEN clock.ms ELSE s.started_ms END "
            "FROM n, clock WHERE s.id = $1 AND n.claimed_count > 0) "
            "SELECT * FROM claimed ORDER BY point_index",
        pg::Params()
            .add(sweep_id)
            .add(worker)
            .add(std::int64_t{impl_->options.lease_ms}));
    std::vector<PointRow> rows;
    rows.reserve(static_cast<std::size_t>(claimed.rows()));
    for (int i = 0; i < claimed.rows(); ++i) rows.push_back(pg::read_point(claimed, i));
    return rows;
  });
}

std::uint64_t PostgresStore::finish_points(std::int64_t sweep_id, const std::string& worker,
                                           const std::vector<PointOutcome>& outcomes) {
  for (const PointOutcome& outcome : outcomes) {
    if (outcome.state != State::Succeeded && outcome.state != State::Failed) {
      throw std::logic_error("finish_points: an outcome must be succeeded or failed");
    }
  }
  if (outcomes.empty()) return 0;
  pg::ArrayLiteral index, attempt, state, error, error_field, result_json, wall_time, cached;
  for (const PointOutcome& outcome : outcomes) {
    index.add(outcome.index);
    attempt.add(outcome.attempt);
    state.add(to_string(outcome.state));
    error.add(outcome.error);
    error_field.add(outcome.error_field);
    result_json.add(outcome.result_json);
    wall_time.add(outcome.wall_time_s);
    cached.add(outcome.cached);
  }
  const pg::Params params = pg::Params()
                                .add(sweep_id)
                                .add(worker)
                                .add_array(index.finish())
                                .add_array(attempt.finish())
                                .add_array(state.finish())
                                .add_array(error.finish())
                                .add_array(error_field.finish())
                                .add_array(result_json.finish())
                                .add_array(wall_time.finish())
                                .add_array(cached.finish());
  return impl_->run([&](pg::Connection& connection) {
    // The whole batch in one statement: only a point running under this
    // worker with the outcome's attempt changes (a late or repeated result
    // is dropped), then the counters and, when nothing is left, the sweep's end.
    const pg::Result finished = connection.exec(
        std::string("WITH ") + kClockCte +
            ", sweep AS MATERIALIZED (SELECT id AS locked_id FROM sweeps WHERE id = $1 "
            "FOR NO KEY UPDATE), "
            "outcome AS (SELECT * FROM unnest($3::bigint[], $4::int[], $5::text[], $6::text[], "
            "$7::text[], $8::text[], $9::float8[], $10::boolean[]) AS o(o_index, o_attempt, "
            "o_state, o_error, o_error_field, o_result_json, o_wall_time_s, o_cached)), "
            "finished AS (UPDATE sweep_points SET state = o_state, finished_ms = clock.ms, "
            "error = o_error, error_field = o_error_field, result_json = o_result_json, "
            "wall_time_s = o_wall_time_s, cached = o_cached, lease_expires_ms = 0 "
            "FROM outcome, clock WHERE sweep_id = (SELECT locked_id FROM sweep) "
            "AND point_index = o_index AND state = 'running' AND worker = $2 "
            "AND attempts = o_attempt RETURNING state), "
            "delta AS (SELECT COUNT(*) AS n, COUNT(*) FILTER (WHERE state = 'succeeded') AS ok, "
            "COUNT(*) FILTER (WHERE state = 'failed') AS bad FROM finished), "
            "counted AS (UPDATE sweeps s SET running = s.running - delta.n, "
            "succeeded = s.succeeded + delta.ok, failed = s.failed + delta.bad, " +
            settle_sql("s.queued", "s.running - delta.n") +
            " FROM delta, clock WHERE s.id = $1 AND delta.n > 0) "
            "SELECT n FROM delta",
        params);
    return finished.uint64(0, 0);
  });
}

CancelResult PostgresStore::cancel_sweep(std::int64_t id) {
  return impl_->run([&](pg::Connection& connection) {
    const pg::Result cancelled = connection.exec(
        cancel_sweeps_sql("id = $1") +
            "SELECT (SELECT old_state FROM sweep), (SELECT state FROM changed)",
        pg::Params().add(id));
    CancelResult result;
    if (cancelled.is_null(0, 0)) return result;
    result.found = true;
    result.state = pg::read_state(cancelled, 0, 0);
    result.conflict = is_final(result.state);
    if (!result.conflict) result.state = pg::read_state(cancelled, 0, 1);
    return result;
  });
}

bool PostgresStore::release_point(std::int64_t sweep_id, std::uint64_t index, const Claim& claim) {
  return impl_->run([&](pg::Connection& connection) {
    // A stop is not a failure: the attempt is given back; cancelled instead
    // if the sweep's cancel was requested (read from the locked row, so a
    // cancel committed just before is seen).
    const pg::Result released = connection.exec(
        std::string("WITH ") + kClockCte +
            ", sweep AS MATERIALIZED (SELECT id AS locked_id, cancel_requested AS cancelling "
            "FROM sweeps WHERE id = $1 FOR NO KEY UPDATE), "
            "released AS (UPDATE sweep_points SET "
            "state = CASE WHEN cancelling THEN 'cancelled' ELSE 'queued' END, "
            "attempts = CASE WHEN cancelling THEN attempts ELSE GREATEST(attempts - 1, 0) END, "
            "worker = CASE WHEN cancelling THEN worker ELSE '' END, "
            "started_ms = CASE WHEN cancelling THEN started_ms ELSE 0 END, "
            "finished_ms = CASE WHEN cancelling THEN clock.ms ELSE 0 END, lease_expires_ms = 0 "
            "FROM sweep, clock WHERE sweep_id = sweep.locked_id AND point_index = $2::bigint "
            "AND state = 'running' AND worker = $3 AND attempts = $4::int RETURNING state), "
            "delta AS (SELECT COUNT(*) AS n, COUNT(*) FILTER (WHERE state = 'queued') AS q, "
            "COUNT(*) FILTER (WHERE state = 'cancelled') AS c FROM released), "
            "counted AS (UPDATE sweeps s SET running = s.running - delta.n, "
            "queued = s.queued + delta.q, cancelled = s.cancelled + delta.c, " +
            settle_sql("s.queued + delta.q", "s.running - delta.n") +
            " FROM delta, clock WHERE s.id = $1 AND delta.n > 0) "
            "SELECT n FROM delta",
        pg::Params().add(sweep_id).add(index).add(claim.worker).add(claim.attempt));
    return released.uint64(0, 0) > 0;
  });
}

}  // namespace floatarm::server::store
