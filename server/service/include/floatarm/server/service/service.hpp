#pragma once
// What `floatarm serve` does, without HTTP: submissions decoded by the
// codec (the CLI's) and written to the store before they are acknowledged,
// reads of jobs, sweeps, studies and their results as JSON, cancels, and the
// heuristic's formulas. Every failure is a ServiceError naming its field.
// Thread-safe: the HTTP layer calls it from many threads at once.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/service/service_limits.hpp"
#include "floatarm/server/service/aggregates_cache.hpp"
#include "floatarm/server/service/sweep_grids.hpp"
#include "floatarm/server/service/worker_pool.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::service {

struct Submitted {
  std::int64_t id = 0;
  codec::Json body;  // {"id", "state", "url", ...}
  std::string location;
};

class Service {
 public:
  Service(store::Store& store, ServiceLimits limits);
  ~Service();  // stop()

  // Puts rows a previous process left running back in the queue, then starts the workers.
  store::RecoveryReport start();
  void stop();

  Submitted submit_job(std::string_view body);
  Submitted submit_sweep(std::string_view body);
  Submitted submit_study(std::string_view body);

  codec::Json health();
  codec::Json job(std::int64_t id);
  codec::Json jobs(std::optional<store::State> state, store::Page page);
  codec::Json job_trajectory(std::int64_t id);
  std::string job_trajectory_csv(std::int64_t id);
  codec::Json cancel_job(std::int64_t id);

  codec::Json sweep(std::int64_t id);
  codec::Json sweeps(std::optional<store::State> state, store::Page page);
  codec::Json sweep_results(std::int64_t id, const store::PointFilter& filter, store::Page page);
  std::string sweep_results_csv(std::int64_t id, const store::PointFilter& filter, store::Page page);
  codec::Json cancel_sweep(std::int64_t id);

  codec::Json study(std::int64_t id);
  codec::Json studies(std::optional<store::State> state, store::Page page);
  codec::Json study_evaluations(std::int64_t id, std::int64_t after, std::uint64_t limit);
  codec::Json cancel_study(std::int64_t id);

  codec::Json heuristics(std::string_view body) const;

  const ServiceLimits& limits() const { return limits_; }

 private:
  void check_queue_room(std::uint64_t units);

  store::Store& store_;
  ServiceLimits limits_;
  SweepGrids grids_;
  AggregatesCache aggregates_;
  WorkerPool pool_;
};

}  // namespace floatarm::server::service
