#pragma once
// The durable store of `floatarm serve` (docs/api.md, "Storage"): jobs, sweeps
// with one row per point, studies with one row per evaluation. This is the
// interface every storage backend implements (SQLite today: sqlite_store.hpp);
// the service and HTTP layers see only this header and rows.hpp, never SQL.
//
// The contract every backend keeps:
// - Threads: safe to use from any number of threads at once.
// - Atomicity: every call that writes happens whole or not at all, and a call
//   that returns has made its write durable.
// - States (rows.hpp): a claim moves the oldest queued unit to running under
//   the claiming worker in one atomic step, so two workers never hold the same
//   unit. Finishing is idempotent: a unit that is no longer `running` under
//   that worker is not changed (a worker that lost its unit after a restart
//   cannot overwrite the new attempt, and a point never ends twice).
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

  // Where the data lives, for messages (a file path).
  virtual std::string location() const = 0;
  virtual int schema_version() const = 0;

  // Rows left `running` by a process that stopped: queued again (the attempt
  // stays counted), or failed with "abandoned after N attempts" once
  // attempts >= max_attempts. Sweeps and studies with nothing left become final.
  virtual RecoveryReport recover(int max_attempts) = 0;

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
  // False (nothing changed) unless the job is running under `worker`. A job
  // whose cancel was requested ends cancelled, its outcome dropped.
  virtual bool finish_job(std::int64_t id, const std::string& worker,
                          const JobOutcome& outcome) = 0;
  virtual std::optional<JobRow> job(std::int64_t id) = 0;
  // Newest first, without result_json.
  virtual PageOf<JobRow> jobs(std::optional<State> state, Page page) = 0;
  virtual std::optional<std::string> job_trajectory(std::int64_t id) = 0;
  virtual CancelResult cancel_job(std::int64_t id) = 0;
  // A job whose run was stopped (a cancel or a clean shutdown): cancelled if
  // its cancel was requested, else back to queued with this attempt not
  // counted (it did not fail). False (nothing changed) unless it is running
  // under `worker`.
  virtual bool release_job(std::int64_t id, const std::string& worker) = 0;

  // -- sweeps (all points inserted in the same transaction as the sweep row,
  // each point a unit of the queue)
  virtual Admission admit_sweep(const std::string& spec_json, const std::vector<NewPoint>& points,
                                std::uint64_t queue_limit,
                                const std::optional<IdempotencyKey>& key = std::nullopt) = 0;
  // admit_sweep without a limit
  std::int64_t insert_sweep(const std::string& spec_json, const std::vector<NewPoint>& points);
  // Sweeps that have queued points and no cancel request, oldest first.
  virtual std::vector<std::int64_t> sweeps_with_queued_points() = 0;
  // The lowest-index queued point of the sweep; marks the sweep running.
  virtual std::optional<PointRow> claim_point(std::int64_t sweep_id,
                                              const std::string& worker) = 0;
  // One transaction for the batch; a point not `running` under `worker` is
  // skipped. Returns how many rows changed. Ends the sweep when nothing is left.
  virtual std::uint64_t finish_points(std::int64_t sweep_id, const std::string& worker,
                                      const std::vector<PointOutcome>& outcomes) = 0;
  virtual std::optional<SweepRow> sweep(std::int64_t id) = 0;
  virtual PageOf<SweepRow> sweeps(std::optional<State> state, Page page) = 0;  // newest first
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
  // with this attempt not counted. False unless it is running under `worker`.
  virtual bool release_point(std::int64_t sweep_id, std::uint64_t index,
                             const std::string& worker) = 0;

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
  virtual void append_evaluation(std::int64_t study_id, const EvaluationRow& row,
                                 std::optional<double> best_objective,
                                 const std::string& best_json) = 0;
  virtual void discard_evaluations_from(std::int64_t study_id, std::uint64_t index) = 0;
  virtual bool finish_study(std::int64_t id, const std::string& worker,
                            const StudyOutcome& outcome) = 0;
  // A study interrupted by a clean shutdown: back to queued with this attempt
  // not counted (it did not fail), its evaluations kept for the resume.
  virtual bool release_study(std::int64_t id, const std::string& worker) = 0;
  virtual bool study_cancel_requested(std::int64_t id) = 0;
  virtual std::optional<StudyRow> study(std::int64_t id) = 0;
  virtual PageOf<StudyRow> studies(std::optional<State> state, Page page) = 0;  // newest first
  virtual CancelResult cancel_study(std::int64_t id) = 0;
};

// The store at `location`: a file path opens (creating it if needed) a SQLite
// file. Throws std::runtime_error naming the location.
std::unique_ptr<Store> open_store(const std::string& location);

}  // namespace floatarm::server::store
