// Every schema change of the store, in order. Never edit a migration that has
// shipped: append a new one, so files written by older builds upgrade.
#include "migrations.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace floatarm::server::store {
namespace {

// Migration 1: the initial schema.
//
// States are stored as their names (CHECKed) so the file reads well in the
// sqlite3 shell. Doubles that are not finite are NULL (SQLite has no NaN).
// Indices are chosen for the hot statements:
// - claims: (state, id) for jobs and studies, (sweep_id, state, point_index)
//   for points, so each claim is one index seek;
// - point filters: one index per leading filter column after sweep_id, each
//   holding the other filter columns and point_index, so a filtered COUNT(*)
//   and the page's index list are read from the index alone. They leave out
//   the state on purpose: a batch of results for consecutive points would
//   otherwise move entries scattered over four indices (measured: 8 times
//   slower finish_points); a state filter on top reads the candidate rows;
// - queued_units(): queue_totals, kept by triggers on jobs and studies, plus
//   the counters of the sweeps that are not final (few rows).
constexpr std::string_view kInitialTables = R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  state TEXT NOT NULL DEFAULT 'queued'
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  spec_json TEXT NOT NULL,
  created_ms INTEGER NOT NULL,
  started_ms INTEGER NOT NULL DEFAULT 0,
  finished_ms INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  worker TEXT NOT NULL DEFAULT '',
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  error TEXT NOT NULL DEFAULT '',
  error_field TEXT NOT NULL DEFAULT '',
  summary_json TEXT NOT NULL DEFAULT '',
  result_json TEXT NOT NULL DEFAULT ''
);
CREATE INDEX jobs_by_state ON jobs (state, id);

CREATE TABLE job_trajectories (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id) ON DELETE CASCADE,
  body TEXT NOT NULL
);

CREATE TABLE sweeps (
  id INTEGER PRIMARY KEY,
  state TEXT NOT NULL DEFAULT 'queued'
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  spec_json TEXT NOT NULL,
  total_points INTEGER NOT NULL,
  created_ms INTEGER NOT NULL,
  started_ms INTEGER NOT NULL DEFAULT 0,
  finished_ms INTEGER NOT NULL DEFAULT 0,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  -- Points per state, changed in the transaction that changes the points.
  queued INTEGER NOT NULL DEFAULT 0,
  running INTEGER NOT NULL DEFAULT 0,
  succeeded INTEGER NOT NULL DEFAULT 0,
  failed INTEGER NOT NULL DEFAULT 0,
  cancelled INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX sweeps_by_state ON sweeps (state, id);

CREATE TABLE sweep_points (
  sweep_id INTEGER NOT NULL REFERENCES sweeps (id) ON DELETE CASCADE,
  point_index INTEGER NOT NULL,
  mass_ratio REAL,
  target_x_m REAL,
  target_y_m REAL,
  target_z_m REAL,
  schedule_index INTEGER NOT NULL,
  state TEXT NOT NULL DEFAULT 'queued'
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  attempts INTEGER NOT NULL DEFAULT 0,
  worker TEXT NOT NULL DEFAULT '',
  started_ms INTEGER NOT NULL DEFAULT 0,
  finished_ms INTEGER NOT NULL DEFAULT 0,
  error TEXT NOT NULL DEFAULT '',
  error_field TEXT NOT NULL DEFAULT '',
  termination TEXT NOT NULL DEFAULT '',
  final_error_m REAL,
  errors_cm_json TEXT NOT NULL DEFAULT '',
  movements_json TEXT NOT NULL DEFAULT '',
  servos INTEGER NOT NULL DEFAULT 0,
  num_updates INTEGER NOT NULL DEFAULT 0,
  energy_j REAL,
  wall_time_s REAL,
  cached INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (sweep_id, point_index)
);
CREATE INDEX sweep_points_by_state ON sweep_points (sweep_id, state, point_index);
CREATE INDEX sweep_points_by_mass_ratio ON sweep_points
  (sweep_id, mass_ratio, target_x_m, target_y_m, schedule_index, point_index);
CREATE INDEX sweep_points_by_target ON sweep_points
  (sweep_id, target_x_m, target_y_m, mass_ratio, schedule_index, point_index);
CREATE INDEX sweep_points_by_target_y ON sweep_points
  (sweep_id, target_y_m, mass_ratio, schedule_index, point_index);
CREATE INDEX sweep_points_by_schedule ON sweep_points
  (sweep_id, schedule_index, mass_ratio, point_index);

CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  state TEXT NOT NULL DEFAULT 'queued'
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  spec_json TEXT NOT NULL,
  created_ms INTEGER NOT NULL,
  started_ms INTEGER NOT NULL DEFAULT 0,
  finished_ms INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  worker TEXT NOT NULL DEFAULT '',
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  evaluations INTEGER NOT NULL DEFAULT 0,
  maxeval INTEGER NOT NULL DEFAULT 0,
  best_objective REAL,
  best_json TEXT NOT NULL DEFAULT '',
  result_json TEXT NOT NULL DEFAULT '',
  error TEXT NOT NULL DEFAULT '',
  error_field TEXT NOT NULL DEFAULT ''
);
CREATE INDEX studies_by_state ON studies (state, id);

