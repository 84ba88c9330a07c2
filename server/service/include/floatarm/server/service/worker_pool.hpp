#pragma once
// The worker threads of `floatarm serve` and `floatarm worker`. Each worker
// claims one unit at a time from the store (a job, a sweep point or a whole
// study), runs it and writes its outcome; nothing is handed out in memory.
// A worker that claims a study drives its optimiser; each grid it asks for is
// a sweep of the study (store_grid_runner.hpp) whose points every worker of
// every process claims in the rotation below, the driver included.
//
// Leases (store.hpp): every claim holds a lease that this pool's heartbeat
// thread renews for all its running units in one call, every third of the
// lease (at most every second, so a cancel made through another process
// reaches a run here within a second). What a crash or a hang interrupts is
// a `running` row whose lease passes; the heartbeat of any process sharing
// the store then takes it back (expire_leases), the attempt counted. A run
// whose lease was taken back is stopped and writes nothing (its claim is
// fenced out anyway).
//
// Waking: a submission in this process wakes its idle workers at once
// (notify); one in another process reaches them through the store's
// notifications (PostgreSQL's LISTEN/NOTIFY, a listener thread here) or the
// workers' polling, every 200 ms without notifications, every 2 s with them
// (a notification is lost while disconnected: polling stays as the fallback).
//
// Batches: a worker claims up to ServiceLimits::point_batch points of a sweep
// in one statement and writes their results in one transaction (the store's
// cost per point falls with the batch; docs/benchmarks.md, "Issue 13"), while
// the sweep has four batches per worker queued; its last points go one at a
// time, so they spread over every worker.
//
// Fairness: the queues are served in rotation, one unit each: the job queue
// (FIFO), then each sweep with queued points (oldest first), then the study
// queue, then around again. A 100 000-point sweep therefore delays a single
// job by one batch of points, not by the sweep. Studies are long (minutes), so at most
// workers − 1 of them are driven at once when there are two workers or more:
// one worker always stays for jobs and points (its studies' points among them).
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

  // Registers `process` with the store, starts its heartbeat and `workers`
  // worker threads (0: a front end only; it still heartbeats and expires
  // the leases of dead processes).
  void start(unsigned workers, const store::ProcessInfo& process);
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
  void heartbeat_loop();
  void listen_loop();  // wakes idle workers on the store's notifications
  void heartbeat_once();
  bool claim_and_run(const std::string& worker);  // false when nothing was claimed
  std::vector<QueueKey> queues_in_rotation();
  bool try_queue(const QueueKey& queue, const std::string& worker);
  std::uint64_t point_batch(std::int64_t sweep_id);  // how many points to claim at once
  void run_job(const store::JobRow& job);  // under the claim the row carries
  // A batch of claimed points of one sweep, run in index order, their results
  // written in one transaction.
  void run_points(std::int64_t sweep_id, const std::vector<store::PointRow>& points,
                  const std::string& worker);
  void run_study(const store::StudyRow& study);
  // After a unit is registered: a stop that came before it reaches it too.
  void stop_if_stopping(RunningUnits::Registration& running);

  store::Store& store_;
  const ServiceLimits& limits_;
  SweepGrids& grids_;
  std::vector<std::thread> threads_;  // touched by start() and stop() only
  std::thread heartbeat_;
  std::thread listener_;
  store::ProcessInfo process_;
  std::atomic<unsigned> worker_count_{0};

  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::uint64_t wake_generation_ = 0;

  std::mutex rotation_mutex_;
  QueueKey last_served_{-1, 0};
  std::map<std::int64_t, std::uint64_t> queued_points_;  // by sweep, at the last rotation

  RunningUnits running_;

  std::mutex studies_mutex_;
  unsigned study_slots_taken_ = 0;  // studies claimed or being claimed
};

}  // namespace floatarm::server::service
