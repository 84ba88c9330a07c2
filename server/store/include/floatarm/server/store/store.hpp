#pragma once
// The durable store of `floatarm serve` (docs/api.md, "Storage"): jobs, sweeps
// with one row per point, studies with one row per evaluation, in one SQLite
// file. Every SQL statement of the server is in server/store/src; nothing
// above this header sees SQL, and this layer knows no JSON schema (specs and
// results pass through as text the codec wrote).
//
// Threads: a Store is safe to use from any number of threads at once. Each
// calling thread is given its own connection from a pool; the file is in WAL
// mode (readers never wait for the writer) with a busy timeout, and every
// write happens whole or not at all, inside an IMMEDIATE transaction. The
// frequent small writes (submitting a job, claiming and finishing jobs and
// points) are group-committed: the store's writer thread puts the ones that
// arrive together into one transaction, each in its own savepoint, and each
// call returns once its transaction is committed (src/group_commit.hpp).
//
// States: queued -> running -> succeeded | failed | cancelled. A claim is one
// atomic UPDATE ... RETURNING, so two workers never hold the same row. Results
// are written idempotently: finishing a row that is no longer `running` under
// that worker changes nothing (a worker that lost its row after a restart
// cannot overwrite the new attempt, and a point never ends twice).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace floatarm::server::store {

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

// ---------------------------------------------------------------- jobs
struct JobRow {
  std::int64_t id = 0;
  State state = State::Queued;
  std::string spec_json;
  TimeMs created_ms = 0, started_ms = 0, finished_ms = 0;
  int attempts = 0;    // claims so far
  std::string worker;  // who holds or last held it ("" before the first claim)
  bool cancel_requested = false;
  std::string error;         // failed: why
  std::string error_field;   // failed with a SpecError: its field
  std::string summary_json;  // succeeded: short summary (list views); "" otherwise
  std::string result_json;   // succeeded: the full result without trajectory
};

struct JobOutcome {
  State state = State::Succeeded;  // Succeeded or Failed
  std::string error, error_field;
  std::string summary_json, result_json;
  std::string trajectory_json;  // stored in its own table; "" = none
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
};

// What a sweep point is, known at submission (filter columns).
struct NewPoint {
  std::uint64_t index = 0;
  double mass_ratio = 0.0;
  double target_x_m = 0.0, target_y_m = 0.0, target_z_m = 0.0;
  int schedule_index = -1;  // into axes.schedules; -1 = the base schedule
};

// The summary of a finished point: enough to rebuild the study layer's
// aggregates (errors after each movement, termination, indices).
struct PointSummary {
  std::string termination;     // core::to_string(Termination), "" when failed
  double final_error_m = 0.0;  // may be NaN/inf (stored as NULL, read back as NaN)
  std::string errors_cm_json;  // JSON array: error after each movement, cm (NaN -> null)
  std::string movements_json;  // JSON array of per-movement details the aggregates need
  int servos = 0;
  int num_updates = 0;
  double energy_J = 0.0;
  double wall_time_s = 0.0;
  bool cached = false;
};

struct PointRow {
  std::int64_t sweep_id = 0;
  std::uint64_t index = 0;
  State state = State::Queued;
  int attempts = 0;
  std::string worker;
  NewPoint point;
  std::string error, error_field;  // failed
  PointSummary summary;            // succeeded
  TimeMs started_ms = 0, finished_ms = 0;
};

struct PointOutcome {
  std::uint64_t index = 0;
  State state = State::Succeeded;  // Succeeded or Failed
  std::string error, error_field;
  PointSummary summary;
};

struct PointFilter {
  std::optional<State> state;
  std::optional<double> mass_ratio;  // matched within 1e-9 relative
  std::optional<double> target_x_m;  // matched within 1e-9 m
  std::optional<double> target_y_m;
  std::optional<int> schedule_index;
};

// ---------------------------------------------------------------- studies
struct StudyRow {
  std::int64_t id = 0;
  State state = State::Queued;
  std::string spec_json;
  TimeMs created_ms = 0, started_ms = 0, finished_ms = 0;
  int attempts = 0;
  std::string worker;
  bool cancel_requested = false;
  std::uint64_t evaluations = 0;  // rows in its evaluation table
  std::uint64_t maxeval = 0;      // from the spec, for progress
  std::optional<double> best_objective;
  std::string best_json;    // the best evaluation so far, "" = none
  std::string result_json;  // once finished
  std::string error, error_field;
};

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

struct StudyOutcome {
  State state = State::Succeeded;  // Succeeded, Failed or Cancelled
  std::string result_json;
  std::string error, error_field;
};

