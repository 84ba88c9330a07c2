#pragma once
// The durable store of `floatarm serve` and `floatarm worker` (docs/api.md,
// "Storage"): jobs, sweeps with one row per point, studies with one row per
// evaluation, the processes that run them and their leases. This is the
// interface every storage backend implements (SQLite: sqlite_store.hpp;
// PostgreSQL: postgres_store.hpp); the service and HTTP layers see only this
// header and rows.hpp, never SQL. tests/store runs one contract suite against
// every backend.
//
// The contract every backend keeps:
// - Threads: safe to use from any number of threads at once.
// - Atomicity: every call that writes happens whole or not at all, and a call
//   that returns has made its write durable.
// - Processes: any number of processes on any number of machines may share
//   one store (PostgreSQL; SQLite: processes on one machine sharing a file).
// - States (rows.hpp): a claim moves the oldest queued unit to running under
//   the claiming worker in one atomic step, so two workers never hold the same
//   unit. The claim counts an attempt and takes a lease of
//   StoreOptions::lease_ms, measured by the database's clock (never the
//   caller's), which the holder renews (renew_leases) while it runs.
// - Fencing: finishing and releasing name the Claim (worker and attempt) and
//   change the row only while it is `running` under that same claim, checked
//   in the transaction that writes the outcome. A worker that was paused past
//   its lease and wakes up cannot overwrite the attempt that replaced it, and
//   a unit never ends twice.
// - Leases: a running unit whose lease has passed is queued again with its
//   attempt counted, or failed with the reason once it has had max_attempts
//   (expire_leases, which any process may call at any time; each row moves
//   once).
// - Cancels: a queued unit is cancelled at once; a running one is marked
//   cancel_requested and its worker's finish ends it cancelled (a job drops
//   its outcome; a study's run sees the request and stops); a final one is a
//   conflict and nothing changes.
// - Finished rows are never changed again.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/server/store/rows.hpp"

namespace floatarm::server::store {

class Store {
 public:
  virtual ~Store() = default;

  // Where the data lives, for messages: a file path, or a PostgreSQL URI
  // with any password replaced by "***" (never a secret).
  virtual std::string location() const = 0;
  virtual int schema_version() const = 0;
  // The backend's name: "sqlite" or "postgresql".
  virtual std::string backend() const = 0;
  // The lease a claim takes (StoreOptions::lease_ms).
  virtual TimeMs lease_ms() const = 0;

  // -- processes and leases
  // A process that will claim work announces itself (a new row, or its row
  // again after a reconnect); its heartbeat is stamped with the database's clock.
  virtual void register_process(const ProcessInfo& process) = 0;
  // A clean stop: the row stays (for the API) with stopped_ms set.
  virtual void unregister_process(const std::string& process_id) = 0;
  // The process's heartbeat, and each held unit's lease renewed for another
  // lease_ms, in one transaction. One answer per held unit, in order: whether
  // the claim still holds it (false: its lease passed and it was taken back,
  // or it ended; the caller stops that run and writes nothing) and whether a
  // cancel was requested (seen here by every process that holds a unit of it).
  virtual std::vector<LeaseStatus> renew_leases(const std::string& process_id,
                                                const std::vector<HeldUnit>& held) = 0;
  // Running units whose lease passed (database clock): queued again with the
  // attempt counted, or failed with "lease expired after N attempts (last
  // held by W)" once attempts >= max_attempts; a unit whose cancel was
  // requested ends cancelled instead. Sweeps and studies with nothing left
  // become final. Any process may call it at any time; each row moves once.
  virtual RecoveryReport expire_leases(int max_attempts) = 0;
  // Processes newest first, each with the units it holds now.
  virtual std::vector<ProcessRow> processes(bool include_stopped) = 0;

  // -- waking idle workers
  // Whether another process's submission can wake wait_for_work
  // (PostgreSQL: LISTEN/NOTIFY). Without it, idle workers poll.
  virtual bool notifies() const { return false; }
  // Waits up to `timeout_ms` for work announced by any process (a submission
  // or units queued again by expire_leases); true when some was, or may have
  // been missed (a notification is lost while the listener is disconnected,
  // so a reconnect answers true). Throws when the database cannot be reached;
  // the caller backs off and polls. Without notifications: false at once.
  virtual bool wait_for_work(int timeout_ms) {
    (void)timeout_ms;
    return false;
  }

  // Units waiting: queued jobs + queued points + queued studies.
  virtual std::uint64_t queued_units() = 0;
  virtual std::uint64_t running_units() = 0;

  // Called while the server is idle: memory the store can rebuild on use
  // (page caches, spare connections) is given back. Never loses data.
  virtual void release_idle_memory() {}

