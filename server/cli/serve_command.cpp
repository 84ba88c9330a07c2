// `floatarm serve`: the HTTP API and the dashboard over the durable store (a
// SQLite file or PostgreSQL) and its own worker threads (docs/api.md); more
// workers run as `floatarm worker` processes on the same store.

#include <pthread.h>
#include <signal.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/server/http/api_server.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/store/store.hpp"
#include "store_options.hpp"

namespace floatarm::server::cli {
namespace {

std::vector<std::string> comma_list(const std::optional<std::string>& text) {
  std::vector<std::string> items;
  if (!text) return items;
  std::size_t start = 0;
  while (start <= text->size()) {
    const std::size_t comma = text->find(',', start);
    const std::string item = text->substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) items.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

std::string default_web_root() {
  const std::filesystem::path root = FLOATARM_DEFAULT_WEB_ROOT;
  return std::filesystem::is_directory(root) ? root.string() : std::string();
}

// glibc hands freed memory back to the kernel as soon as the top of a
// thread's heap passes 128 KiB free (madvise, then page faults when it is
// used again), and serves blocks over 128 KiB–32 MiB by mmap/munmap. Every
// request and every job allocates and frees about that much, so the server
// paid a madvise (a TLB shootdown across cores) per request: strace counted
// 1.1 per submission. Keeping up to 4 MiB free per heap and mapping blocks
// over 1 MiB removes them for ordinary requests (docs/benchmarks.md, "HTTP
// API"), and bounds what the arenas keep (glibc makes up to 8 per core): 16
// MiB per heap kept 128 MiB after a burst of big bodies (docs/benchmarks.md,
// "Issue 12"), for no measurable latency gain over 4 MiB.
void keep_freed_memory_for_reuse() {
#ifdef __GLIBC__
  mallopt(M_TRIM_THRESHOLD, 4 << 20);
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
}

// When the API has been idle a while, what requests and jobs freed goes back
// to the kernel (the thresholds above keep it while they run): every arena,
// not only the top of each heap.
void give_freed_memory_back() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

int run(const ParsedArguments& args) {
  keep_freed_memory_for_reuse();
  service::ServiceLimits limits = parse_worker_limits(args, "--workers");
  limits.queue_limit = parse_count(args, "--queue-limit", limits.queue_limit, 1, 100'000'000);
  limits.max_sweep_points = parse_count(args, "--max-sweep-points", limits.max_sweep_points, 1, 10'000'000);

  http::HttpOptions options;
  options.host = args.value("--host").value_or("127.0.0.1");
  options.port = static_cast<int>(parse_count(args, "--port", 8080, 0, 65535));
  options.max_body_bytes = parse_count(args, "--max-body-bytes", options.max_body_bytes, 1024, 1u << 30);
  options.cors_origin = args.value("--cors-origin").value_or("");
  options.request_timeout_s = parse_seconds(args, "--request-timeout-s", options.request_timeout_s, 0.1, 3600);
  options.max_connections_per_client =
      parse_count(args, "--max-connections-per-client", options.max_connections_per_client, 1, 1'000'000);
  options.allowed_hosts = comma_list(args.value("--allowed-host"));
  if (const auto token = args.value("--token")) {
    options.token = *token;
  } else if (const char* env = std::getenv("FLOATARM_TOKEN")) {
    options.token = env;
  }
  options.web_root = args.value("--web-root").value_or(default_web_root());
  sigset_t signals = block_stop_signals();
  const std::unique_ptr<store::Store> store = open_store_from(args);
  service::Service service(*store, limits);
  options.when_idle = [&service] {
    service.release_idle_memory();
    give_freed_memory_back();
  };
  http::ApiServer api(service, options);
  const int port = api.bind();
  const store::RecoveryReport recovered = service.start();
  report_expired_leases(recovered);
  std::fprintf(stderr, "floatarm: store %s (%s), process %s, %u workers%s, dashboard %s\n",
               store->location().c_str(), store->backend().c_str(), service.process().id.c_str(),
               service.process().threads, options.token.empty() ? "" : ", bearer token required for POST",
               options.web_root.empty() ? "off (no web root)" : options.web_root.c_str());
  std::cout << "floatarm: listening on http://" << options.host << ':' << port << std::endl;

  std::thread signal_waiter([&] {
    int received = 0;
    sigwait(&signals, &received);
    std::fprintf(stderr, "floatarm: %s: shutting down\n", received == SIGINT ? "SIGINT" : "SIGTERM");
    api.stop();
  });
  api.serve();
  pthread_kill(signal_waiter.native_handle(), SIGTERM);  // wakes the waiter if serve() ended on its own
  signal_waiter.join();
  service.stop();  // running jobs and points are stopped and queued again; studies resume
  std::fprintf(stderr, "floatarm: stopped\n");
  return kExitOk;
}

constexpr OptionSpec kOptions[] = {
    kDbOption,
    {"--host", "ADDRESS", "address to listen on (default 127.0.0.1)"},
    {"--port", "N", "port (default 8080; 0 = any free port, printed on stdout)"},
    {"--workers", "N", "worker threads (default: one per core; 0 = none, a front end for `floatarm worker` processes)"},
    {"--token", "TOKEN", "require 'Authorization: Bearer TOKEN' on POST (or FLOATARM_TOKEN)"},
    {"--web-root", "DIR", "serve the dashboard from DIR (default: the project's web/dist)"},
    {"--cors-origin", "ORIGIN", "send CORS headers allowing ORIGIN, and accept its POSTs (default: none)"},
    {"--allowed-host", "NAMES", "host names to answer besides IP addresses and localhost, comma-separated"},
    {"--request-timeout-s", "S", "a request's head and body must arrive within S s of its first byte (default 10)"},
    {"--max-connections-per-client", "N", "connections from one address before 503 (default 1024)"},
    {"--max-body-bytes", "N", "largest request body (default 8388608)"},
    {"--queue-limit", "N", "queued units (jobs, points, studies) before 429 (default 200000)"},
    {"--max-sweep-points", "N", "points in one sweep before 413 (default 100000)"},
    kLeaseOption,
    kMaxAttemptsOption,
    kClaimBatchOption,
    kMaxSimulatedTimeOption,
};

}  // namespace

const Command& serve_command() {
  static const Command command{
      "serve",
      "serve the HTTP API and the dashboard over a durable job queue (SQLite or PostgreSQL)",
      "serve [--db FILE|URI] [--host ADDRESS] [--port N] [--workers N] [--token TOKEN] ...",
      "Starts the REST API (docs/api.md) and the dashboard. Jobs, sweep points and studies\n"
      "are rows of the store before they are acknowledged; workers (this process's and any\n"
      "`floatarm worker` on the same store) claim them one at a time under a lease they renew,\n"
      "so what a crashed process held is queued again once its lease passes (--lease-s).\n"
      "SIGINT or SIGTERM stops cleanly: no new requests or claims, running jobs and points\n"
      "stop within milliseconds and are queued again, a running study resumes from its\n"
      "recorded evaluations when a worker claims it again.\n"
      "Prints 'floatarm: listening on http://HOST:PORT' on stdout once it accepts requests.",
      kOptions,
      0,
      run};
  return command;
}

}  // namespace floatarm::server::cli
