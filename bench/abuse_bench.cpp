// Abuse under load (issue 12): a real `floatarm serve` (the built binary,
// started by the API tests' harness on an ephemeral port with a temporary
// database, 2 workers) serving 64 keep-alive clients a mix of the API's
// traffic for a fixed time while attackers arrive:
//
//   clients (64, keep-alive, one httplib::Client each), round-robin over
//     submit   POST /api/v1/jobs (a 5 s movement without servos, ~1 ms of work)
//     get      GET  /api/v1/jobs/{id} (the client's last submitted job)
//     list     GET  /api/v1/jobs?limit=20
//     results  GET  /api/v1/sweeps/{id}/results?state=succeeded&mass_ratio=M&limit=50
//              (a finished 800-point sweep made before the clock starts)
//     health   GET  /api/v1/health
//   attackers
//     slow_head    up to 500 connections held, each sending a request line and
//                  then one header line a second, never the end of the head
//                  (one reopened whenever the server answers or closes it)
//     huge_length  up to 64 connections held, each a POST announcing
//                  Content-Length: 1000000000 and sending nothing more
//     big_sweep    2 clients POSTing, back to back, a 6 MB sweep body of 10^6
//                  targets (within --max-body-bytes, beyond --max-sweep-points)
//
// Reported per kind: requests, per second, p50 / p99 / max latency (of every
// attempt, answered or not: a timeout counts its wait), and the outcomes by
// status (or by httplib's error, "Read" for a read timeout, when there was no
// response); the server's peak RSS (VmHWM of /proc/PID/status) and its RSS
// after the load stopped and the server idled for 10 s. 429 only appears where
// the queue is full by design (--queue-limit); with the defaults there should
// be none.
//
// Google Benchmark: one benchmark (BM_AbuseUnderLoad), one iteration of the
// fixed duration, manual time, every figure a counter (so
// --benchmark_format=json gives them all), and a readable summary after it.
//
// Options after the benchmark's own:
//   --abuse_bench_seconds=60      the load's duration
//   --abuse_bench_clients=64      keep-alive clients
//   --abuse_bench_slow=500        slow-head connections held
//   --abuse_bench_huge=64         gigabyte-Content-Length connections held
//   --abuse_bench_big_bodies=2    clients posting 6 MB sweeps
//   --abuse_bench_idle_seconds=10 idle time before the last RSS reading
//   --abuse_bench_serve_args="…"  more `floatarm serve` options, space-separated
//   --abuse_bench_binary=PATH     another `floatarm` to serve (default: the built one)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../tests/api/raw_http.hpp"
#include "support/summary_reporter.hpp"

namespace floatarm::bench {
namespace {

using apitest::Api;
using apitest::Clock;
using apitest::Json;
using apitest::RawConnection;
using apitest::Reply;
using apitest::ServerOptions;
using apitest::ServerProcess;
using apitest::TempDir;
using namespace std::chrono_literals;

struct Settings {
  double seconds = 60;
  int clients = 64;
  int slow = 500;
  int huge = 64;
  int big_bodies = 2;
  double idle_seconds = 10;
  std::vector<std::string> serve_args;
  std::string binary = FLOATARM_CLI_PATH;
};
Settings settings;

constexpr const char* kJob = R"({"movement_time_s": 5, "servoing": {"max_servos": 0}})";
const std::vector<double> kMassRatios = {1, 2, 3, 5, 8, 10, 15, 25};

// What one kind of request saw.
struct Tally {
  std::vector<double> latencies_ms;
  std::map<std::string, long long> outcomes;  // "202", "429", "Read", ...
  void add(double ms, const std::string& outcome) {
    latencies_ms.push_back(ms);
    ++outcomes[outcome];
  }
  void merge(const Tally& other) {
    latencies_ms.insert(latencies_ms.end(), other.latencies_ms.begin(), other.latencies_ms.end());
    for (const auto& [k, v] : other.outcomes) outcomes[k] += v;
  }
};

struct Results {
  std::map<std::string, Tally> kinds;
  double load_wall_s = 0;
  double baseline_rss_mib = -1;
  double load_end_rss_mib = -1;
  double peak_rss_mib = -1;
  double idle_rss_mib = -1;
  long long slow_opened = 0;
  long long huge_opened = 0;
  int slow_held_max = 0;
  std::string server_state = "running";
};

double status_mib(pid_t pid, const std::string& key) {  // VmHWM / VmRSS, kB -> MiB
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream fields(line.substr(key.size() + 1));
      double kb = 0;
      fields >> kb;
      return kb / 1024.0;
    }
  }
  return -1;
}