  // -- submissions: admit_job, admit_sweep, admit_study
  // Each queues its unit unless the queue would then hold more than
  // `queue_limit` units, counted in the transaction that inserts it, so
  // concurrent submissions cannot pass the limit together. Refused: nothing
  // is written and the id is empty.
  // With a `key` (an Idempotency-Key): if that key was stored less than its
  // ttl_ms ago, its use comes back as `key_used`, nothing is written and the
  // queue is not counted; otherwise the key is stored with the new unit in the
  // same transaction, so of concurrent submissions under one key exactly one
  // inserts and the others get its use. Keys older than ttl_ms are purged then.
  //
  // The stored use of `key` if it is younger than `ttl_ms` (a read).
  virtual std::optional<KeyUse> key_use(const std::string& key, TimeMs ttl_ms) = 0;

  // -- jobs
  virtual Admission admit_job(const std::string& spec_json, std::uint64_t queue_limit,
                              const std::optional<IdempotencyKey>& key = std::nullopt) = 0;
  std::int64_t insert_job(const std::string& spec_json);  // admit_job without a limit
  virtual std::optional<JobRow> claim_job(const std::string& worker) = 0;  // oldest queued, FIFO
  // False (nothing changed) unless the job is running under `claim`. A job
  // whose cancel was requested ends cancelled, its outcome dropped.
  virtual bool finish_job(std::int64_t id, const Claim& claim, const JobOutcome& outcome) = 0;
  virtual std::optional<JobRow> job(std::int64_t id) = 0;
  // Newest first, without result_json.
  virtual PageOf<JobRow> jobs(std::optional<State> state, Page page) = 0;
  virtual std::optional<std::string> job_trajectory(std::int64_t id) = 0;
  virtual CancelResult cancel_job(std::int64_t id) = 0;
  // A job whose run was stopped (a cancel or a clean shutdown): cancelled if
  // its cancel was requested, else back to queued with this attempt not
  // counted (it did not fail). False (nothing changed) unless it is running
  // under `claim`.
  virtual bool release_job(std::int64_t id, const Claim& claim) = 0;

  // -- sweeps (all points inserted in the same transaction as the sweep row,
  // each point a unit of the queue)
  virtual Admission admit_sweep(const std::string& spec_json, const std::vector<NewPoint>& points,
                                std::uint64_t queue_limit,
                                const std::optional<IdempotencyKey>& key = std::nullopt) = 0;
  // admit_sweep without a limit
  std::int64_t insert_sweep(const std::string& spec_json, const std::vector<NewPoint>& points);
  // Sweeps that have queued points and no cancel request, oldest first, with
  // how many are queued.
  virtual std::vector<QueuedSweep> queued_sweeps() = 0;
  std::vector<std::int64_t> sweeps_with_queued_points();  // their ids
  // Up to `limit` of the lowest-index queued points of the sweep, in index
  // order, in one statement (a batch saves round trips); marks the sweep running.
  virtual std::vector<PointRow> claim_points(std::int64_t sweep_id, const std::string& worker,
                                             std::uint64_t limit) = 0;
  std::optional<PointRow> claim_point(std::int64_t sweep_id, const std::string& worker);
  // One transaction for the batch; a point not `running` under `worker` with
  // the outcome's attempt is skipped. Returns how many rows changed. Ends the
  // sweep when nothing is left.
  virtual std::uint64_t finish_points(std::int64_t sweep_id, const std::string& worker,
                                      const std::vector<PointOutcome>& outcomes) = 0;
  virtual std::optional<SweepRow> sweep(std::int64_t id) = 0;
  // Newest first: with study_id 0 the sweeps users submitted, else the
  // evaluation grids of that study (study_sweep).
  virtual PageOf<SweepRow> sweeps(std::optional<State> state, Page page,
                                  std::int64_t study_id) = 0;
  PageOf<SweepRow> sweeps(std::optional<State> state, Page page);  // users' sweeps
  virtual PageOf<PointRow> points(std::int64_t sweep_id, const PointFilter& filter,
                                  Page page) = 0;  // index order
  // Succeeded and failed points, index order, one at a time (a sweep's
  // results can be larger than one wants in memory at once).
  virtual void visit_finished_points(std::int64_t sweep_id,
                                     const std::function<void(const PointRow&)>& visit) = 0;
  std::vector<PointRow> finished_points(std::int64_t sweep_id);  // all of them at once
  // Queued points are cancelled at once, running ones finish; the sweep ends
  // cancelled when none is left running.
  virtual CancelResult cancel_sweep(std::int64_t id) = 0;
  // A point whose run was stopped: cancelled if its sweep's cancel was
  // requested (the sweep ends when none is left running), else back to queued
  // with this attempt not counted. False unless it is running under `claim`.
  virtual bool release_point(std::int64_t sweep_id, std::uint64_t index, const Claim& claim) = 0;

