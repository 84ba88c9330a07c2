// HTTP job submissions (issue 5 §6): a real `floatarm serve` (the built
// binary, started by the API tests' harness on an ephemeral port with a
// temporary database, 2 workers), and 32 concurrent clients each POSTing
// scenario jobs to /api/v1/jobs. Each POST is timed from the call to the 202
// (the job is a row before the 202 goes out, so this includes the SQLite
// commit). Counters: submissions per second over the batch's wall time, the
// latency median, p99 and max in ms of the accepted ones, and the number not
// accepted (the summary says why: a status, or httplib's error such as
// "Read" when the connection closed without an answer). Target: p99 under
// 10 ms.
//
// Two client styles: a new connection per request (httplib's default) and
// keep-alive connections, opened before the clock starts. The submitted jobs
// run on the server's workers meanwhile (a 5 s movement, about 1 ms each), as
// they would in use; each benchmark starts once every server has run the jobs
// of the previous ones, and its 4 iterations follow each other without a pause.
//
// Options after the benchmark's own: --api_bench_jobs_per_client=N (default
// 100); --api_bench_reference=PATH, another `floatarm` binary (for example the
// previous commit's) run through the same benchmarks right after each one of
// the built binary, so the summary gives their ratio from the same minutes of
// a shared machine.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../tests/api/server_process.hpp"
#include "support/summary_reporter.hpp"