std::string outcome_of(const httplib::Result& r) {
  return r ? std::to_string(r->status) : httplib::to_string(r.error());
}

// The 6 MB sweep document of 10^6 targets.
std::string big_sweep_body() {
  std::string body = R"({"axes": {"targets": [)";
  body.reserve(6'100'000);
  for (int i = 0; i < 1'000'000; ++i) body += i == 0 ? "[1,2]" : ",[1,2]";
  return body + "]}}";
}

// The 64 clients: the mix, round-robin, each from another starting kind.
void client_loop(const ServerProcess& server, int index, std::int64_t sweep_id,
                 std::int64_t first_job, Clock::time_point deadline, std::map<std::string, Tally>& out) {
  httplib::Client client(server.host(), server.port());
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  client.set_connection_timeout(5, 0);
  client.set_read_timeout(10, 0);
  client.set_write_timeout(10, 0);
  std::int64_t last_job = first_job;
  static const char* kKinds[] = {"submit", "get", "list", "results", "health"};
  for (long long i = index; Clock::now() < deadline; ++i) {
    const std::string kind = kKinds[i % 5];
    const auto t0 = Clock::now();
    const httplib::Result r = [&] {
      if (kind == "submit") return client.Post("/api/v1/jobs", kJob, "application/json");
      if (kind == "get") return client.Get(("/api/v1/jobs/" + std::to_string(last_job)).c_str());
      if (kind == "list") return client.Get("/api/v1/jobs?limit=20");
      if (kind == "results") {
        const double m = kMassRatios[static_cast<std::size_t>(i / 5) % kMassRatios.size()];
        char query[160];
        std::snprintf(query, sizeof query, "/api/v1/sweeps/%lld/results?state=succeeded&mass_ratio=%g&limit=50",
                      static_cast<long long>(sweep_id), m);
        return client.Get(query);
      }
      return client.Get("/api/v1/health");
    }();
    if (kind == "submit" && r && r->status == 202) {
      const Json accepted = Json::parse(r->body, nullptr, false);
      if (accepted.is_object() && accepted.contains("id")) last_job = accepted["id"].get<std::int64_t>();
    }
    out[kind].add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), outcome_of(r));
  }
}

// Connections that send `opening` and then (when `trickle`) a header line a
// second, never finishing; up to `held` at once, each reopened when the server
// answers (its status is counted) or closes it.
void attacker_loop(int port, int held, const std::string& opening, bool trickle, Clock::time_point deadline,
                   Tally& tally, long long& opened, int* held_max) {
  struct Held {
    RawConnection connection;
    Clock::time_point since;
  };
  std::vector<Held> connections;
  auto next_line = Clock::now();
  int line = 0;
  while (Clock::now() < deadline) {
    // Top up.
    while (static_cast<int>(connections.size()) < held && Clock::now() < deadline) {
      Held h;
      if (!h.connection.connect(port, 2000ms)) {
        tally.add(2000, "connect failed");
        break;
      }
      h.connection.send(opening);
      h.since = Clock::now();
      connections.push_back(std::move(h));
      ++opened;
    }
    if (held_max) *held_max = std::max(*held_max, static_cast<int>(connections.size()));
    // Answered or closed ones are counted and dropped.
    for (std::size_t i = 0; i < connections.size();) {
      Held& h = connections[i];
      const apitest::RawRead read = h.connection.read_response(0ms);
      if (read.response || read.closed) {
        tally.add(std::chrono::duration<double, std::milli>(Clock::now() - h.since).count(),
                  read.response ? std::to_string(read.response->status) : std::string("closed"));
        connections[i] = std::move(connections.back());
        connections.pop_back();
      } else {
        ++i;
      }
    }
    if (trickle && Clock::now() >= next_line) {
      const std::string header = "X-Slow-" + std::to_string(line++) + ": still coming\r\n";
      for (Held& h : connections) h.connection.send(header);
      next_line += 1s;
    }
    std::this_thread::sleep_for(50ms);  // the attackers' pace
  }
  // Still held at the end: counted as such.
  for (Held& h : connections) {
    tally.add(std::chrono::duration<double, std::milli>(Clock::now() - h.since).count(), "held at the end");
  }
}

