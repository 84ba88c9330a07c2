// Forward dynamics per call: floatarm's forward_dynamics beside MuJoCo's
// mj_forward on the same models in the same binary (MuJoCo copies built by
// tests/mujoco/mujoco_reference.hpp, which the cross-check tests prove give the
// same accelerations). Models:
//   - the paper's planar system (2 revolute links, R_M = 3), floatarm with the
//     default Automatic algebra (planar) and, for information, Algebra::Spatial;
//   - a spatial 6-DOF base with a 6-link arm (revolute and prismatic joints).
// Each benchmark cycles through the same pool of 64 random states (q, v, τ), so
// neither side is timed on one state sitting warm in the caches. After the runs
// the program prints MuJoCo/floatarm time ratios against the targets in
// docs/benchmarks.md (planar ≥ 10×, spatial ≥ 2×).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <vector>

#include "../tests/support/random_models.hpp"
#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/paper_system.hpp"
#include "support/summary_reporter.hpp"

#ifdef FLOATARM_WITH_MUJOCO
#include "../tests/mujoco/mujoco_reference.hpp"
#endif

namespace floatarm::bench {
namespace {

using core::VecX;

constexpr std::size_t kPoolSize = 64;

struct State {
  VecX q, v, torque;
};

std::vector<State> state_pool(const core::RobotModel& model, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<State> pool;
  for (std::size_t k = 0; k < kPoolSize; ++k) {
    State s;
    s.q = testing::random_configuration(rng, model);
    s.v = testing::random_vector(rng, model.nv(), 1.0);
    s.torque.resize(model.num_links());
    for (int i = 0; i < model.num_links(); ++i) {
      s.torque(i) =
          testing::uniform(rng, -2, 2) * model.nominal_joint_inertia()[static_cast<std::size_t>(i)];
    }
    pool.push_back(s);
  }
  return pool;
}

// One model with its state pool, built once for all benchmarks.
struct Fixture {
  explicit Fixture(const core::ModelSpec& spec, std::uint64_t seed)
      : model(spec), pool(state_pool(model, seed)) {}
  core::RobotModel model;
  std::vector<State> pool;
};

const Fixture& paper_system() {
  static const Fixture fixture(core::paper_model_spec(core::kPaperMassRatio), 1);
  return fixture;
}

const Fixture& spatial_six_links() {
  static const Fixture fixture = [] {
    std::mt19937_64 rng(2);
    return Fixture(testing::random_spatial_spec(rng, 6, 3.0), 3);
  }();
  return fixture;
}

void floatarm_forward_dynamics(benchmark::State& bench, const Fixture& f, core::Algebra algebra) {
  core::Workspace ws(f.model);
  std::size_t k = 0;
  for (auto _ : bench) {
    const State& s = f.pool[k];
    k = (k + 1) % kPoolSize;
    const VecX& qacc = core::forward_dynamics(f.model, ws, s.q, s.v, s.torque, algebra);
    benchmark::DoNotOptimize(qacc.data());
    benchmark::ClobberMemory();
  }
}

void BM_PaperPlanar_Floatarm(benchmark::State& bench) {
  floatarm_forward_dynamics(bench, paper_system(), core::Algebra::Automatic);
}
void BM_PaperPlanar_FloatarmSpatialAlgebra(benchmark::State& bench) {
  floatarm_forward_dynamics(bench, paper_system(), core::Algebra::Spatial);
}
void BM_Spatial6Links_Floatarm(benchmark::State& bench) {
  floatarm_forward_dynamics(bench, spatial_six_links(), core::Algebra::Automatic);
}
BENCHMARK(BM_PaperPlanar_Floatarm);
BENCHMARK(BM_PaperPlanar_FloatarmSpatialAlgebra);
BENCHMARK(BM_Spatial6Links_Floatarm);

#ifdef FLOATARM_WITH_MUJOCO
// mj_forward from a pool state: copying qpos, qvel and qfrc_applied in is part
// of the timed call, as reading q, v and τ is part of floatarm's.
void mujoco_forward(benchmark::State& bench, const Fixture& f) {
  const testing::MujocoModel mj(f.model.spec());
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  std::vector<VecX> applied;
  for (const State& s : f.pool) {
    VecX a = VecX::Zero(f.model.nv());
    a.tail(f.model.num_links()) = s.torque;
    applied.push_back(a);
  }
  std::size_t k = 0;
  for (auto _ : bench) {
    const State& s = f.pool[k];
    mju_copy(d->qpos, s.q.data(), m->nq);
    mju_copy(d->qvel, s.v.data(), m->nv);
    mju_copy(d->qfrc_applied, applied[k].data(), m->nv);
    k = (k + 1) % kPoolSize;
    mj_forward(m, d);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
}

void BM_PaperPlanar_MujocoForward(benchmark::State& bench) {
  mujoco_forward(bench, paper_system());
}
void BM_Spatial6Links_MujocoForward(benchmark::State& bench) {
  mujoco_forward(bench, spatial_six_links());
}
BENCHMARK(BM_PaperPlanar_MujocoForward);
BENCHMARK(BM_Spatial6Links_MujocoForward);
#endif

void print_summary(std::FILE* out, const TimeRecorder& times) {
  std::fprintf(
      out,
      "\nSummary (median CPU time per call; ratio = MuJoCo / floatarm, > 1: floatarm faster)\n");
  struct Line {
    const char* what;
    const char* floatarm;
    const char* mujoco;
    double target;  // 0: for information
  };
  const Line lines[] = {
      {"paper planar system, Automatic algebra", "BM_PaperPlanar_Floatarm",
       "BM_PaperPlanar_MujocoForward", 10.0},
      {"paper planar system, Spatial algebra", "BM_PaperPlanar_FloatarmSpatialAlgebra",
       "BM_PaperPlanar_MujocoForward", 0.0},
      {"spatial base + 6 links", "BM_Spatial6Links_Floatarm", "BM_Spatial6Links_MujocoForward",
       2.0},
  };
  for (const Line& line : lines) {
    const double ours = times.nanoseconds(line.floatarm), theirs = times.nanoseconds(line.mujoco);
    if (ours <= 0.0) continue;
    if (theirs <= 0.0) {
      std::fprintf(out, "  %-40s floatarm %8.1f ns  (mj_forward not run)\n", line.what, ours);
      continue;
    }
    const double ratio = theirs / ours;
    std::fprintf(out, "  %-40s floatarm %8.1f ns  mj_forward %8.1f ns  ratio %5.2fx", line.what,
                 ours, theirs, ratio);
    if (line.target > 0.0) {
      std::fprintf(out, "  target >= %.0fx: %s", line.target,
                   ratio >= line.target ? "met" : "MISSED");
    }
    std::fprintf(out, "\n");
  }
}

}  // namespace
}  // namespace floatarm::bench

int main(int argc, char** argv) {
  floatarm::bench::TimeRecorder times;
  auto reporter = floatarm::bench::make_reporter(argc, argv, times);
  std::FILE* summary = floatarm::bench::summary_stream(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks(reporter.get());
  floatarm::bench::print_summary(summary, times);
  benchmark::Shutdown();
  return 0;
}