namespace floatarm::bench {
namespace {

using apitest::Api;
using apitest::Clock;
using apitest::Reply;
using apitest::ServerOptions;
using apitest::ServerProcess;
using apitest::TempDir;

constexpr int kClients = 32;  // the issue's figure; a 1-client run gives the uncontended latency
constexpr double kTargetP99Ms = 10.0;
int jobs_per_client = 100;

constexpr const char* kJob = R"({"movement_time_s": 5, "servoing": {"max_servos": 0}})";

std::string reference_binary;  // empty: the built binary only

struct Server {
  TempDir dir{"floatarm_api_bench"};
  ServerProcess process;
  explicit Server(const std::string& binary)
      : process(binary, dir / "floatarm.db", ServerOptions{}) {
    process.start();
  }
  ~Server() { process.stop(); }
};

std::map<std::string, std::unique_ptr<Server>>& servers() {
  static std::map<std::string, std::unique_ptr<Server>> instances;
  return instances;
}

// Waits (at most 5 min) until the server's workers have run every job
// submitted so far, so that no benchmark starts against another one's backlog.
void wait_until_idle(Server& s) {
  Api api(s.process.host(), s.process.port());
  const auto deadline = Clock::now() + std::chrono::minutes(5);
  while (Clock::now() < deadline) {
    const Reply health = api.get("/api/v1/health");
    if (health.status == 200) {
      const auto queue = health.json().at("queue");
      if (queue.at("queued") == 0 && queue.at("running") == 0) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// One server per binary, started on first use and kept for all benchmarks;
// every server is idle when this returns.
Server& server(const std::string& binary) {
  auto& slot = servers()[binary];
  if (!slot) slot = std::make_unique<Server>(binary);
  for (auto& [path, other] : servers()) wait_until_idle(*other);
  return *slot;
}

double percentile(std::vector<double> v, double p) {  // numpy's default (linear)
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(h);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Totals {
  std::vector<double> latencies_ms;
  double wall_s = 0;
  long long submitted = 0;
  long long refused = 0;
};
std::map<std::string, long long>& failure_kinds() {
  static std::map<std::string, long long> kinds;
  return kinds;
}
std::map<std::string, Totals>& totals() {
  static std::map<std::string, Totals> t;
  return t;
}

std::string style_name(int clients_count, bool keep_alive) {
  return std::to_string(clients_count) + (clients_count == 1 ? " client, " : " clients, ") +
         (keep_alive ? "keep-alive" : "connection per request");
}

void submit_jobs(benchmark::State& state, int clients_count, bool keep_alive, bool reference) {
  Server& s = server(reference ? reference_binary : std::string(FLOATARM_CLI_PATH));
  std::vector<double> all;
  long long refused = 0;
  double wall = 0;
  for (auto _ : state) {
    const auto n_clients = static_cast<std::size_t>(clients_count);
    std::vector<std::vector<double>> latencies(n_clients);
    std::vector<std::map<std::string, long long>> failures(n_clients);
    std::vector<std::thread> clients;
    std::atomic<int> ready{0};
    std::atomic<bool> go{false};
    for (int c = 0; c < clients_count; ++c) {
      clients.emplace_back([&, c] {
        httplib::Client client(s.process.host(), s.process.port());
        client.set_keep_alive(keep_alive);
        client.set_tcp_nodelay(true);  // as curl and browsers do: no Nagle wait on the body
        client.set_connection_timeout(5, 0);
        client.set_read_timeout(30, 0);
        // A keep-alive client opens its connection before the clock starts,
        // as a session would once; the connection-per-request style pays
        // the connect on every submission, timed.
        if (keep_alive) client.Get("/api/v1/health");
        ready.fetch_add(1);
        go.wait(false);  // blocked, not spinning: the 2 cores stay with the server
        for (int j = 0; j < jobs_per_client; ++j) {
          const auto t0 = Clock::now();
          const httplib::Result r = client.Post("/api/v1/jobs", kJob, "application/json");
          const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
          if (r && r->status == 202) {
            latencies[static_cast<std::size_t>(c)].push_back(ms);
          } else {  // by status, or by httplib's error when there was no response
            ++failures[static_cast<std::size_t>(c)]
                      [r ? std::to_string(r->status) : httplib::to_string(r.error())];
          }
        }
      });
    }
    while (ready.load() < clients_count) std::this_thread::yield();
    const auto start = Clock::now();
    go.store(true);
    go.notify_all();
    for (std::thread& t : clients) t.join();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(seconds);
    wall += seconds;
    for (const auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
    for (const auto& f : failures) {
      for (const auto& [why, count] : f) {
        refused += count;
        failure_kinds()[why] += count;
      }
    }
  }
  if (all.empty()) {
    state.SkipWithError("no submission succeeded");
    return;
  }
  const auto n = static_cast<double>(all.size());
  state.counters["submissions_per_s"] = benchmark::Counter(n / wall);
  state.counters["p50_ms"] = benchmark::Counter(percentile(all, 0.5));
  state.counters["p99_ms"] = benchmark::Counter(percentile(all, 0.99));
  state.counters["max_ms"] = benchmark::Counter(percentile(all, 1.0));
  state.counters["refused"] = benchmark::Counter(static_cast<double>(refused));
  Totals& t = totals()[style_name(clients_count, keep_alive) + (reference ? ", reference" : "")];
  t.latencies_ms.insert(t.latencies_ms.end(), all.begin(), all.end());
  t.wall_s += wall;
  t.submitted += static_cast<long long>(all.size());
  t.refused += refused;
}

void print_summary(std::FILE* out) {
  std::fprintf(out,
               "\nSummary (%d jobs per client per iteration, 2 workers; target for %d clients)\n",
               jobs_per_client, kClients);
  for (const auto& [name, t] : totals()) {
    const double p99 = percentile(t.latencies_ms, 0.99);
    std::fprintf(out,
                 "  %-36s %6lld submitted %4lld refused  %8.0f /s  median %6.2f ms  p99 %6.2f ms"
                 "  max %7.2f ms  target p99 < %.0f ms: %s\n",
                 name.c_str(), t.submitted, t.refused, static_cast<double>(t.submitted) / t.wall_s,
                 percentile(t.latencies_ms, 0.5), p99, percentile(t.latencies_ms, 1.0),
                 kTargetP99Ms, p99 < kTargetP99Ms ? "met" : "MISSED");
  }
  for (const auto& [name, t] : totals()) {
    const auto reference = totals().find(name + ", reference");
    if (reference == totals().end()) continue;
    const Totals& r = reference->second;
    std::fprintf(out,
                 "  %-36s throughput x%.2f, median x%.2f, p99 x%.2f faster than the reference\n",
                 name.c_str(),
                 (static_cast<double>(t.submitted) / t.wall_s) /
                     (static_cast<double>(r.submitted) / r.wall_s),
                 percentile(r.latencies_ms, 0.5) / percentile(t.latencies_ms, 0.5),
                 percentile(r.latencies_ms, 0.99) / percentile(t.latencies_ms, 0.99));
  }
  for (const auto& [why, count] : failure_kinds()) {
    std::fprintf(out, "  not accepted: %lld x %s\n", count, why.c_str());
  }
}

}  // namespace
}  // namespace floatarm::bench

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string prefix = "--api_bench_jobs_per_client=";
    const std::string reference = "--api_bench_reference=";
    if (arg.rfind(prefix, 0) == 0) {
      floatarm::bench::jobs_per_client = std::max(1, std::atoi(arg.c_str() + prefix.size()));
    } else if (arg.rfind(reference, 0) == 0) {
      floatarm::bench::reference_binary = arg.substr(reference.size());
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  floatarm::bench::TimeRecorder times;  // unused: timed by wall clock
  auto reporter = floatarm::bench::make_reporter(count, args.data(), times);
  std::FILE* summary = floatarm::bench::summary_stream(count, args.data());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  const auto add = [](const std::string& name, int clients, bool keep_alive) {
    for (const bool reference : {false, true}) {
      if (reference && floatarm::bench::reference_binary.empty()) continue;
      benchmark::RegisterBenchmark((name + (reference ? "_Reference" : "")).c_str(),
                                   floatarm::bench::submit_jobs, clients, keep_alive, reference)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(4);
    }
  };
  add("BM_SubmitJobs1Client_KeepAlive", 1, true);
  add("BM_SubmitJobs32Clients_ConnectionPerRequest", floatarm::bench::kClients, false);
  add("BM_SubmitJobs32Clients_KeepAlive", floatarm::bench::kClients, true);
  benchmark::RunSpecifiedBenchmarks(reporter.get());
  floatarm::bench::print_summary(summary);
  benchmark::Shutdown();
  return 0;
}