void big_body_loop(const ServerProcess& server, const std::string& body, Clock::time_point deadline,
                   Tally& tally) {
  while (Clock::now() < deadline) {
    httplib::Client client(server.host(), server.port());
    client.set_connection_timeout(5, 0);
    client.set_read_timeout(30, 0);
    client.set_write_timeout(30, 0);
    const auto t0 = Clock::now();
    const httplib::Result r = client.Post("/api/v1/sweeps", body, "application/json");
    tally.add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), outcome_of(r));
  }
}

Results run_abuse() {
  Results results;
  apitest::raise_open_file_limit();
  TempDir dir{"floatarm_abuse_bench"};
  ServerOptions options;
  options.extra_args = settings.serve_args;
  ServerProcess server(settings.binary, dir / "floatarm.db", options);
  server.start();
  const pid_t pid = server.pid();
  Api api(server.host(), server.port());

  // The sweep the clients filter, finished before the clock starts.
  Json spec;
  spec["base"] = Json::parse(kJob);
  spec["axes"]["mass_ratios"] = kMassRatios;
  spec["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 2}, {"count", 10}}},
                             {"y_m", {{"from", -2}, {"to", 2}, {"count", 10}}}};
  const Reply sweep = api.post("/api/v1/sweeps", spec.dump());
  if (sweep.status != 202) throw std::runtime_error("the sweep was refused: " + sweep.describe());
  const std::int64_t sweep_id = sweep.json()["id"].get<std::int64_t>();
  auto [done, finished] = apitest::wait_for_state(api, "/api/v1/sweeps/" + std::to_string(sweep_id), 10min);
  if (!finished) throw std::runtime_error("the sweep did not finish: " + done.dump());
  const Reply job = api.post("/api/v1/jobs", std::string(kJob));
  if (job.status != 202) throw std::runtime_error("the first job was refused: " + job.describe());
  const std::int64_t first_job = job.json()["id"].get<std::int64_t>();
  results.baseline_rss_mib = status_mib(pid, "VmRSS");

  const std::string host = "Host: 127.0.0.1:" + std::to_string(server.port());
  const std::string slow_opening = "GET /api/v1/jobs HTTP/1.1\r\n" + host + "\r\n";
  const std::string huge_opening = apitest::request_head(
      "POST", "/api/v1/jobs", {host, "Content-Type: application/json", "Content-Length: 1000000000"});
  const std::string body = big_sweep_body();

  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(settings.seconds));
  std::vector<std::map<std::string, Tally>> per_client(static_cast<std::size_t>(settings.clients));
  Tally slow_tally, huge_tally;
  std::vector<Tally> big_tallies(static_cast<std::size_t>(settings.big_bodies));
  std::vector<std::thread> threads;
  if (settings.slow > 0) {
    threads.emplace_back(attacker_loop, server.port(), settings.slow, slow_opening, true, deadline,
                         std::ref(slow_tally), std::ref(results.slow_opened), &results.slow_held_max);
  }
  if (settings.huge > 0) {
    threads.emplace_back(attacker_loop, server.port(), settings.huge, huge_opening, false, deadline,
                         std::ref(huge_tally), std::ref(results.huge_opened), nullptr);
  }
  for (int b = 0; b < settings.big_bodies; ++b) {
    threads.emplace_back(big_body_loop, std::cref(server), std::cref(body), deadline,
                         std::ref(big_tallies[static_cast<std::size_t>(b)]));
  }
  std::vector<std::thread> clients;
  for (int c = 0; c < settings.clients; ++c) {
    clients.emplace_back(client_loop, std::cref(server), c, sweep_id, first_job, deadline,
                         std::ref(per_client[static_cast<std::size_t>(c)]));
  }
  // The clients' time: until the last one's last request ended (the rates are over it).
  for (std::thread& t : clients) t.join();
  results.load_wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  for (std::thread& t : threads) t.join();
  results.peak_rss_mib = status_mib(pid, "VmHWM");
  results.load_end_rss_mib = status_mib(pid, "VmRSS");

  for (const auto& kinds : per_client) {
    for (const auto& [kind, tally] : kinds) results.kinds[kind].merge(tally);
  }
  if (settings.slow > 0) results.kinds["slow_head"] = slow_tally;
  if (settings.huge > 0) results.kinds["huge_length"] = huge_tally;
  for (const Tally& t : big_tallies) results.kinds["big_sweep"].merge(t);

  // Every connection is closed now; the server idles.
  std::this_thread::sleep_for(std::chrono::duration<double>(settings.idle_seconds));  // the idle time measured
  results.idle_rss_mib = status_mib(pid, "VmRSS");
  results.peak_rss_mib = std::max(results.peak_rss_mib, status_mib(pid, "VmHWM"));
  if (!server.alive()) {
    results.server_state = "exited during the run";
  } else {
    const int status = server.stop(30000ms);
    results.server_state = ServerProcess::exited_with(status, 0)
                               ? "stopped cleanly"
                               : "did not stop cleanly (" + ServerProcess::describe_status(status) + ")";
  }
  return results;
}

