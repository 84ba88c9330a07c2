// Copying a store into another (store_copy.hpp): the tables, the order and
// the checks, over each backend's row source and sink (copy_rows.hpp).
#include "floatarm/server/store/store_copy.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <memory>
#include <system_error>

#include "copy_rows.hpp"
#include "floatarm/server/store/store.hpp"

namespace floatarm::server::store {
namespace copy {
namespace {

constexpr std::uint64_t kAll = ~std::uint64_t{0};

constexpr Column kJobs[] = {
    {"id", Type::Integer},           {"state", Type::Text},          {"spec_json", Type::Text},
    {"created_ms", Type::Integer},   {"started_ms", Type::Integer},  {"finished_ms", Type::Integer},
    {"attempts", Type::Integer},     {"worker", Type::Text},         {"cancel_requested", Type::Boolean},
    {"error", Type::Text},           {"error_field", Type::Text},    {"summary_json", Type::Text},
    {"result_json", Type::Text},     {"lease_expires_ms", Type::Integer},
};
constexpr Column kJobTrajectories[] = {{"job_id", Type::Integer}, {"body", Type::Text}};
constexpr Column kSweeps[] = {
    {"id", Type::Integer},         {"state", Type::Text},          {"spec_json", Type::Text},
    {"total_points", Type::Integer}, {"created_ms", Type::Integer}, {"started_ms", Type::Integer},
    {"finished_ms", Type::Integer}, {"cancel_requested", Type::Boolean}, {"queued", Type::Integer},
    {"running", Type::Integer},    {"succeeded", Type::Integer},   {"failed", Type::Integer},
    {"cancelled", Type::Integer},  {"study_id", Type::Integer},    {"grid_key", Type::Text},
};
constexpr Column kSweepPoints[] = {
    {"sweep_id", Type::Integer},   {"point_index", Type::Integer}, {"mass_ratio", Type::Real},
    {"target_x_m", Type::Real},    {"target_y_m", Type::Real},     {"target_z_m", Type::Real},
    {"schedule_index", Type::Integer}, {"state", Type::Text},      {"attempts", Type::Integer},
    {"worker", Type::Text},        {"started_ms", Type::Integer},  {"finished_ms", Type::Integer},
    {"error", Type::Text},         {"error_field", Type::Text},    {"result_json", Type::Text},
    {"wall_time_s", Type::Real},   {"cached", Type::Boolean},      {"lease_expires_ms", Type::Integer},
};
constexpr Column kStudies[] = {
    {"id", Type::Integer},          {"state", Type::Text},          {"spec_json", Type::Text},
    {"created_ms", Type::Integer},  {"started_ms", Type::Integer},  {"finished_ms", Type::Integer},
    {"attempts", Type::Integer},    {"worker", Type::Text},         {"cancel_requested", Type::Boolean},
    {"evaluations", Type::Integer}, {"maxeval", Type::Integer},     {"best_objective", Type::Real},
    {"best_json", Type::Text},      {"result_json", Type::Text},    {"error", Type::Text},
    {"error_field", Type::Text},    {"lease_expires_ms", Type::Integer},
};
constexpr Column kStudyEvaluations[] = {
    {"study_id", Type::Integer},        {"eval_index", Type::Integer}, {"phase", Type::Integer},
    {"coefficients_json", Type::Text},  {"objective", Type::Real},     {"components_json", Type::Text},
    {"wall_time_s", Type::Real},        {"failed", Type::Boolean},     {"message", Type::Text},
};
constexpr Column kIdempotencyKeys[] = {
    {"key", Type::Text},          {"kind", Type::Text},          {"request_hash", Type::Text},
    {"unit_id", Type::Integer},   {"created_ms", Type::Integer},
};
constexpr Column kProcesses[] = {
    {"id", Type::Text},           {"host", Type::Text},          {"pid", Type::Integer},
    {"started_ms", Type::Integer}, {"role", Type::Text},         {"threads", Type::Integer},
    {"version", Type::Text},      {"heartbeat_ms", Type::Integer}, {"stopped_ms", Type::Integer},
};

// Jobs and studies carry results of some kilobytes, trajectories up to
// megabytes each: fewer of them per batch keeps a batch's memory bounded.
constexpr std::array<Table, 8> kTables = {{
    {"jobs", kJobs, "id", true, 1, 13, 1000},
    {"job_trajectories", kJobTrajectories, "job_id", false, -1, -1, 16},
    {"sweeps", kSweeps, "id", true, -1, -1, 1000},
    {"sweep_points", kSweepPoints, "sweep_id, point_index", false, 7, 17, kAll},
    {"studies", kStudies, "id", true, 1, 16, 1000},
    {"study_evaluations", kStudyEvaluations, "study_id, eval_index", false, -1, -1, kAll},
    {"idempotency_keys", kIdempotencyKeys, "key", false, -1, -1, kAll},
    {"processes", kProcesses, "id", false, -1, -1, kAll},
}};

// The tables a target must have no rows in.
constexpr std::array<std::string_view, 4> kMustBeEmpty = {"jobs", "sweeps", "studies",
                                                          "idempotency_keys"};

// 0, or the id of the first sweep whose counters differ from its point rows.
constexpr const char* kSweepCountersCheck =
    "SELECT COALESCE(MIN(s.id), 0) FROM sweeps s LEFT JOIN ("
    "SELECT sweep_id, COUNT(*) AS points, "
    "SUM(CASE WHEN state = 'queued' THEN 1 ELSE 0 END) AS queued, "
    "SUM(CASE WHEN state = 'running' THEN 1 ELSE 0 END) AS running, "
    "SUM(CASE WHEN state = 'succeeded' THEN 1 ELSE 0 END) AS succeeded, "
    "SUM(CASE WHEN state = 'failed' THEN 1 ELSE 0 END) AS failed, "
    "SUM(CASE WHEN state = 'cancelled' THEN 1 ELSE 0 END) AS cancelled "
    "FROM sweep_points GROUP BY sweep_id) p ON p.sweep_id = s.id "
    "WHERE COALESCE(p.points, 0) <> s.total_points OR COALESCE(p.queued, 0) <> s.queued "
    "OR COALESCE(p.running, 0) <> s.running OR COALESCE(p.succeeded, 0) <> s.succeeded "
    "OR COALESCE(p.failed, 0) <> s.failed OR COALESCE(p.cancelled, 0) <> s.cancelled";

// 1 when queue_totals' row `kind` counts the queued and running rows of `table`.
std::string queue_totals_check(const std::string& kind, const std::string& table) {
  return "SELECT COUNT(*) FROM queue_totals WHERE kind = '" + kind +
         "' AND queued = (SELECT COUNT(*) FROM " + table +
         " WHERE state = 'queued') AND running = (SELECT COUNT(*) FROM " + table +
         " WHERE state = 'running')";
}

std::unique_ptr<RowSource> open_source(const StoreLocation& location) {
#ifdef FLOATARM_WITH_POSTGRESQL
  if (location.kind == StoreLocation::Kind::Postgresql) return postgres_source(location);
#endif
  return sqlite_source(location.text);
}

std::unique_ptr<RowSink> open_sink(const StoreLocation& location) {
#ifdef FLOATARM_WITH_POSTGRESQL
  if (location.kind == StoreLocation::Kind::Postgresql) return postgres_sink(location);
#endif
  return sqlite_sink(location.text);
}

bool same_store(const StoreLocation& a, const StoreLocation& b) {
  if (a.kind != b.kind) return false;
  if (a.text == b.text) return true;
  if (a.kind != StoreLocation::Kind::SqliteFile) return false;
  std::error_code error;
  return std::filesystem::equivalent(a.text, b.text, error);
}

// Both stores at the latest schema: open_store migrates. Returns
// {location, backend} of each.
struct Opened {
  std::string location, backend;
};
Opened open_and_migrate(const std::string& location) {
  const std::unique_ptr<Store> store = open_store(location);
  return {store->location(), store->backend()};
}

void check_columns(RowSource& source, RowSink& sink, const Table& table) {
  const std::uint64_t known = table.columns.size();
  const std::uint64_t in_source = source.column_count(table);
  const std::uint64_t in_target = sink.column_count(table);
  if (in_source != known || in_target != known) {
    throw std::runtime_error("store copy: the table " + std::string(table.name) + " has " +
                             std::to_string(in_source) + " columns in " + source.location() + " and " +
                             std::to_string(in_target) + " in " + sink.location() +
                             "; this floatarm copies " + std::to_string(known) +
                             " (a schema it does not know: use the floatarm that wrote it)");
  }
}

}  // namespace

std::span<const Table> copied_tables() { return kTables; }

}  // namespace copy

CopyReport copy_store(const std::string& from, const std::string& to, const CopyOptions& options) {
  using namespace copy;
  const auto start = std::chrono::steady_clock::now();
  const StoreLocation source_location = parse_store_location(from);
  const StoreLocation target_location = parse_store_location(to);
  if (same_store(source_location, target_location)) {
    throw CopyRefused("store copy: --from and --to name the same store (" + source_location.redacted + ")");
  }

  if (source_location.kind == StoreLocation::Kind::SqliteFile &&
      !std::filesystem::exists(source_location.text)) {
    // open_store would create an empty one.
    throw std::invalid_argument("store copy: the source " + source_location.text + " does not exist");
  }

  CopyReport report;
  const Opened source_store = open_and_migrate(from);
  const Opened target_store = open_and_migrate(to);
  report.from = source_store.location;
  report.from_backend = source_store.backend;
  report.to = target_store.location;
  report.to_backend = target_store.backend;

  // The target's transaction first: its emptiness is checked under its locks.
  const std::unique_ptr<RowSink> sink = open_sink(target_location);
  std::string found;
  for (const std::string_view name : kMustBeEmpty) {
    const auto table = std::find_if(kTables.begin(), kTables.end(),
                                    [&](const Table& t) { return t.name == name; });
    const std::uint64_t rows = sink->count(*table);
    if (rows > 0) found += (found.empty() ? "" : ", ") + std::to_string(rows) + " " + std::string(name);
  }
  if (!found.empty()) {
    throw CopyRefused("store copy: the target " + report.to + " is not empty (" + found +
                      "); copy only into a new store; nothing was written");
  }

  const std::unique_ptr<RowSource> source = open_source(source_location);
  std::vector<std::uint64_t> source_rows, target_before;
  std::uint64_t total = 0;
  for (const Table& table : kTables) {
    check_columns(*source, *sink, table);
    source_rows.push_back(source->count(table));
    target_before.push_back(sink->count(table));
    total += source_rows.back();
  }

  const std::uint64_t batch_rows = std::max<std::uint64_t>(options.batch_rows, 1);
  std::uint64_t done = 0;
  if (options.progress) options.progress({kTables.front().name, done, total});
  for (std::size_t t = 0; t < kTables.size(); ++t) {
    const Table& table = kTables[t];
    std::uint64_t copied = 0, running = 0;
    source->read(table, std::min(batch_rows, table.max_batch), [&](std::vector<Row>& rows) {
      if (table.lease_column >= 0) {
        for (Row& row : rows) {
          // Running: copied with its lease passed. Other states have lease 0 already.
          if (row[static_cast<std::size_t>(table.state_column)].text == "running") ++running;
          row[static_cast<std::size_t>(table.lease_column)].integer = 0;
        }
      }
      sink->insert(table, rows);
      copied += rows.size();
      done += rows.size();
      if (options.progress) options.progress({table.name, done, total});
    });
    if (table.name == "jobs") report.running_jobs = running;
    if (table.name == "sweep_points") report.running_points = running;
    if (table.name == "studies") report.running_studies = running;
    if (copied != source_rows[t]) {
      throw std::runtime_error("store copy: read " + std::to_string(copied) + " rows of " +
                               std::string(table.name) + " from " + report.from + ", which counted " +
                               std::to_string(source_rows[t]) + "; nothing was written");
    }
    report.tables.push_back({std::string(table.name), copied});
    report.rows += copied;
  }

  // What the target holds now, before it commits.
  for (std::size_t t = 0; t < kTables.size(); ++t) {
    const std::uint64_t rows = sink->count(kTables[t]);
    if (rows != target_before[t] + source_rows[t]) {
      throw std::runtime_error("store copy: " + std::string(kTables[t].name) + " in " + report.to +
                               " holds " + std::to_string(rows) + " rows after copying " +
                               std::to_string(source_rows[t]) + "; nothing was written");
    }
  }
  if (const std::int64_t sweep = sink->query_int(kSweepCountersCheck); sweep != 0) {
    throw std::runtime_error("store copy: the point counters of sweep " + std::to_string(sweep) +
                             " differ from its points (in " + report.from +
                             " already); nothing was written");
  }
  if (sink->query_int(queue_totals_check("job", "jobs")) != 1 ||
      sink->query_int(queue_totals_check("study", "studies")) != 1) {
    throw std::runtime_error("store copy: queue_totals in " + report.to +
                             " differ from the queued and running jobs and studies; nothing was written");
  }
  sink->commit();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace floatarm::server::store
