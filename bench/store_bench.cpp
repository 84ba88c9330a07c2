// The SQLite store of `floatarm serve` (issue 5, "Durability"):
// - finish_points throughput: a worker's batch of results in one transaction
//   (claims are made first, outside the timing); target >= 50 000 rows/s;
// - points(): one page of 100 plus the filtered total over a sweep of
//   100 000 stored points, by filter; target < 20 ms per query;
// - queued_units() (the queue limit, counted on every submission); target < 1 ms;
// - insert_job from 1, 8 and 32 threads (group commit);
// - insert_sweep of 100 000 points (every point a row before the 202);
// - reading and decoding the stored results of 60 000 finished points (what
//   a sweep's aggregates read).
// Files live in a fresh folder under the system temporary directory, removed
// at exit. Wall-clock time (the work is SQLite's I/O as much as CPU).

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "floatarm/server/codec/scenario_documents.hpp"
#include "floatarm/server/store/sqlite_store.hpp"

namespace floatarm::bench {
namespace {

using server::store::NewPoint;
using server::store::Page;
using server::store::PointFilter;
using server::store::PointOutcome;
using server::store::State;
using server::store::SqliteStore;

class BenchFolder {
 public:
  BenchFolder() {
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ =
        std::filesystem::temp_directory_path() / ("floatarm-store-bench-" + std::to_string(stamp));
    std::filesystem::create_directories(path_);
  }
  ~BenchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

BenchFolder& folder() {
  static BenchFolder instance;
  return instance;
}

// 10 mass ratios x 20 x 20 targets x 25 schedules = 100 000 points, the
// server's --max-sweep-points.
constexpr int kMassRatios = 10, kTargetsX = 20, kTargetsY = 20, kSchedules = 25;

double mass_ratio_of(int i) { return 1.0 + 2.5 * i; }
double target_x_of(int i) { return -1.0 + 0.1 * i; }
double target_y_of(int i) { return -1.0 + 0.1 * i; }

std::vector<NewPoint> grid_100k() {
  std::vector<NewPoint> points;
  points.reserve(kMassRatios * kTargetsX * kTargetsY * kSchedules);
  for (int s = 0; s < kSchedules; ++s) {
    for (int m = 0; m < kMassRatios; ++m) {
      for (int x = 0; x < kTargetsX; ++x) {
        for (int y = 0; y < kTargetsY; ++y) {
          NewPoint point;
          point.index = points.size();
          point.mass_ratio = mass_ratio_of(m);
          point.target_x_m = target_x_of(x);
          point.target_y_m = target_y_of(y);
          point.schedule_index = s - 1;
          points.push_back(point);
        }
      }
    }
  }
  return points;
}

// A point's stored result as the codec writes it (a scenario result without
// trajectory, compact): two movements of a paper-default run with their
// update instants, about 1.2 kB, the size the workers write.
std::string result_document() {
  std::ostringstream out;
  out << R"({"termination":"reached","termination_movement":1,"message":"",)"
      << R"("errors_cm":[18.177073290027863,0.38999746427776816],"final_error_m":0.003899974642777682,)"
      << R"("servos":1,"num_updates":21,"energy_J":24.458732623678177,)"
      << R"("base":{"final_displacement_m":0.575086847254375,"max_displacement_m":0.575086847254375,)"
      << R"("final_rotation_rad":1.668599860889731,"max_rotation_rad":1.668599860889731,)"
      << R"("peak_linear_acceleration_m_s2":0.1329364922873935,)"
      << R"("peak_angular_acceleration_rad_s2":0.19730605231921966},"simulated_time_s":36.0,)"
      << R"("movements":[)";
  out.precision(17);
  for (int m = 0; m < 2; ++m) {
    const int updates = m == 0 ? 12 : 9;
    out << (m ? "," : "") << R"({"index":)" << m << R"(,"servo":)" << (m ? "true" : "false")
        << R"(,"start_time_s":)" << 30 * m << R"(,"duration_s":30.0,"completed":true,)"
        << R"("error_m":0.18177073290027865,"error_cm":18.177073290027863,"eoc":false,)"
        << R"("delta_e_percent":74.99999999999999,"num_updates":)" << updates
        << R"(,"update_times_s":[)";
    for (int u = 0; u < updates; ++u) out << (u ? "," : "") << 17.935 + 0.9 * u + 30.0 * m;
    out << R"(],"energy_J":23.96153414863655})";
  }
  out << "]}";
  return out.str();
}

PointOutcome outcome_for(std::uint64_t index) {
  PointOutcome outcome;
  outcome.index = index;
  outcome.attempt = 1;  // each point is claimed once
  if (index % 10 == 9) {
    outcome.state = State::Failed;
    outcome.error = "inverse kinematics failed: target out of reach";
    outcome.error_field = "axes.targets";
    return outcome;
  }
  outcome.state = State::Succeeded;
  outcome.result_json = result_document();
  outcome.wall_time_s = 0.012;
  return outcome;
}

// ---------------------------------------------------------------- finish_points
void BM_FinishPoints(benchmark::State& state) {
  const auto batch_size = static_cast<std::size_t>(state.range(0));
  SqliteStore store(folder().file("finish-" + std::to_string(batch_size) + ".db"));
  const auto points = grid_100k();
  // A multiple of every batch size, so a batch never spans two sweeps.
  const std::vector<NewPoint> chunk(points.begin(), points.begin() + 256 * 80);
  std::int64_t sweep = store.insert_sweep("{}", chunk);
  std::vector<PointOutcome> batch;
  for (auto _ : state) {
    state.PauseTiming();
    batch.clear();
    while (batch.size() < batch_size) {
      auto claimed = store.claim_point(sweep, "bench-worker");
      if (!claimed) {
        sweep = store.insert_sweep("{}", chunk);
        continue;
      }
      batch.push_back(outcome_for(claimed->index));
    }
    state.ResumeTiming();
    const auto changed = store.finish_points(sweep, "bench-worker", batch);
    if (changed != batch.size()) {
      state.SkipWithError("a claimed point did not finish");
      break;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(batch_size));
}
BENCHMARK(BM_FinishPoints)->Arg(64)->Arg(256)->UseRealTime()->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------- points()
// One sweep of 100 000 points; the first 60 000 claimed and finished (a tenth
// of them failed), so state filters split the rows.
struct QuerySweep {
  std::unique_ptr<SqliteStore> store;
  std::int64_t sweep = 0;
};

QuerySweep& query_sweep() {
  static QuerySweep instance = [] {
    QuerySweep q;
    q.store = std::make_unique<SqliteStore>(folder().file("query.db"));
    q.sweep = q.store->insert_sweep("{}", grid_100k());
    std::vector<PointOutcome> batch;
    for (int i = 0; i < 60000; ++i) {
      const auto claimed = q.store->claim_point(q.sweep, "bench-worker");
      batch.push_back(outcome_for(claimed->index));
      if (batch.size() == 256) {
        q.store->finish_points(q.sweep, "bench-worker", batch);
        batch.clear();
      }
    }
    q.store->finish_points(q.sweep, "bench-worker", batch);
    return q;
  }();
  return instance;
}

// ---------------------------------------------------------------- aggregates' input
// What a sweep's aggregates read (service/src/aggregates_cache.cpp): every
// finished point of the sweep above (60 000, a tenth failed), each succeeded
// one's stored result decoded back into a core::ScenarioResult by the codec.
void BM_DecodeFinishedPoints(benchmark::State& state) {
  QuerySweep& q = query_sweep();
  std::uint64_t points = 0;
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    points = 0;
    q.store->visit_finished_points(q.sweep, [&](const server::store::PointRow& row) {
      ++points;
      if (row.state == State::Succeeded) {
        checksum += server::codec::decode_scenario_result(row.result_json).energy_J;
      }
    });
  }
  benchmark::DoNotOptimize(checksum);
  state.counters["points"] = static_cast<double>(points);
  const double elapsed_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  state.counters["us_per_point"] =
      elapsed_us / (static_cast<double>(points) * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_DecodeFinishedPoints)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);

PointFilter filter(std::optional<State> state, std::optional<double> mass_ratio,
                   std::optional<double> target_x_m, std::optional<double> target_y_m,
                   std::optional<int> schedule_index) {
  PointFilter f;
  f.state = state;
  f.mass_ratio = mass_ratio;
  f.target_x_m = target_x_m;
  f.target_y_m = target_y_m;
  f.schedule_index = schedule_index;
  return f;
}

void run_query(benchmark::State& state, const PointFilter& filter, std::uint64_t offset) {
  auto& q = query_sweep();
  std::uint64_t total = 0, rows = 0;
  for (auto _ : state) {
    const auto page = q.store->points(q.sweep, filter, Page{100, offset});
    total = page.total;
    rows = page.items.size();
    benchmark::DoNotOptimize(page.items.data());
  }
  state.counters["total"] = static_cast<double>(total);
  state.counters["page_rows"] = static_cast<double>(rows);
}

void BM_PointsQuery_NoFilter_DeepOffset(benchmark::State& state) {
  run_query(state, PointFilter{}, 50000);
}
void BM_PointsQuery_State(benchmark::State& state) {
  run_query(state, filter(State::Succeeded, {}, {}, {}, {}), 0);
}
void BM_PointsQuery_StateAndMassRatio(benchmark::State& state) {
  run_query(state, filter(State::Succeeded, mass_ratio_of(3), {}, {}, {}), 0);
}
void BM_PointsQuery_StateAndMassRatio_LastPage(benchmark::State& state) {
  run_query(state, filter(State::Succeeded, mass_ratio_of(3), {}, {}, {}), 5300);
}
void BM_PointsQuery_MassRatio(benchmark::State& state) {
  run_query(state, filter({}, mass_ratio_of(7), {}, {}, {}), 0);
}
void BM_PointsQuery_TargetXY(benchmark::State& state) {
  run_query(state, filter({}, {}, target_x_of(4), target_y_of(11), {}), 0);
}
void BM_PointsQuery_TargetY(benchmark::State& state) {
  run_query(state, filter({}, {}, {}, target_y_of(11), {}), 0);
}
void BM_PointsQuery_Schedule(benchmark::State& state) {
  run_query(state, filter({}, {}, {}, {}, 12), 0);
}
void BM_PointsQuery_Queued_Schedule(benchmark::State& state) {
  run_query(state, filter(State::Queued, {}, {}, {}, 20), 0);
}
void BM_PointsQuery_AllFilters(benchmark::State& state) {
  run_query(state, filter(State::Succeeded, mass_ratio_of(2), target_x_of(5), target_y_of(6), 3),
            0);
}
void BM_PointsQuery_NoMatch(benchmark::State& state) {
  run_query(state, filter(State::Failed, 999.0, {}, {}, {}), 0);
}
BENCHMARK(BM_PointsQuery_NoFilter_DeepOffset)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_State)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_StateAndMassRatio)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_StateAndMassRatio_LastPage)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_MassRatio)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_TargetXY)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_TargetY)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_Schedule)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_Queued_Schedule)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_AllFilters)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointsQuery_NoMatch)->UseRealTime()->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- queued_units()
// The queue limit, counted on every submission (for a job inside its insert
// transaction, see BM_InsertJob): on the 100 000-point sweep,
// 40 000 of its points still queued.
void BM_QueuedUnits(benchmark::State& state) {
  auto& q = query_sweep();
  std::uint64_t queued = 0;
  for (auto _ : state) queued = q.store->queued_units();
  state.counters["queued"] = static_cast<double>(queued);
}
BENCHMARK(BM_QueuedUnits)->UseRealTime()->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------- insert_job
// Job submissions from 1, 8 and 32 threads at once, each row a 1.7 KB spec as
// the API stores it. Concurrent submissions share a transaction (group
// commit, server/store/src/group_commit.hpp); jobs_per_s is the rate of all
// threads together.
SqliteStore& jobs_store() {
  static SqliteStore store(folder().file("jobs.db"));
  return store;
}
void BM_InsertJob(benchmark::State& state) {
  SqliteStore& store = jobs_store();
  const std::string spec(1744, 'x');
  for (auto _ : state) benchmark::DoNotOptimize(store.insert_job(spec));
  state.counters["jobs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InsertJob)->Threads(1)->Threads(8)->Threads(32)->UseRealTime()->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------- insert_sweep
void BM_InsertSweep100k(benchmark::State& state) {
  SqliteStore store(folder().file("insert.db"));
  const auto points = grid_100k();
  for (auto _ : state) {
    benchmark::DoNotOptimize(store.insert_sweep("{}", points));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(points.size()));
}
BENCHMARK(BM_InsertSweep100k)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace floatarm::bench

BENCHMARK_MAIN();