Results& last() {
  static Results r;
  return r;
}

bool is_client_kind(const std::string& kind) {
  return kind == "submit" || kind == "get" || kind == "list" || kind == "results" || kind == "health";
}

void BM_AbuseUnderLoad(benchmark::State& state) {
  std::string failure;
  for (auto _ : state) {
    try {
      last() = run_abuse();
      state.SetIterationTime(last().load_wall_s);
    } catch (const std::exception& e) {
      failure = e.what();
      state.SkipWithError(failure.c_str());
      break;
    }
  }
  if (!failure.empty()) return;
  const Results& r = last();
  long long answered = 0;
  for (const auto& [kind, t] : r.kinds) {
    const auto n = static_cast<double>(t.latencies_ms.size());
    state.counters[kind + "_n"] = benchmark::Counter(n);
    state.counters[kind + "_p50_ms"] = benchmark::Counter(apitest::percentile_of(t.latencies_ms, 0.5));
    state.counters[kind + "_p99_ms"] = benchmark::Counter(apitest::percentile_of(t.latencies_ms, 0.99));
    if (!is_client_kind(kind)) continue;
    for (const auto& [outcome, count] : t.outcomes) {
      if (!outcome.empty() && outcome[0] >= '1' && outcome[0] <= '5') answered += count;
    }
  }
  std::map<std::string, long long> statuses;
  for (const auto& [kind, t] : r.kinds) {
    if (!is_client_kind(kind)) continue;
    for (const auto& [outcome, count] : t.outcomes) statuses[outcome] += count;
  }
  for (const auto& [outcome, count] : statuses) {
    std::string name = "clients_" + outcome;
    std::replace(name.begin(), name.end(), ' ', '_');
    state.counters[name] = benchmark::Counter(static_cast<double>(count));
  }
  state.counters["answered_per_s"] = benchmark::Counter(static_cast<double>(answered) / r.load_wall_s);
  state.counters["peak_rss_MiB"] = benchmark::Counter(r.peak_rss_mib);
  state.counters["idle_rss_MiB"] = benchmark::Counter(r.idle_rss_mib);
}