// ---------------------------------------------------------------- recovery
struct RecoveryReport {
  std::uint64_t jobs_requeued = 0, jobs_abandoned = 0;
  std::uint64_t points_requeued = 0, points_abandoned = 0;
  std::uint64_t studies_requeued = 0, studies_abandoned = 0;
};

struct Admission {
  std::optional<std::int64_t> id;  // empty: refused, the queue is full
  std::uint64_t queued = 0;        // units queued when it was decided
};

struct CancelResult {
  bool found = false;
  State state = State::Queued;  // the state after the call
  bool conflict = false;        // it had already finished: nothing changed
};

class Store {
 public:
  // Opens (creating the file and its folder if needed) and migrates to the
  // latest schema version. Throws std::runtime_error naming the file.
  explicit Store(std::string path);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const;
  int schema_version() const;

  // Rows left `running` by a process that stopped: queued again (the attempt
  // stays counted), or failed with "abandoned after N attempts" once
  // attempts >= max_attempts. Sweeps and studies with nothing left become final.
  RecoveryReport recover(int max_attempts);

  // Units waiting: queued jobs + queued points + queued studies.
  std::uint64_t queued_units();
  std::uint64_t running_units();

  // -- jobs
  std::int64_t insert_job(const std::string& spec_json);
  // As insert_job, unless `queue_limit` units are queued already: counted in
  // the same transaction, so concurrent submissions cannot pass the limit
  // together. Refused: nothing is written and the id is empty.
  Admission admit_job(const std::string& spec_json, std::uint64_t queue_limit);
  std::optional<JobRow> claim_job(const std::string& worker);  // oldest queued, FIFO
  // False (nothing changed) unless the job is running under `worker`. A job
  // whose cancel was requested ends cancelled, its outcome dropped.
  bool finish_job(std::int64_t id, const std::string& worker, const JobOutcome& outcome);
  std::optional<JobRow> job(std::int64_t id);
  PageOf<JobRow> jobs(std::optional<State> state, Page page);  // newest first, no result_json
  std::optional<std::string> job_trajectory(std::int64_t id);
  CancelResult cancel_job(std::int64_t id);

  // -- sweeps (all points inserted in the same transaction as the sweep row)
  std::int64_t insert_sweep(const std::string& spec_json, const std::vector<NewPoint>& points);
  // Sweeps that have queued points and no cancel request, oldest first.
  std::vector<std::int64_t> sweeps_with_queued_points();
  // The lowest-index queued point of the sweep; marks the sweep running.
  std::optional<PointRow> claim_point(std::int64_t sweep_id, const std::string& worker);
  // One transaction for the batch; a point not `running` under `worker` is
  // skipped. Returns how many rows changed. Ends the sweep when nothing is left.
  std::uint64_t finish_points(std::int64_t sweep_id, const std::string& worker,
                              const std::vector<PointOutcome>& outcomes);
  std::optional<SweepRow> sweep(std::int64_t id);
  PageOf<SweepRow> sweeps(std::optional<State> state, Page page);  // newest first
  PageOf<PointRow> points(std::int64_t sweep_id, const PointFilter& filter,
                          Page page);                            // index order
  std::vector<PointRow> finished_points(std::int64_t sweep_id);  // succeeded + failed, index order
  CancelResult cancel_sweep(std::int64_t id);

  // -- studies
  std::int64_t insert_study(const std::string& spec_json, std::uint64_t maxeval);
  std::optional<StudyRow> claim_study(const std::string& worker);  // oldest queued
  std::vector<EvaluationRow> evaluations(std::int64_t study_id);   // index order
  // `after` < 0: from the start; otherwise index > after.
  std::vector<EvaluationRow> evaluations_after(std::int64_t study_id, std::int64_t after,
                                               std::uint64_t limit);
  // Appends (index must be the next one) and updates the study's counters and
  // best in the same transaction. Idempotent for an index already stored.
  void append_evaluation(std::int64_t study_id, const EvaluationRow& row,
                         std::optional<double> best_objective, const std::string& best_json);
  void discard_evaluations_from(std::int64_t study_id, std::uint64_t index);
  bool finish_study(std::int64_t id, const std::string& worker, const StudyOutcome& outcome);
  // A study interrupted by a clean shutdown: back to queued with this attempt
  // not counted (it did not fail), its evaluations kept for the resume.
  bool release_study(std::int64_t id, const std::string& worker);
  bool study_cancel_requested(std::int64_t id);
  std::optional<StudyRow> study(std::int64_t id);
  PageOf<StudyRow> studies(std::optional<State> state, Page page);  // newest first
  CancelResult cancel_study(std::int64_t id);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floatarm::server::store