CREATE TABLE study_evaluations (
  study_id INTEGER NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
  eval_index INTEGER NOT NULL,
  phase INTEGER NOT NULL,
  coefficients_json TEXT NOT NULL,
  objective REAL,
  components_json TEXT NOT NULL,
  wall_time_s REAL,
  failed INTEGER NOT NULL,
  message TEXT NOT NULL,
  PRIMARY KEY (study_id, eval_index)
) WITHOUT ROWID;

-- Queued and running jobs and studies, so queued_units() (run on every
-- submission) reads two rows instead of counting a long queue; kept by the
-- triggers of queue_total_triggers() below.
CREATE TABLE queue_totals (
  kind TEXT PRIMARY KEY,
  queued INTEGER NOT NULL DEFAULT 0,
  running INTEGER NOT NULL DEFAULT 0
);
INSERT INTO queue_totals (kind) VALUES ('job'), ('study');
)sql";

// Migration 2: a sweep point's result is one document, the codec's scenario
// result (as a job's result_json), instead of a projection into columns
// (termination, final error, errors, movements, servos, NUM_u, EN_j). Points
// a version-1 file holds are rewritten into that document from the columns
// they had; doubles keep all 17 digits (printf's "!" flag), NULL (a
// non-finite number) becomes null. Their movements keep what version 1 kept
// of them (error_m, completed, energy_J; the update count as "updates").
constexpr std::string_view kPointResultDocument = R"sql(
ALTER TABLE sweep_points ADD COLUMN result_json TEXT NOT NULL DEFAULT '';
UPDATE sweep_points SET result_json =
  '{"termination":' || json_quote(termination) ||
  ',"final_error_m":' ||
    CASE WHEN final_error_m IS NULL THEN 'null' ELSE printf('%!.17g', final_error_m) END ||
  ',"servos":' || servos ||
  ',"num_updates":' || num_updates ||
  ',"energy_J":' ||
    CASE WHEN energy_j IS NULL THEN 'null' ELSE printf('%!.17g', energy_j) END ||
  ',"movements":' || CASE WHEN movements_json = '' THEN '[]' ELSE movements_json END || '}'
WHERE state = 'succeeded';
ALTER TABLE sweep_points DROP COLUMN termination;
ALTER TABLE sweep_points DROP COLUMN final_error_m;
ALTER TABLE sweep_points DROP COLUMN errors_cm_json;
ALTER TABLE sweep_points DROP COLUMN movements_json;
ALTER TABLE sweep_points DROP COLUMN servos;
ALTER TABLE sweep_points DROP COLUMN num_updates;
ALTER TABLE sweep_points DROP COLUMN energy_j;
)sql";

// Migration 3: idempotency keys (docs/api.md, "Idempotent submissions"). A
// key is stored with the kind and id of the unit it created and a hash of the
// request, in the transaction that inserts the unit; one key, one row, whatever
// the kind. Rows older than the service's time to live are purged by the next
// submission under a key, through the index on their age.
constexpr std::string_view kIdempotencyKeys = R"sql(
CREATE TABLE idempotency_keys (
  key TEXT PRIMARY KEY,
  kind TEXT NOT NULL,
  request_hash TEXT NOT NULL,
  unit_id INTEGER NOT NULL,
  created_ms INTEGER NOT NULL
) WITHOUT ROWID;
CREATE INDEX idempotency_keys_by_age ON idempotency_keys (created_ms);
)sql";

