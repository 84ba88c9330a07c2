#pragma once
// What `floatarm serve` and `floatarm worker` share: where the store is
// (--db), its leases (--lease-s, --max-attempts), the worker threads, the
// limits a worker runs scenarios with, and SIGINT/SIGTERM taken by one thread.

#include <signal.h>

#include <memory>
#include <string>
#include <string_view>

#include "arguments.hpp"
#include "floatarm/server/service/service_limits.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::cli {

// The option rows both commands list in --help (serve adds its HTTP ones).
inline constexpr OptionSpec kDbOption{
    "--db", "FILE|URI",
    "the store: a SQLite file (default data/floatarm.db; created with its folder), or a "
    "PostgreSQL database as postgresql://user@host:5432/name or \"host=... dbname=...\" "
    "(password from the URI, PGPASSWORD or ~/.pgpass)"};
inline constexpr OptionSpec kLeaseOption{
    "--lease-s", "S",
    "a claim's lease, renewed every third of it while the unit runs; a unit whose holder stops "
    "renewing is taken back after it (default 30)"};
inline constexpr OptionSpec kMaxAttemptsOption{
    "--max-attempts", "N", "claims of one unit; a lease passing on the last one fails it (default 3)"};
inline constexpr OptionSpec kClaimBatchOption{
    "--claim-batch", "N",
    "sweep points a worker claims and finishes at once, one round trip each (default 16)"};
inline constexpr OptionSpec kMaxSimulatedTimeOption{
    "--max-simulated-time-s", "S",
    "simulated time one scenario may take; longer specs are refused with 422 (default 3600)"};

std::uint64_t parse_count(const ParsedArguments& args, std::string_view name, std::uint64_t fallback,
                          std::uint64_t min, std::uint64_t max);
double parse_seconds(const ParsedArguments& args, std::string_view name, double fallback, double min,
                     double max);

// --workers (serve) or --threads (worker): absent = one per core.
service::ServiceLimits parse_worker_limits(const ParsedArguments& args, std::string_view threads_option);

// Opens --db with --lease-s. A location it refuses (an unknown scheme, a
// PostgreSQL URI in a build without it) is a UsageError (exit 2); one it
// cannot open is a std::runtime_error naming the location without its password.
std::unique_ptr<store::Store> open_store_from(const ParsedArguments& args);

// One line on stderr when starting took back units whose leases had passed
// (nothing when there were none).
void report_expired_leases(const store::RecoveryReport& expired);

// SIGINT and SIGTERM are taken by one thread (sigwait), never by a worker in
// the middle of a write: blocked before any thread starts.
sigset_t block_stop_signals();

}  // namespace floatarm::server::cli
