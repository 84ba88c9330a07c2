// Many processes on one store (issue 13 §6), SQLite and PostgreSQL in the
// same run, so their ratio holds on a shared machine:
// - BM_StoreCostPerPoint/<backend>/<batch>: what the store costs one worker
//   per sweep point, without the scenario: a claim of `batch` points and
//   their fenced finish in one transaction, and the heartbeat (a renewal of
//   what the worker holds) as often as a worker sends one: once a second,
//   which at kScenarioMs a point is once every kPointsPerHeartbeat points.
//   Counter us_per_point. Target: under 2 % of one default scenario.
// - BM_DefaultScenario: one point of the same sweep run (study::evaluate_point),
//   what that 2 % is of. Counter ms_per_point.
// - BM_WorkerProcesses/<backend>/<n>: n `floatarm worker --threads 1`
//   processes (the built binary) drain a sweep of the default scenario
//   submitted through the service; timed from the submission to the sweep's
//   end. Counter points_per_s.
// PostgreSQL is a throwaway server of the tests' harness
// (tests/support/postgres_server.hpp: its own folder, a Unix socket, fsync
// off as in CI; a production server with fsync on pays a WAL flush per commit);
// SQLite is a file in a temporary folder. docs/benchmarks.md, "Issue 13",
// has the figures and the projection of how many workers one PostgreSQL
// server feeds.

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "floatarm/server/codec/sweep_documents.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/store/store.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "postgres_server.hpp"
#include "temp_folder.hpp"

extern char** environ;

namespace floatarm::bench {
namespace {

using server::store::Claim;
using server::store::HeldUnit;
using server::store::NewPoint;
using server::store::PointOutcome;
using server::store::State;
using server::store::Store;

enum Backend { kSqlite = 0, kPostgresql = 1 };
const char* backend_name(int backend) { return backend == kSqlite ? "sqlite" : "postgresql"; }

// The default scenario (the paper's arm and movement) over a grid of targets
// and two mass ratios: 2 x 17 x 17 = 578 points.
constexpr const char* kSweep = R"({
  "base": {},
  "axes": {"mass_ratios": [3, 10],
           "targets": {"x_m": {"from": -2, "to": 2, "step": 0.25},
                       "y_m": {"from": -2, "to": 2, "step": 0.25}}}
})";

floatarm::testing::TempFolder& folder() {
  static floatarm::testing::TempFolder instance("floatarm-scale-bench");
  return instance;
}

// The tests' throwaway server, or the one FLOATARM_TEST_POSTGRES names (a
// conninfo: measure against a production-like server with fsync on).
floatarm::testing::PostgresServer& postgres() {
  std::string why_not;
  floatarm::testing::PostgresServer* server = floatarm::testing::shared_postgres(&why_not);
  if (server == nullptr) throw std::runtime_error("no PostgreSQL for the benchmark: " + why_not);
  return *server;
}

// A new, empty store of `backend`: its location.
std::string fresh_location(int backend) {
  static int count = 0;
  ++count;
  if (backend == kSqlite) return folder().file("scale-" + std::to_string(count) + ".db");
  return postgres().uri(postgres().create_database("scale_bench_" + std::to_string(count)));
}

std::vector<NewPoint> points(std::uint64_t n) {
  std::vector<NewPoint> out(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    out[i].index = i;
    out[i].mass_ratio = 3.0;
  }
  return out;
}

// A result document the size of a real one (about 1 KB).
const std::string& result_text() {
  static const std::string text = "{\"termination\":\"converged\",\"final_error_m\":0.001,\"movements\":[" +
                                  std::string(900, ' ') + "]}";
  return text;
}

// The issue's figure for one default scenario (BM_DefaultScenario measures
// it: 5.3 ms here); the smaller, the more heartbeats per point are counted.
constexpr double kScenarioMs = 4.0;
constexpr std::uint64_t kPointsPerHeartbeat = static_cast<std::uint64_t>(1000.0 / kScenarioMs);