  // -- a study's evaluation grids, run as sweeps by every worker (issue 13 §4)
  // The sweep that runs one evaluation grid of study `study_id`, found by
  // `grid_key` (the caller's digest of `spec_json`) when the study made it
  // before (a resumed study finds the points already done), else inserted
  // with its points queued, in one transaction. Such a sweep is a unit of the
  // queue like any other (any worker claims its points, its leases expire
  // and its cancel works as a sweep's), but it was admitted with its study:
  // it is not counted against a queue limit and sweeps() does not list it.
  // When its study stops (becomes final: finished, cancelled, failed by
  // expire_leases; or is asked to cancel) its sweeps that are not final are
  // cancelled with it, in the same transaction; a grid asked for after that
  // is cancelled at once. Throws std::invalid_argument for a study that does
  // not exist.
  virtual std::int64_t study_sweep(std::int64_t study_id, const std::string& grid_key,
                                   const std::string& spec_json,
                                   const std::vector<NewPoint>& points) = 0;

  // -- studies
  virtual Admission admit_study(const std::string& spec_json, std::uint64_t maxeval,
                                std::uint64_t queue_limit,
                                const std::optional<IdempotencyKey>& key = std::nullopt) = 0;
  // admit_study without a limit
  std::int64_t insert_study(const std::string& spec_json, std::uint64_t maxeval);
  virtual std::optional<StudyRow> claim_study(const std::string& worker) = 0;  // oldest queued
  std::vector<EvaluationRow> evaluations(std::int64_t study_id);  // all, index order
  // `after` < 0: from the start; otherwise index > after.
  virtual std::vector<EvaluationRow> evaluations_after(std::int64_t study_id, std::int64_t after,
                                                       std::uint64_t limit) = 0;
  // Appends (index must be the next one) and updates the study's counters and
  // best in the same transaction. Idempotent for an index already stored.
  // Fenced like finish_study: written only while `claim` holds the study
  // (running, same worker and attempt); false, with nothing written, once its
  // lease was taken back, so a driver that outlived its lease (a pause, a lost
  // database) cannot write beside the one that claimed the study after it.
  virtual bool append_evaluation(std::int64_t study_id, const Claim& claim,
                                 const EvaluationRow& row, std::optional<double> best_objective,
                                 const std::string& best_json) = 0;
  // Drops evaluations with index >= `index`; fenced like append_evaluation.
  virtual bool discard_evaluations_from(std::int64_t study_id, const Claim& claim,
                                        std::uint64_t index) = 0;
  virtual bool finish_study(std::int64_t id, const Claim& claim, const StudyOutcome& outcome) = 0;
  // A study interrupted by a clean shutdown: back to queued with this attempt
  // not counted (it did not fail), its evaluations kept for the resume.
  virtual bool release_study(std::int64_t id, const Claim& claim) = 0;
  virtual bool study_cancel_requested(std::int64_t id) = 0;
  virtual std::optional<StudyRow> study(std::int64_t id) = 0;
  virtual PageOf<StudyRow> studies(std::optional<State> state, Page page) = 0;  // newest first
  virtual CancelResult cancel_study(std::int64_t id) = 0;
};

// What a store is opened with.
struct StoreOptions {
  TimeMs lease_ms = 30000;  // a claim's lease, renewed by renew_leases
};

// What a `--db` value names (store_location.cpp).
struct StoreLocation {
  enum class Kind { SqliteFile, Postgresql };
  Kind kind = Kind::SqliteFile;
  std::string text;      // as given (a PostgreSQL one may hold a password: never print it)
  std::string redacted;  // for messages: any password replaced by "***"
};
// A file path, a postgresql:// or postgres:// URI, or libpq's keyword form
// ("host=db dbname=floatarm"). Any other URI-like value ("mysql://…",
// "postgresql:" without "//", "file:…") throws std::invalid_argument saying
// which forms are accepted, naming the value without its password.
StoreLocation parse_store_location(const std::string& location);
// Whether this build has the PostgreSQL backend.
bool postgresql_supported();

// The store at `location` (parse_store_location): a file path opens (creating
// it if needed) a SQLite file; a PostgreSQL location connects, with a password
// from the location, PGPASSWORD or a passfile (libpq's rules). Migrates to the
// latest schema. Throws std::invalid_argument for a location it refuses and
// std::runtime_error naming the redacted location when it cannot open it.
std::unique_ptr<Store> open_store(const std::string& location, const StoreOptions& options = {});

}  // namespace floatarm::server::store
