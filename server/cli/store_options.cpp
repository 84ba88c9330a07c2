#include "store_options.hpp"

#include <pthread.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "errors.hpp"

namespace floatarm::server::cli {

std::uint64_t parse_count(const ParsedArguments& args, std::string_view name, std::uint64_t fallback,
                          std::uint64_t min, std::uint64_t max) {
  const std::optional<std::string> text = args.value(name);
  if (!text) return fallback;
  try {
    std::size_t used = 0;
    const unsigned long long n = std::stoull(*text, &used);
    if (used == text->size() && (*text)[0] != '-' && n >= min && n <= max) return n;
  } catch (const std::exception&) {
  }
  throw UsageError(std::string(name) + ": must be an integer in [" + std::to_string(min) + ", " +
                   std::to_string(max) + "] (got \"" + *text + "\")");
}

double parse_seconds(const ParsedArguments& args, std::string_view name, double fallback, double min,
                     double max) {
  const std::optional<std::string> text = args.value(name);
  if (!text) return fallback;
  try {
    std::size_t used = 0;
    const double seconds = std::stod(*text, &used);
    if (used == text->size() && seconds >= min && seconds <= max) return seconds;
  } catch (const std::exception&) {
  }
  throw UsageError(std::string(name) + ": must be a number of seconds in [" + std::to_string(min).substr(0, 4) +
                   ", " + std::to_string(static_cast<long long>(max)) + "] (got \"" + *text + "\")");
}

service::ServiceLimits parse_worker_limits(const ParsedArguments& args, std::string_view threads_option) {
  service::ServiceLimits limits;
  if (args.value(threads_option)) {
    limits.workers = static_cast<unsigned>(parse_count(args, threads_option, 0, 0, 256));
  }
  limits.max_attempts = static_cast<int>(parse_count(args, "--max-attempts", 3, 1, 100));
  limits.point_batch = parse_count(args, "--claim-batch", limits.point_batch, 1, 1000);
  limits.max_simulated_time_s =
      parse_seconds(args, "--max-simulated-time-s", limits.max_simulated_time_s, 1.0, 1e9);
  return limits;
}

std::unique_ptr<store::Store> open_store_from(const ParsedArguments& args) {
  store::StoreOptions options;
  options.lease_ms = static_cast<store::TimeMs>(std::llround(1000.0 * parse_seconds(args, "--lease-s", 30.0, 0.1, 86400)));
  const std::string db = args.value("--db").value_or("data/floatarm.db");
  try {
    return store::open_store(db, options);
  } catch (const std::invalid_argument& refused) {
    throw UsageError(refused.what());
  }
}

void report_expired_leases(const store::RecoveryReport& expired) {
  if (expired.jobs_requeued + expired.points_requeued + expired.studies_requeued + expired.jobs_abandoned +
          expired.points_abandoned + expired.studies_abandoned ==
      0) {
    return;
  }
  std::fprintf(stderr,
               "floatarm: leases that had passed: requeued %llu jobs, %llu points, %llu studies; failed "
               "%llu jobs, %llu points, %llu studies\n",
               static_cast<unsigned long long>(expired.jobs_requeued),
               static_cast<unsigned long long>(expired.points_requeued),
               static_cast<unsigned long long>(expired.studies_requeued),
               static_cast<unsigned long long>(expired.jobs_abandoned),
               static_cast<unsigned long long>(expired.points_abandoned),
               static_cast<unsigned long long>(expired.studies_abandoned));
}

sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

}  // namespace floatarm::server::cli
