// `floatarm store copy --from SRC --to DST`: copies a store into a new one,
// typically a SQLite file into PostgreSQL (store_copy.hpp has what it
// guarantees; docs/deploy.md, "Migrating from SQLite").

#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/server/store/store_copy.hpp"
#include "progress_bar.hpp"
#include "store_options.hpp"

namespace floatarm::server::cli {
namespace {

int copy(const ParsedArguments& args) {
  const std::optional<std::string> from = args.value("--from");
  const std::optional<std::string> to = args.value("--to");
  if (!from || !to) throw UsageError("store copy: --from and --to are both required");
  store::CopyOptions options;
  options.batch_rows = parse_count(args, "--batch-rows", 5000, 1, 1'000'000);
  ProgressBar bar("copy");
  options.progress = [&bar](const store::CopyProgress& progress) {
    bar.update(static_cast<long>(progress.done), static_cast<long>(progress.total));
  };
  store::CopyReport report;
  try {
    report = store::copy_store(*from, *to, options);
  } catch (const std::invalid_argument& refused) {
    bar.finish();
    throw UsageError(refused.what());
  } catch (const store::CopyRefused& refused) {
    bar.finish();
    throw InputError(refused.what());
  } catch (...) {
    bar.finish();
    throw;
  }
  bar.finish();

  std::string tables;
  for (const store::TableCopy& table : report.tables) {
    tables += (tables.empty() ? "" : ", ") + std::to_string(table.rows) + " " + table.table;
  }
  std::printf("floatarm: copied %llu rows (%s) from %s (%s) to %s (%s) in %.1f s\n",
              static_cast<unsigned long long>(report.rows), tables.c_str(), report.from.c_str(),
              report.from_backend.c_str(), report.to.c_str(), report.to_backend.c_str(), report.seconds);
  if (report.running_jobs + report.running_points + report.running_studies > 0) {
    std::printf(
        "floatarm: %llu jobs, %llu sweep points and %llu studies were running in the source: they are "
        "copied as running with their lease passed, so the first lease expiry on the target (when "
        "`floatarm serve` or `floatarm worker` starts on it) queues them again, attempt counted\n",
        static_cast<unsigned long long>(report.running_jobs),
        static_cast<unsigned long long>(report.running_points),
        static_cast<unsigned long long>(report.running_studies));
  }
  return kExitOk;
}

int run(const ParsedArguments& args) {
  const std::string& action = args.positionals().front();
  if (action == "copy") return copy(args);
  throw UsageError("store: unknown action '" + action + "' (the one action is 'copy')");
}

constexpr OptionSpec kOptions[] = {
    {"--from", "FILE|URI", "the store to copy: a SQLite file or a PostgreSQL database (as --db)"},
    {"--to", "FILE|URI",
     "the store to copy into, created or migrated first; it must hold no jobs, sweeps or studies"},
    {"--batch-rows", "N", "rows read and inserted at a time (default 5000)"},
};

}  // namespace

const Command& store_command() {
  static const Command command{
      "store",
      "copy a store into another (e.g. a SQLite file into PostgreSQL)",
      "store copy --from FILE|URI --to FILE|URI [--batch-rows N]",
      "Copies every row of the store at --from (jobs, sweeps and their points, studies and\n"
      "their evaluations, trajectories, idempotency keys, processes) into the store at --to,\n"
      "ids and states unchanged, in one transaction on the target: all or nothing. Both are\n"
      "migrated to this floatarm's schema first. The target must be empty (no jobs, sweeps,\n"
      "studies): otherwise nothing is written and the exit code is 2. Units running in the\n"
      "source are copied running with their lease passed, so the target's first lease expiry\n"
      "queues them again. Stop the servers and workers of the source first: what they write\n"
      "after the copy starts reading is not copied.\n"
      "Progress goes to stderr, the summary line to stdout.",
      kOptions,
      1,
      run};
  return command;
}

}  // namespace floatarm::server::cli
