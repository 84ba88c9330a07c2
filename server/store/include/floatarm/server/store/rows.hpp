#pragma once
// What the store holds, as plain structs: the states every kind of work goes
// through, and the rows and outcomes of jobs, sweeps with their points, and
// studies with their evaluations. Specs and results are text the codec wrote;
// the store knows no JSON schema.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace floatarm::server::store {

// One lifecycle for every unit of work (a job, a sweep point, a study):
// queued -> running (claimed by one worker) -> succeeded | failed | cancelled.
// A sweep is running from its first claimed point and final when no point is left.
enum class State { Queued, Running, Succeeded, Failed, Cancelled };
std::string_view to_string(State state);  // "queued", "running", ...
std::optional<State> state_from_string(std::string_view text);
bool is_final(State state);  // succeeded, failed or cancelled

// Milliseconds since the Unix epoch, UTC (0 = not yet).
using TimeMs = std::int64_t;
TimeMs now_ms();

struct Page {
  std::uint64_t limit = 100;
  std::uint64_t offset = 0;
};

template <class Row>
struct PageOf {
  std::vector<Row> items;
  std::uint64_t total = 0;  // rows matching the filter, ignoring the page
};

// ---------------------------------------------------------------- the lifecycle
// What every claimable unit of work (a job, a study) records of its lifecycle.
struct UnitRow {
  std::int64_t id = 0;
  State state = State::Queued;
  std::string spec_json;
  TimeMs created_ms = 0, started_ms = 0, finished_ms = 0;
  int attempts = 0;    // claims so far
  std::string worker;  // who holds or last held it ("" before the first claim)
  TimeMs lease_expires_ms = 0;  // running: when its lease passes (database clock); else 0
  bool cancel_requested = false;
  std::string error;        // failed: why
  std::string error_field;  // failed with a SpecError: its field
  std::string result_json;  // once finished (a job: succeeded; a study: also cancelled)
};

// Which claim holds a running unit: the worker that claimed it and the
// attempt its claim counted. Finishing and releasing are fenced on both.
struct Claim {
  std::string worker;
  int attempt = 0;
};
template <class Row>
Claim claim_of(const Row& claimed) {
  return Claim{claimed.worker, claimed.attempts};
}

// How a worker's run of a unit ended.
struct UnitOutcome {
  State state = State::Succeeded;
  std::string error, error_field;
  std::string result_json;
};

struct CancelResult {
  bool found = false;
  State state = State::Queued;  // the state after the call
  bool conflict = false;        // it had already finished: nothing changed
};

// ---------------------------------------------------------------- jobs
struct JobRow : UnitRow {
  std::string summary_json;  // succeeded: short summary (list views); "" otherwise
};

// Succeeded or Failed; a job whose cancel was requested ends cancelled instead.
struct JobOutcome : UnitOutcome {
  std::string summary_json;
  std::string trajectory_json;  // stored in its own table; "" = none
};

// ---------------------------------------------------------------- submissions
// A submission made under a client's Idempotency-Key (docs/api.md): the key is
// stored with the unit it creates, in the transaction that inserts the unit.
struct IdempotencyKey {
  std::string key;
  std::string kind;          // what the unit is ("jobs", "sweeps", "studies")
  std::string request_hash;  // of the request that used the key
  TimeMs ttl_ms = 0;         // a key older than this is forgotten (and purged)
};

// What a stored key was used for.
struct KeyUse {
  std::string kind;
  std::string request_hash;
  std::int64_t id = 0;  // the unit it created
  TimeMs created_ms = 0;
};

// How a submission was decided. At most one of `id` and `key_used` is set;
// neither: refused, the queue is full.
struct Admission {
  std::optional<std::int64_t> id;  // inserted
  std::uint64_t queued = 0;        // units queued when it was decided
  // The key had been used already (for this request or another): nothing
  // written, and the queue was not counted.
  std::optional<KeyUse> key_used;
};

// ---------------------------------------------------------------- sweeps
struct PointCounts {
  std::uint64_t queued = 0, running = 0, succeeded = 0, failed = 0, cancelled = 0;
  std::uint64_t total() const { return queued + running + succeeded + failed + cancelled; }
};

