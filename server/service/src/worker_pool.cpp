#include "floatarm/server/service/worker_pool.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>

#include "floatarm/server/service/job_runner.hpp"
#include "floatarm/server/service/process_identity.hpp"
#include "floatarm/server/codec/sweep_documents.hpp"
#include "floatarm/server/service/store_grid_runner.hpp"
#include "floatarm/server/service/study_runner.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::server::service {
namespace {

// Idle workers look at the store again this often even without a notify
// (another process may share the store; a cancel may have freed a slot)...
constexpr auto kIdlePoll = std::chrono::milliseconds(200);
// ... or this often when the store announces work itself (LISTEN/NOTIFY), so
// a hundred idle workers cost their database little.
constexpr auto kIdlePollWithNotifications = std::chrono::milliseconds(2000);
// After a store error (the database is away), a worker waits twice as long
// each time, up to this, before it tries again.
constexpr auto kMaxBackOff = std::chrono::milliseconds(5000);

// A third of the lease, so two heartbeats can be missed before it passes;
// at most a second, so a cancel through another process is seen within one.
std::chrono::milliseconds heartbeat_interval(store::TimeMs lease_ms) {
  return std::chrono::milliseconds(std::clamp<store::TimeMs>(lease_ms / 3, 1, 1000));
}

unsigned max_running_studies(unsigned workers) { return workers >= 2 ? workers - 1 : 1; }

// Workers compute for seconds at a time; the HTTP threads answer in
// microseconds. A lower priority for the workers (Linux: per thread) lets a
// request run as soon as it arrives instead of after the workers' time slices,
// which keeps submission latency low while every core simulates.
void lower_worker_priority() {
  constexpr int kWorkerNice = 10;
  setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), kWorkerNice);
}

// A result the store refused (fenced out: the lease had passed and another
// claim holds the unit now), said so an operator sees a worker that stalls.
void refused(const std::string& worker, const char* kind, std::int64_t id) {
  std::fprintf(stderr, "floatarm: %s: the result of %s %lld refused: its lease had passed and it was taken back\n",
               worker.c_str(), kind, static_cast<long long>(id));
}

}  // namespace

WorkerPool::WorkerPool(store::Store& store, const ServiceLimits& limits, SweepGrids& grids)
    : store_(store), limits_(limits), grids_(grids) {}

WorkerPool::~WorkerPool() { stop(); }

void WorkerPool::start(unsigned workers, const store::ProcessInfo& process) {
  process_ = process;
  store_.register_process(process_);
  // Counted first: a worker's rotation reads the count while the others start.
  worker_count_.store(workers);
  heartbeat_ = std::thread([this] { heartbeat_loop(); });
  if (store_.notifies() && workers > 0) listener_ = std::thread([this] { listen_loop(); });
  for (unsigned k = 0; k < workers; ++k) threads_.emplace_back([this, k] { worker_loop(k + 1); });
}

void WorkerPool::heartbeat_loop() {
  const auto interval = heartbeat_interval(store_.lease_ms());
  for (;;) {
    {
      std::unique_lock lock(wake_mutex_);
      if (wake_.wait_for(lock, interval, [&] { return stopping_; })) return;
    }
    try {
      heartbeat_once();
    } catch (const std::exception&) {
      // The database is away: the runs go on; a lease that passes meanwhile
      // is taken back and this run's result refused (store.hpp, fencing).
    }
  }
}

void WorkerPool::listen_loop() {
  auto back_off = kIdlePoll;
  for (;;) {
    {
      std::lock_guard lock(wake_mutex_);
      if (stopping_) return;
    }
    try {
      // Short waits, so a stop is seen within a quarter of a second.
      if (store_.wait_for_work(250)) notify();
      back_off = kIdlePoll;
      continue;
    } catch (const std::exception&) {
      // The database is away: the workers poll (and back off) meanwhile.
    }
    std::unique_lock lock(wake_mutex_);
    if (wake_.wait_for(lock, back_off, [&] { return stopping_; })) return;
    back_off = std::min<std::chrono::milliseconds>(back_off * 2, kMaxBackOff);
  }
}

