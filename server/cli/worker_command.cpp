// `floatarm worker`: a process without HTTP that claims and runs jobs, sweep
// points and studies from a store shared with `floatarm serve`, on any
// machine that reaches it (docs/deploy.md). What it holds is leased: if it
// dies, what it ran is queued again once the lease passes; SIGINT or SIGTERM
// stops its runs within milliseconds and gives them back, attempt not counted.

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/store/store.hpp"
#include "store_options.hpp"

namespace floatarm::server::cli {
namespace {

int run(const ParsedArguments& args) {
  const service::ServiceLimits limits = parse_worker_limits(args, "--threads");
  sigset_t signals = block_stop_signals();
  const std::unique_ptr<store::Store> store = open_store_from(args);
  service::Service service(*store, limits);
  const store::RecoveryReport expired = service.start("worker");
  report_expired_leases(expired);
  // One line on stdout once it claims: scripts and tests wait for it.
  std::cout << "floatarm: worker " << service.process().id << " with " << service.process().threads
            << " threads on " << store->location() << " (" << store->backend() << ")" << std::endl;
  int received = 0;
  sigwait(&signals, &received);
  std::fprintf(stderr, "floatarm: %s: stopping (running units are given back)\n",
               received == SIGINT ? "SIGINT" : "SIGTERM");
  service.stop();
  std::fprintf(stderr, "floatarm: stopped\n");
  return kExitOk;
}

constexpr OptionSpec kOptions[] = {
    kDbOption,
    {"--threads", "N", "worker threads (default: one per core)"},
    kLeaseOption,
    kMaxAttemptsOption,
    kClaimBatchOption,
    kMaxSimulatedTimeOption,
};

}  // namespace

const Command& worker_command() {
  static const Command command{
      "worker",
      "claim and run jobs, sweep points and studies from a shared store, without HTTP",
      "worker --db FILE|URI [--threads N] [--lease-s S] ...",
      "Runs worker threads against the store `floatarm serve` writes to: a PostgreSQL\n"
      "database for workers on other machines, or the same SQLite file for more processes\n"
      "on this one. Each claim holds a lease the process renews every third of --lease-s;\n"
      "what a worker that dies held is queued again once its lease passes, and a late\n"
      "result from a worker that was paused past its lease is refused. Store errors (the\n"
      "database restarting) are retried with back-off. SIGINT or SIGTERM stops its runs\n"
      "within milliseconds and queues them again.\n"
      "Prints 'floatarm: worker ID with N threads on STORE' on stdout once it claims.",
      kOptions,
      0,
      run};
  return command;
}

}  // namespace floatarm::server::cli