void print_summary(std::FILE* out) {
  const Results& r = last();
  if (r.kinds.empty()) return;
  std::fprintf(out,
               "\nAbuse under load: %.0f s planned (%.1f s to the clients' last answer), %d keep-alive clients,"
               " %d slow heads held (max %d held, %lld opened), %d gigabyte Content-Lengths held (%lld opened),"
               " %d clients of 6 MB sweeps\n",
               settings.seconds, r.load_wall_s, settings.clients, settings.slow, r.slow_held_max, r.slow_opened,
               settings.huge, r.huge_opened, settings.big_bodies);
  std::fprintf(out, "  %-12s %8s %9s %9s %9s %10s  outcomes\n", "kind", "requests", "per s", "p50 ms", "p99 ms",
               "max ms");
  long long answered = 0;
  for (const auto& [kind, t] : r.kinds) {
    std::string outcomes;
    for (const auto& [outcome, count] : t.outcomes) {
      outcomes += (outcomes.empty() ? "" : ", ") + std::to_string(count) + " x " + outcome;
      if (is_client_kind(kind) && !outcome.empty() && outcome[0] >= '1' && outcome[0] <= '5') answered += count;
    }
    std::fprintf(out, "  %-12s %8zu %9.1f %9.2f %9.2f %10.2f  %s\n", kind.c_str(), t.latencies_ms.size(),
                 static_cast<double>(t.latencies_ms.size()) / r.load_wall_s,
                 apitest::percentile_of(t.latencies_ms, 0.5), apitest::percentile_of(t.latencies_ms, 0.99),
                 apitest::percentile_of(t.latencies_ms, 1.0), outcomes.c_str());
  }
  std::map<std::string, long long> client_outcomes;
  for (const auto& [kind, t] : r.kinds) {
    if (!is_client_kind(kind)) continue;
    for (const auto& [outcome, count] : t.outcomes) client_outcomes[outcome] += count;
  }
  std::string outcomes;
  for (const auto& [outcome, count] : client_outcomes) {
    outcomes += (outcomes.empty() ? "" : ", ") + std::to_string(count) + " x " + outcome;
  }
  std::fprintf(out, "  clients: %.1f answered requests /s; outcomes %s\n",
               static_cast<double>(answered) / r.load_wall_s, outcomes.c_str());
  std::fprintf(out,
               "  server RSS: %.1f MiB before the load, %.1f MiB at its end, peak (VmHWM) %.1f MiB,"
               " %.1f MiB after %.0f s idle; server %s\n",
               r.baseline_rss_mib, r.load_end_rss_mib, r.peak_rss_mib, r.idle_rss_mib, settings.idle_seconds,
               r.server_state.c_str());
}

}  // namespace
}  // namespace floatarm::bench

int main(int argc, char** argv) {
  using floatarm::bench::settings;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&](const char* prefix) -> const char* {
      return arg.rfind(prefix, 0) == 0 ? arg.c_str() + std::strlen(prefix) : nullptr;
    };
    if (const char* v = value("--abuse_bench_seconds=")) {
      settings.seconds = std::max(1.0, std::atof(v));
    } else if (const char* v = value("--abuse_bench_clients=")) {
      settings.clients = std::max(1, std::atoi(v));
    } else if (const char* v = value("--abuse_bench_slow=")) {
      settings.slow = std::max(0, std::atoi(v));
    } else if (const char* v = value("--abuse_bench_huge=")) {
      settings.huge = std::max(0, std::atoi(v));
    } else if (const char* v = value("--abuse_bench_big_bodies=")) {
      settings.big_bodies = std::max(0, std::atoi(v));
    } else if (const char* v = value("--abuse_bench_idle_seconds=")) {
      settings.idle_seconds = std::max(0.0, std::atof(v));
    } else if (const char* v = value("--abuse_bench_serve_args=")) {
      std::istringstream words(v);
      for (std::string w; words >> w;) settings.serve_args.push_back(w);
    } else if (const char* v = value("--abuse_bench_binary=")) {
      settings.binary = v;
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
  benchmark::RegisterBenchmark("BM_AbuseUnderLoad", floatarm::bench::BM_AbuseUnderLoad)
      ->UseManualTime()
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  benchmark::RunSpecifiedBenchmarks(reporter.get());
  floatarm::bench::print_summary(summary);
  benchmark::Shutdown();
  return 0;
}
