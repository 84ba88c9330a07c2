#pragma once
// What `floatarm serve` does, without HTTP: submissions decoded by the
// codec (the CLI's) and written to the store before they are acknowledged,
// reads of jobs, sweeps, studies and their results, cancels, and the
// heuristic's formulas. It returns the store's rows and the codec's resource
// structs; the codec writes them as documents (codec/api_documents.hpp).
// Every failure is a ServiceError naming its field. Thread-safe: the HTTP
// layer calls it from many threads at once.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "floatarm/server/codec/heuristics_documents.hpp"
#include "floatarm/server/codec/resources.hpp"
#include "floatarm/server/service/aggregates_cache.hpp"
#include "floatarm/server/service/service_limits.hpp"
#include "floatarm/server/service/sweep_grids.hpp"
#include "floatarm/server/service/worker_pool.hpp"
#include "floatarm/server/store/store.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::service {

class Service {
 public:
  Service(store::Store& store, ServiceLimits limits);
  ~Service();  // stop()

  // Takes back what processes that died left running past their leases,
  // registers this process (`role`: "serve" or "worker") and starts its
  // heartbeat and workers (ServiceLimits::workers; 0 runs none).
  store::RecoveryReport start(const std::string& role = "serve");
  void stop();
  // While no request arrives: the store's rebuildable memory goes back.
  void release_idle_memory();

  // With an Idempotency-Key (docs/api.md, "Idempotent submissions"): a
  // retry of the same request under the key returns the first one's resource
  // marked `replayed` and creates nothing; the key used for another request
  // (another body or kind) is Invalid; a malformed key is Malformed. Both name
  // the header.
  using Key = std::optional<std::string_view>;
  codec::Submitted submit_job(std::string_view body, Key idempotency_key = std::nullopt);
  codec::Submitted submit_sweep(std::string_view body, Key idempotency_key = std::nullopt);
  codec::Submitted submit_study(std::string_view body, Key idempotency_key = std::nullopt);
  // What the study would cost, checked as submit_study checks it (the same
  // errors), without admitting it (docs/api.md, POST /api/v1/studies/cost).
  codec::StudyCost study_cost(std::string_view body) const;

  codec::Health health();
  store::JobRow job(std::int64_t id);
  store::PageOf<store::JobRow> jobs(std::optional<store::State> state, store::Page page);
  // The stored trajectory document (codec::encode_trajectory) of a succeeded job.
  std::string job_trajectory(std::int64_t id);
  store::JobRow cancel_job(std::int64_t id);

  codec::SweepDetail sweep(std::int64_t id);
  // Users' sweeps, or with `study` that study's evaluation grids (422 below 1).
  store::PageOf<store::SweepRow> sweeps(std::optional<store::State> state, store::Page page,
                                        std::optional<std::int64_t> study = std::nullopt);
  codec::SweepResults sweep_results(std::int64_t id, const store::PointFilter& filter,
                                    store::Page page);
  store::SweepRow cancel_sweep(std::int64_t id);

  store::StudyRow study(std::int64_t id);
  store::PageOf<store::StudyRow> studies(std::optional<store::State> state, store::Page page);
  codec::StudyEvaluations study_evaluations(std::int64_t id, std::int64_t after,
                                            std::uint64_t limit);
  store::StudyRow cancel_study(std::int64_t id);

  codec::HeuristicsAnswer heuristics(std::string_view body) const;
  // What a study may fit and run (the study tables).
  codec::CoefficientTables coefficient_tables() const;

  const ServiceLimits& limits() const { return limits_; }
  // This process as the store knows it (after start).
  const store::ProcessInfo& process() const { return process_; }
  // The processes sharing the store, newest first, with what each holds.
  std::vector<store::ProcessRow> processes(bool include_stopped);
  // The store's backend ("sqlite", "postgresql") and lease.
  std::string store_backend() const { return store_.backend(); }
  store::TimeMs lease_ms() const { return store_.lease_ms(); }

 private:
  // A study document decoded and checked against the server's limits.
  study::StudySpec checked_study(std::string_view body) const;
  // The submission an admission made: its resource, the replay of the key's
  // earlier use, or QueueFull for `units`.
  codec::Submitted admitted(const store::Admission& admission,
                            const std::optional<store::IdempotencyKey>& key,
                            const std::string& collection, std::uint64_t units,
                            std::optional<std::uint64_t> total_points = std::nullopt);

  store::Store& store_;
  ServiceLimits limits_;
  store::ProcessInfo process_;
  SweepGrids grids_;
  AggregatesCache aggregates_;
  WorkerPool pool_;
};

}  // namespace floatarm::server::service