// Migration 4: leases and the processes that hold them (store.hpp, "Leases").
// A running unit's lease passes at lease_expires_ms (0 when not running); the
// indices find expired leases without a scan of the queue. Rows left running
// by an older version have lease 0: the first expire_leases takes them back,
// as that version's start-up recovery did. A process's id is
// "host/pid/start"; the units it holds are the running rows whose worker is
// "<id>#<k>".
constexpr std::string_view kLeases = R"sql(
ALTER TABLE jobs ADD COLUMN lease_expires_ms INTEGER NOT NULL DEFAULT 0;
ALTER TABLE studies ADD COLUMN lease_expires_ms INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweep_points ADD COLUMN lease_expires_ms INTEGER NOT NULL DEFAULT 0;
CREATE INDEX jobs_by_lease ON jobs (lease_expires_ms) WHERE state = 'running';
CREATE INDEX studies_by_lease ON studies (lease_expires_ms) WHERE state = 'running';
CREATE TABLE processes (
  id TEXT PRIMARY KEY,
  host TEXT NOT NULL,
  pid INTEGER NOT NULL,
  started_ms INTEGER NOT NULL,
  role TEXT NOT NULL,
  threads INTEGER NOT NULL,
  version TEXT NOT NULL,
  heartbeat_ms INTEGER NOT NULL,
  stopped_ms INTEGER NOT NULL DEFAULT 0
) WITHOUT ROWID;
)sql";

// Migration 5: a study's evaluation grids as sweeps of their own (store.hpp,
// study_sweep): each names its study and the study's key for the grid, one
// sweep per key. A user's sweep has study_id 0, as every older row.
constexpr std::string_view kStudySweeps = R"sql(
ALTER TABLE sweeps ADD COLUMN study_id INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sweeps ADD COLUMN grid_key TEXT NOT NULL DEFAULT '';
CREATE UNIQUE INDEX sweeps_by_study ON sweeps (study_id, grid_key) WHERE study_id <> 0;
)sql";

// The triggers that keep `kind`'s row of queue_totals equal to the queued
// and running rows of `table`: the same for every unit table of the lifecycle.
std::string queue_total_triggers(const std::string& table, const std::string& kind) {
  return "CREATE TRIGGER " + table + "_totals_insert AFTER INSERT ON " + table + " BEGIN\n" +
         "  UPDATE queue_totals SET queued = queued + (NEW.state = 'queued'),\n"
         "                          running = running + (NEW.state = 'running') WHERE kind = '" +
         kind + "';\nEND;\n" +
         "CREATE TRIGGER " + table + "_totals_update AFTER UPDATE OF state ON " + table + "\n" +
         "WHEN OLD.state <> NEW.state BEGIN\n"
         "  UPDATE queue_totals\n"
         "    SET queued = queued + (NEW.state = 'queued') - (OLD.state = 'queued'),\n"
         "        running = running + (NEW.state = 'running') - (OLD.state = 'running')\n"
         "    WHERE kind = '" + kind + "';\nEND;\n" +
         "CREATE TRIGGER " + table + "_totals_delete AFTER DELETE ON " + table + " BEGIN\n" +
         "  UPDATE queue_totals SET queued = queued - (OLD.state = 'queued'),\n"
         "                          running = running - (OLD.state = 'running') WHERE kind = '" +
         kind + "';\nEND;\n";
}

// Migration k is element k-1.
const std::vector<std::string>& all_migrations() {
  static const std::vector<std::string> migrations = {
      std::string(kInitialTables) + queue_total_triggers("jobs", "job") +
          queue_total_triggers("studies", "study"),
      std::string(kPointResultDocument),
      std::string(kIdempotencyKeys),
      std::string(kLeases),
      std::string(kStudySweeps),
  };
  return migrations;
}

int user_version(sqlite::Connection& connection) {
  auto statement = connection.prepare("PRAGMA user_version");
  statement->step();
  return statement->column_int(0);
}

[[noreturn]] void refuse_newer(const sqlite::Connection& connection, int version) {
  throw std::runtime_error("the database has schema version " + std::to_string(version) +
                           " but this floatarm knows versions up to " +
                           std::to_string(latest_schema_version()) + "; use a newer floatarm (" +
                           connection.path() + ")");
}

}  // namespace

const std::vector<std::string>& migrations() { return all_migrations(); }

int latest_schema_version() { return static_cast<int>(all_migrations().size()); }

int migrate(sqlite::Connection& connection) {
  const int latest = latest_schema_version();
  // Read without the write lock first: opening an up-to-date file writes nothing.
  int version = user_version(connection);
  if (version == latest) return version;
  if (version > latest) refuse_newer(connection, version);
  sqlite::Transaction transaction(connection);
  version = user_version(connection);  // another process may have migrated meanwhile
  if (version > latest) refuse_newer(connection, version);
  for (int next = version + 1; next <= latest; ++next) {
    connection.exec(all_migrations()[static_cast<std::size_t>(next - 1)]);
  }
  // PRAGMA takes no bound parameters; the value is our own integer.
  connection.exec("PRAGMA user_version = " + std::to_string(latest));
  transaction.commit();
  return latest;
}

}  // namespace floatarm::server::store