struct SweepRow {
  std::int64_t id = 0;
  State state = State::Queued;  // running from the first claim; final when no point is left
  std::string spec_json;
  std::uint64_t total_points = 0;
  TimeMs created_ms = 0, started_ms = 0, finished_ms = 0;
  bool cancel_requested = false;
  PointCounts counts;  // consistent with the point rows (same transaction)
  std::int64_t study_id = 0;  // 0: a user's sweep; else the study whose evaluation grid it runs
};

struct QueuedSweep {
  std::int64_t id = 0;
  std::uint64_t queued = 0;  // its points waiting for a claim
};

// What a sweep point is, known at submission (filter columns).
struct NewPoint {
  std::uint64_t index = 0;
  double mass_ratio = 0.0;
  double target_x_m = 0.0, target_y_m = 0.0, target_z_m = 0.0;
  int schedule_index = -1;  // into axes.schedules; -1 = the base schedule
};

struct PointRow {
  std::int64_t sweep_id = 0;
  std::uint64_t index = 0;
  State state = State::Queued;
  int attempts = 0;
  std::string worker;
  TimeMs lease_expires_ms = 0;  // running: when its lease passes; else 0
  NewPoint point;
  std::string error, error_field;  // failed
  std::string result_json;         // succeeded: the scenario's whole result (no trajectory)
  double wall_time_s = 0.0;        // of the run (0 when cached)
  bool cached = false;             // the result came from the cache
  TimeMs started_ms = 0, finished_ms = 0;
};

struct PointOutcome {
  std::uint64_t index = 0;
  int attempt = 0;  // of the claim that ran it (PointRow::attempts at the claim)
  State state = State::Succeeded;  // Succeeded or Failed
  std::string error, error_field;
  std::string result_json;  // succeeded
  double wall_time_s = 0.0;
  bool cached = false;
};

struct PointFilter {
  std::optional<State> state;
  std::optional<double> mass_ratio;  // matched within 1e-9 relative
  std::optional<double> target_x_m;  // matched within 1e-9 m
  std::optional<double> target_y_m;
  std::optional<int> schedule_index;
};

// ---------------------------------------------------------------- studies
struct StudyRow : UnitRow {
  std::uint64_t evaluations = 0;  // rows in its evaluation table
  std::uint64_t maxeval = 0;      // from the spec, for progress
  std::optional<double> best_objective;
  std::string best_json;  // the best evaluation so far, "" = none
};

// Succeeded, Failed or Cancelled (the run saw the cancel; its partial result is kept).
using StudyOutcome = UnitOutcome;

struct EvaluationRow {
  std::uint64_t index = 0;
  int phase = 0;
  std::string coefficients_json;  // JSON array, the study's coefficient order
  double objective = 0.0;
  std::string components_json;
  double wall_time_s = 0.0;
  bool failed = false;
  std::string message;
};

// ---------------------------------------------------------------- processes and leases
// A process that claims work (`floatarm serve` with workers, `floatarm
// worker`). Its id is unique across machines and restarts: "host/pid/start"
// with the start in ms since the epoch (process_identity.cpp); each of its
// worker threads claims as "<id>#<k>".
struct ProcessInfo {
  std::string id;
  std::string host;
  std::int64_t pid = 0;
  TimeMs started_ms = 0;
  std::string role;      // "serve" or "worker"
  unsigned threads = 0;  // worker threads
  std::string version;
};

struct ProcessRow : ProcessInfo {
  TimeMs heartbeat_ms = 0;  // last heartbeat (database clock)
  TimeMs stopped_ms = 0;    // a clean stop; 0 while it runs (or died without one)
  std::uint64_t jobs_held = 0, points_held = 0, studies_held = 0;  // running under its workers
};

enum class UnitKind { Job, Point, Study };

// A running unit a process renews the lease of.
struct HeldUnit {
  UnitKind kind = UnitKind::Job;
  std::int64_t id = 0;      // the job, study or sweep
  std::uint64_t index = 0;  // a point's index in its sweep
  Claim claim;
};

struct LeaseStatus {
  bool held = false;              // still running under that claim (renewed)
  bool cancel_requested = false;  // of the unit (a point: of its sweep)
};

// What expire_leases moved.
struct RecoveryReport {
  std::uint64_t jobs_requeued = 0, jobs_abandoned = 0;
  std::uint64_t points_requeued = 0, points_abandoned = 0;
  std::uint64_t studies_requeued = 0, studies_abandoned = 0;
};

}  // namespace floatarm::server::store