void WorkerPool::heartbeat_once() {
  const std::vector<RunningUnits::Held> held = running_.held();
  std::vector<store::HeldUnit> units;
  units.reserve(held.size());
  for (const RunningUnits::Held& h : held) units.push_back(h.unit);
  const std::vector<store::LeaseStatus> statuses = store_.renew_leases(process_.id, units);
  for (std::size_t i = 0; i < held.size() && i < statuses.size(); ++i) {
    // Lost (taken back) or cancelled through another process: stop the run.
    if (!statuses[i].held || statuses[i].cancel_requested) held[i].cancel();
  }
  // Any process takes back what a dead one held; each row moves once.
  const store::RecoveryReport expired = store_.expire_leases(limits_.max_attempts);
  if (expired.jobs_requeued + expired.points_requeued + expired.studies_requeued > 0) notify();
}

void WorkerPool::notify() {
  {
    std::lock_guard lock(wake_mutex_);
    ++wake_generation_;
  }
  wake_.notify_all();
}

void WorkerPool::stop() {
  {
    std::lock_guard lock(wake_mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  wake_.notify_all();
  running_.cancel_all();  // a unit registered after this sees stopping_ (stop_if_stopping)
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  if (listener_.joinable()) listener_.join();
  if (heartbeat_.joinable()) {
    heartbeat_.join();
    try {
      store_.unregister_process(process_.id);
    } catch (const std::exception&) {
      // The database is away: the row keeps its last heartbeat.
    }
  }
  worker_count_.store(0);
}

void WorkerPool::cancel_job(std::int64_t job_id) { running_.cancel(UnitKind::Job, job_id); }

void WorkerPool::cancel_sweep(std::int64_t sweep_id) { running_.cancel(UnitKind::Sweep, sweep_id); }

void WorkerPool::cancel_study(std::int64_t study_id) { running_.cancel(UnitKind::Study, study_id); }

void WorkerPool::stop_if_stopping(RunningUnits::Registration& running) {
  std::lock_guard lock(wake_mutex_);
  if (stopping_) running.cancel();
}

void WorkerPool::worker_loop(unsigned number) {
  lower_worker_priority();
  const std::string worker = worker_name(process_, number);
  auto back_off = kIdlePoll;
  for (;;) {
    std::uint64_t generation = 0;
    {
      std::lock_guard lock(wake_mutex_);
      if (stopping_) return;
      generation = wake_generation_;
    }
    bool worked = false;
    bool failed = false;
    try {
      worked = claim_and_run(worker);
    } catch (const std::exception&) {
      // A store error (disk full, I/O, the database away): the row stays as
      // it was; try again later, backing off while the errors go on.
      failed = true;
    }
    if (worked) {
      back_off = kIdlePoll;
      continue;
    }
    const auto idle_poll = store_.notifies() ? kIdlePollWithNotifications : kIdlePoll;
    const auto wait = failed ? back_off : idle_poll;
    back_off = failed ? std::min<std::chrono::milliseconds>(back_off * 2, kMaxBackOff) : kIdlePoll;
    std::unique_lock lock(wake_mutex_);
    wake_.wait_for(lock, wait, [&] { return stopping_ || (!failed && wake_generation_ != generation); });
  }
}

std::vector<WorkerPool::QueueKey> WorkerPool::queues_in_rotation() {
  std::vector<QueueKey> queues = {{0, 0}};
  const std::vector<store::QueuedSweep> sweeps = store_.queued_sweeps();
  for (const store::QueuedSweep& sweep : sweeps) queues.emplace_back(1, sweep.id);
  {
    std::lock_guard lock(rotation_mutex_);
    queued_points_.clear();
    for (const store::QueuedSweep& sweep : sweeps) queued_points_[sweep.id] = sweep.queued;
  }
  {
    std::lock_guard lock(studies_mutex_);
    if (study_slots_taken_ < max_running_studies(workers())) queues.emplace_back(2, 0);
  }
  // Start after the queue served last, wrapping around.
  std::lock_guard lock(rotation_mutex_);
  std::vector<QueueKey> rotation;
  for (const QueueKey& q : queues) {
    if (q > last_served_) rotation.push_back(q);
  }
  for (const QueueKey& q : queues) {
    if (!(q > last_served_)) rotation.push_back(q);
  }
  return rotation;
}

std::uint64_t WorkerPool::point_batch(std::int64_t sweep_id) {
  // A full batch only while the sweep has four of them per worker here: the
  // last points of a sweep spread over every worker instead of waiting in
  // one worker's batch (a 3-point sweep on 2 workers runs 2 at once).
  std::uint64_t queued = 0;
  {
    std::lock_guard lock(rotation_mutex_);
    const auto found = queued_points_.find(sweep_id);
    if (found != queued_points_.end()) queued = found->second;
  }
  const std::uint64_t share = queued / (4 * std::max(1u, workers()));
  return std::clamp<std::uint64_t>(share, 1, std::max<std::uint64_t>(1, limits_.point_batch));
}

bool WorkerPool::claim_and_run(const std::string& worker) {
  for (const QueueKey& queue : queues_in_rotation()) {
    {
      std::lock_guard lock(wake_mutex_);
      if (stopping_) return false;
    }
    if (try_queue(queue, worker)) return true;
  }
  return false;
}

bool WorkerPool::try_queue(const QueueKey& queue, const std::string& worker) {
  const auto [kind, id] = queue;
  auto served = [&] {
    std::lock_guard lock(rotation_mutex_);
    last_served_ = queue;
  };
  if (kind == 0) {
    const std::optional<store::JobRow> job = store_.claim_job(worker);
    if (!job) return false;
    served();
    run_job(*job);
    return true;
  }
  if (kind == 1) {
    const std::vector<store::PointRow> points = store_.claim_points(id, worker, point_batch(id));
    if (points.empty()) return false;
    served();
    run_points(id, points, worker);
    return true;
  }
  // A slot is taken before the claim, so two idle workers cannot both start
  // a study and leave none for jobs and points; it is given back however
  // the claim or the study ends.
  {
    std::lock_guard lock(studies_mutex_);
    if (study_slots_taken_ >= max_running_studies(workers())) return false;
    ++study_slots_taken_;
  }
  struct SlotReturn {
    WorkerPool& pool;
    ~SlotReturn() {
      std::lock_guard lock(pool.studies_mutex_);
      --pool.study_slots_taken_;
    }
  } slot_return{*this};
  const std::optional<store::StudyRow> study = store_.claim_study(worker);
  if (!study) return false;
  served();
  run_study(*study);
  return true;
}

void WorkerPool::run_job(const store::JobRow& job) {
  const store::Claim claim = store::claim_of(job);
  RunningUnits::Registration running(running_, UnitKind::Job, job.id,
                                     store::HeldUnit{store::UnitKind::Job, job.id, 0, claim});
  stop_if_stopping(running);
  // A cancel between the claim and the registration found no token to stop.
  if (const std::optional<store::JobRow> row = store_.job(job.id); row && row->cancel_requested) {
    running.cancel();
  }
  const JobRun run = service::run_job(job.spec_json, limits_, &running.token());
  if (run.stopped) {
    store_.release_job(job.id, claim);  // cancelled if asked, else queued again
    return;
  }
  if (!store_.finish_job(job.id, claim, run.outcome)) refused(claim.worker, "job", job.id);
}

void WorkerPool::run_points(std::int64_t sweep_id, const std::vector<store::PointRow>& points,
                            const std::string& worker) {
  // Every point of the batch is registered (and so renewed by the heartbeat)
  // from its claim on, also while it waits for the ones before it.
  std::vector<std::unique_ptr<RunningUnits::Registration>> running;
  for (const store::PointRow& point : points) {
    running.push_back(std::make_unique<RunningUnits::Registration>(
        running_, UnitKind::Sweep, sweep_id,
        store::HeldUnit{store::UnitKind::Point, sweep_id, point.index, store::claim_of(point)}));
    stop_if_stopping(*running.back());
  }
  std::vector<store::PointOutcome> outcomes;
  std::shared_ptr<const study::SweepGrid> grid;
  std::string error;
  std::optional<store::SweepRow> sweep;
  try {
    sweep = store_.sweep(sweep_id);
  } catch (const std::exception&) {
    // The store is away (a cut connection, a restart): not the points'
    // failure. They go back to the queue, or, if the store cannot take even
    // that, their leases pass and they are queued again.
    for (const store::PointRow& point : points) {
      try {
        store_.release_point(sweep_id, point.index, store::claim_of(point));
      } catch (const std::exception&) {
        break;
      }
    }
    return;
  }
  if (!sweep) return;
  if (sweep->cancel_requested) {  // a cancel before the registration
    for (auto& r : running) r->cancel();
  }
  try {
    grid = grids_.get(sweep_id, sweep->spec_json);
  } catch (const std::exception& e) {
    error = e.what();  // the spec cannot be read: every point fails with why
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const store::PointRow& point = points[k];
    const store::Claim claim = store::claim_of(point);
    store::PointOutcome outcome;
    try {
      if (!grid) throw std::runtime_error(error);
      const study::PointResult result = study::evaluate_point(
          *grid, point.index, nullptr,
          core::RunLimits{&running[k]->token(), limits_.max_simulated_time_s});
      if (result.stopped) {
        store_.release_point(sweep_id, point.index, claim);  // cancelled if asked, else queued
        continue;
      }
      outcome = codec::point_outcome(result);
    } catch (const std::exception& e) {
      outcome = store::PointOutcome{};
      outcome.index = point.index;
      outcome.state = store::State::Failed;
      outcome.error = e.what();
    }
    outcome.attempt = claim.attempt;
    outcomes.push_back(std::move(outcome));
  }
  // One transaction for the batch's results.
  if (outcomes.empty()) return;
  const std::uint64_t written = store_.finish_points(sweep_id, worker, outcomes);
  if (written < outcomes.size()) {
    // Fenced out (store.hpp): their leases passed while this process was
    // paused or away, and another claim holds them now. Said once per batch,
    // so an operator can see a worker that stalls past its lease.
    std::fprintf(stderr,
                 "floatarm: %s: %zu of %zu results of sweep %lld refused: their leases had passed "
                 "and the points were taken back\n",
                 worker.c_str(), outcomes.size() - static_cast<std::size_t>(written), outcomes.size(),
                 static_cast<long long>(sweep_id));
  }
}

void WorkerPool::run_study(const store::StudyRow& study) {
  const store::Claim claim = store::claim_of(study);
  StudyRun run;
  {
    RunningUnits::Registration running(running_, UnitKind::Study, study.id,
                                       store::HeldUnit{store::UnitKind::Study, study.id, 0, claim});
    stop_if_stopping(running);
    if (store_.study_cancel_requested(study.id)) running.cancel();
    // Each evaluation's grid is a sweep of the study that every worker helps
    // with; this one runs its points too, under the study's worker name.
    StoreGridRunner grids(
        store_, study.id,
        [&](std::int64_t sweep_id) {
          const std::vector<store::PointRow> points =
              store_.claim_points(sweep_id, claim.worker, point_batch(sweep_id));
          if (points.empty()) return false;
          run_points(sweep_id, points, claim.worker);
          return true;
        },
        [this] { notify(); }, [&running] { running.cancel(); });
    run = run_stored_study(store_, study, grids, running.token());
  }
  if (run.interrupted) {
    store_.release_study(study.id, claim);
    return;
  }
  if (!store_.finish_study(study.id, claim, run.outcome)) refused(claim.worker, "study", study.id);
}

}  // namespace floatarm::server::service