void BM_StoreCostPerPoint(benchmark::State& state) {
  const int backend = static_cast<int>(state.range(0));
  const auto batch = static_cast<std::uint64_t>(state.range(1));
  const std::unique_ptr<Store> store = server::store::open_store(fresh_location(backend));
  const std::string worker = "bench/1/1#1";
  std::uint64_t done = 0;
  std::uint64_t since_heartbeat = 0;
  std::int64_t sweep = store->insert_sweep("{}", points(200000));
  for (auto _ : state) {
    std::vector<server::store::PointRow> claimed = store->claim_points(sweep, worker, batch);
    if (claimed.size() < batch) {
      state.PauseTiming();
      sweep = store->insert_sweep("{}", points(200000));
      state.ResumeTiming();
      continue;
    }
    std::vector<HeldUnit> held;
    std::vector<PointOutcome> outcomes;
    for (const auto& point : claimed) {
      held.push_back(HeldUnit{server::store::UnitKind::Point, sweep, point.index, server::store::claim_of(point)});
      PointOutcome outcome;
      outcome.index = point.index;
      outcome.attempt = point.attempts;
      outcome.state = State::Succeeded;
      outcome.result_json = result_text();
      outcome.wall_time_s = 0.004;
      outcomes.push_back(std::move(outcome));
    }
    since_heartbeat += claimed.size();
    if (since_heartbeat >= kPointsPerHeartbeat) {
      store->renew_leases("bench/1/1", held);
      since_heartbeat = 0;
    }
    done += store->finish_points(sweep, worker, outcomes);
  }
  // A rate of done / 1e6 per second, inverted: microseconds per point.
  state.counters["us_per_point"] = benchmark::Counter(
      static_cast<double>(done) / 1e6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(backend_name(backend)) + ", batch " + std::to_string(batch));
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
}

void BM_DefaultScenario(benchmark::State& state) {
  const study::SweepGrid grid(server::codec::decode_sweep_submission(kSweep, 1000000));
  std::uint64_t index = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(study::evaluate_point(grid, index, nullptr, core::RunLimits{}));
    index = (index + 1) % grid.size();
  }
  state.SetItemsProcessed(state.iterations());
}

// `floatarm worker --db LOCATION --threads 1`, killed with SIGTERM at the end.
class WorkerProcess {
 public:
  explicit WorkerProcess(const std::string& location) {
    std::vector<std::string> args = {FLOATARM_CLI_PATH, "worker", "--db", location, "--threads", "1"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const int failed = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (failed != 0) throw std::runtime_error("cannot start floatarm worker");
  }
  ~WorkerProcess() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

 private:
  pid_t pid_ = -1;
};

void BM_WorkerProcesses(benchmark::State& state) {
  const int backend = static_cast<int>(state.range(0));
  const int processes = static_cast<int>(state.range(1));
  const std::string location = fresh_location(backend);
  const std::unique_ptr<Store> store = server::store::open_store(location);
  server::service::ServiceLimits limits;
  limits.workers = 0;  // this process only submits; the workers are processes
  server::service::Service service(*store, limits);
  std::vector<std::unique_ptr<WorkerProcess>> workers;
  for (int k = 0; k < processes; ++k) workers.push_back(std::make_unique<WorkerProcess>(location));
  // Every worker has registered (it claims from then on).
  while (store->processes(false).size() < static_cast<std::size_t>(processes)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::uint64_t points_done = 0;
  for (auto _ : state) {
    const auto submitted = service.submit_sweep(kSweep);
    const std::int64_t id = submitted.id;
    for (;;) {
      const auto sweep = store->sweep(id);
      if (sweep && server::store::is_final(sweep->state)) {
        points_done += sweep->counts.succeeded + sweep->counts.failed;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points_done), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(backend_name(backend)) + ", " + std::to_string(processes) + " worker processes");
}

BENCHMARK(BM_DefaultScenario)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_StoreCostPerPoint)
    ->ArgsProduct({{kSqlite, kPostgresql}, {1, 4, 16, 64}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_WorkerProcesses)
    ->ArgsProduct({{kSqlite, kPostgresql}, {1, 2, 4}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace
}  // namespace floatarm::bench

BENCHMARK_MAIN();
