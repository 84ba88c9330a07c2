#pragma once
// The worker threads of `floatarm serve`. Each worker claims one unit at a
// time from the store (a job, a sweep point or a whole study), runs it and
// writes its outcome; nothing is handed out in memory, so what a crash
// interrupts is still a `running` row that the next start puts back.
//
// Fairness: the queues are served in rotation, one unit each: the job queue
// (FIFO), then each sweep with queued points (oldest first), then the study
// queue, then around again. A 100 000-point sweep therefore delays a single
// job by one point, not by the sweep. Studies are long (minutes), so at most
// workers − 1 of them run at once when there are two workers or more: one
// worker always stays for jobs and points.
//
// Stops: every running unit has a stop token (running_units.hpp) that its
// scenarios read between control periods. A cancel of a running job or sweep
// stops its runs and the store ends them cancelled; a shutdown stops every
// run and puts what it interrupted back in the queue, the attempt not counted
// (Store::release_job, release_point, release_study), so the next start runs
// it again.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "floatarm/server/service/running_units.hpp"
#include "floatarm/server/service/service_limits.hpp"
#include "floatarm/server/service/sweep_grids.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::service {

class WorkerPool {
 public:
  WorkerPool(store::Store& store, const ServiceLimits& limits, SweepGrids& grids);
  ~WorkerPool();  // stop()

  void start(unsigned workers);
  void notify();  // new work was queued
  // Stops claiming and stops every running unit within milliseconds: jobs
  // and points go back to the queue, studies keep their evaluations and
  // resume at the next start. Joins.
  void stop();

  // A user's cancel of a running unit (its row already says so): its runs stop.
  void cancel_job(std::int64_t job_id);
  void cancel_sweep(std::int64_t sweep_id);
  void cancel_study(std::int64_t study_id);
  // Threads started (0 before start and after stop); safe from any thread.
  unsigned workers() const { return worker_count_.load(); }

 private:
  // A queue in the rotation: (0, 0) jobs, (1, sweep id) a sweep, (2, 0) studies.
  using QueueKey = std::tuple<int, std::int64_t>;

  void worker_loop(unsigned number);
  bool claim_and_run(const std::string& worker);  // false when nothing was claimed
  std::vector<QueueKey> queues_in_rotation();
  bool try_queue(const QueueKey& queue, const std::string& worker);
  void run_job(const store::JobRow& job, const std::string& worker);
  void run_point(std::int64_t sweep_id, const store::PointRow& point, const std::string& worker);
  void run_study(const store::StudyRow& study, const std::string& worker);
  // After a unit is registered: a stop that came before it reaches it too.
  void stop_if_stopping(RunningUnits::Registration& running);

  store::Store& store_;
  const ServiceLimits& limits_;
  SweepGrids& grids_;
  std::vector<std::thread> threads_;  // touched by start() and stop() only
  std::atomic<unsigned> worker_count_{0};

  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::uint64_t wake_generation_ = 0;

  std::mutex rotation_mutex_;
  QueueKey last_served_{-1, 0};

  RunningUnits running_;

  std::mutex studies_mutex_;
  unsigned study_slots_taken_ = 0;  // studies claimed or being claimed
};

}  // namespace floatarm::server::service
