#pragma once
// The SQLite backend of the store (store.hpp has the contract): one file in
// WAL mode (readers never wait for the writer), a pooled connection per
// calling thread, every write inside an IMMEDIATE transaction. The frequent
// small writes (submitting a job, claiming and finishing jobs and points) are
// group-committed: the store's writer thread puts the ones that arrive
// together into one transaction, each in its own savepoint, and each call
// returns once its transaction is committed (src/sqlite/group_commit.hpp).

#include <memory>
#include <string>

#include "floatarm/server/store/store.hpp"

namespace floatarm::server::store {

class SqliteStore final : public Store {
 public:
  // Opens (creating the file and its folder if needed) and migrates to the
  // latest schema version. Throws std::runtime_error naming the file.
  explicit SqliteStore(std::string path, const StoreOptions& options = {});
  ~SqliteStore() override;
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  const std::string& path() const;
  std::string location() const override;
  int schema_version() const override;

  std::string backend() const override;
  TimeMs lease_ms() const override;

  void register_process(const ProcessInfo& process) override;
  void unregister_process(const std::string& process_id) override;
  std::vector<LeaseStatus> renew_leases(const std::string& process_id,
                                        const std::vector<HeldUnit>& held) override;
  RecoveryReport expire_leases(int max_attempts) override;
  std::vector<ProcessRow> processes(bool include_stopped) override;

  std::uint64_t queued_units() override;
  std::uint64_t running_units() override;
  void release_idle_memory() override;

  std::optional<KeyUse> key_use(const std::string& key, TimeMs ttl_ms) override;

  Admission admit_job(const std::string& spec_json, std::uint64_t queue_limit,
                      const std::optional<IdempotencyKey>& key = std::nullopt) override;
  std::optional<JobRow> claim_job(const std::string& worker) override;
  bool finish_job(std::int64_t id, const Claim& claim, const JobOutcome& outcome) override;
  std::optional<JobRow> job(std::int64_t id) override;
  PageOf<JobRow> jobs(std::optional<State> state, Page page) override;
  std::optional<std::string> job_trajectory(std::int64_t id) override;
  CancelResult cancel_job(std::int64_t id) override;
  bool release_job(std::int64_t id, const Claim& claim) override;

  Admission admit_sweep(const std::string& spec_json, const std::vector<NewPoint>& points,
                        std::uint64_t queue_limit,
                        const std::optional<IdempotencyKey>& key = std::nullopt) override;
  std::vector<QueuedSweep> queued_sweeps() override;
  std::vector<PointRow> claim_points(std::int64_t sweep_id, const std::string& worker,
                                     std::uint64_t limit) override;
  std::uint64_t finish_points(std::int64_t sweep_id, const std::string& worker,
                              const std::vector<PointOutcome>& outcomes) override;
  std::optional<SweepRow> sweep(std::int64_t id) override;
  using Store::sweeps;
  PageOf<SweepRow> sweeps(std::optional<State> state, Page page, std::int64_t study_id) override;
  PageOf<PointRow> points(std::int64_t sweep_id, const PointFilter& filter, Page page) override;
  void visit_finished_points(std::int64_t sweep_id,
                             const std::function<void(const PointRow&)>& visit) override;
  CancelResult cancel_sweep(std::int64_t id) override;
  bool release_point(std::int64_t sweep_id, std::uint64_t index, const Claim& claim) override;
  std::int64_t study_sweep(std::int64_t study_id, const std::string& grid_key,
                           const std::string& spec_json,
                           const std::vector<NewPoint>& points) override;

  Admission admit_study(const std::string& spec_json, std::uint64_t maxeval,
                        std::uint64_t queue_limit,
                        const std::optional<IdempotencyKey>& key = std::nullopt) override;
  std::optional<StudyRow> claim_study(const std::string& worker) override;
  std::vector<EvaluationRow> evaluations_after(std::int64_t study_id, std::int64_t after,
                                               std::uint64_t limit) override;
  bool append_evaluation(std::int64_t study_id, const Claim& claim, const EvaluationRow& row,
                         std::optional<double> best_objective,
                         const std::string& best_json) override;
  bool discard_evaluations_from(std::int64_t study_id, const Claim& claim,
                                std::uint64_t index) override;
  bool finish_study(std::int64_t id, const Claim& claim, const StudyOutcome& outcome) override;
  bool release_study(std::int64_t id, const Claim& claim) override;
  bool study_cancel_requested(std::int64_t id) override;
  std::optional<StudyRow> study(std::int64_t id) override;
  PageOf<StudyRow> studies(std::optional<State> state, Page page) override;
  CancelResult cancel_study(std::int64_t id) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floatarm::server::store
