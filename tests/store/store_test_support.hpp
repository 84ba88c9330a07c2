#pragma once
// Shared by the store tests: a unique temporary folder removed afterwards,
// and direct SQL reads that check the store's counters against its rows.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "floatarm/server/store/sqlite_store.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::store::testing {

// A unique temporary folder removed afterwards (tests/support/temp_folder.hpp).
class TempFolder : public floatarm::testing::TempFolder {
 public:
  TempFolder() : floatarm::testing::TempFolder("floatarm-store-test") {}
};

// One integer from a query on its own connection (independent of the Store's code).
inline std::int64_t query_int(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("test: cannot open " + db_path);
  }
  sqlite3_stmt* stmt = nullptr;
  std::int64_t value = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    value = sqlite3_column_int64(stmt, 0);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

inline void exec_sql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  const std::string error = message ? message : "";
  sqlite3_free(message);
  sqlite3_close(db);
  if (rc != SQLITE_OK) throw std::runtime_error("test: " + sql + ": " + error);
}

// Point rows of a sweep in a state, counted directly.
inline std::uint64_t count_points(const std::string& db_path, std::int64_t sweep_id, State state) {
  return static_cast<std::uint64_t>(query_int(
      db_path, "SELECT COUNT(*) FROM sweep_points WHERE sweep_id = " + std::to_string(sweep_id) +
                   " AND state = '" + std::string(to_string(state)) + "'"));
}

// A sweep's counters equal COUNT(*) by state.
inline ::testing::AssertionResult counters_match_rows(SqliteStore& store, std::int64_t sweep_id) {
  const auto sweep = store.sweep(sweep_id);
  if (!sweep) return ::testing::AssertionFailure() << "no sweep " << sweep_id;
  const PointCounts& c = sweep->counts;
  const std::string& db = store.path();
  const std::uint64_t rows[] = {
      count_points(db, sweep_id, State::Queued), count_points(db, sweep_id, State::Running),
      count_points(db, sweep_id, State::Succeeded), count_points(db, sweep_id, State::Failed),
      count_points(db, sweep_id, State::Cancelled)};
  const std::uint64_t counters[] = {c.queued, c.running, c.succeeded, c.failed, c.cancelled};
  for (int i = 0; i < 5; ++i) {
    if (rows[i] != counters[i]) {
      return ::testing::AssertionFailure() << to_string(static_cast<State>(i)) << ": counter "
                                           << counters[i] << ", rows " << rows[i];
    }
  }
  if (c.total() != sweep->total_points) {
    return ::testing::AssertionFailure()
           << "counters sum to " << c.total() << ", total_points " << sweep->total_points;
  }
  return ::testing::AssertionSuccess();
}

// A grid of n points: mass ratios cycle fastest, then targets, then schedules.
inline std::vector<NewPoint> grid_points(std::uint64_t n) {
  std::vector<NewPoint> points;
  points.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    NewPoint p;
    p.index = i;
    p.mass_ratio = 1.0 + static_cast<double>(i % 5) * 0.5;
    p.target_x_m = 0.1 * static_cast<double>((i / 5) % 4);
    p.target_y_m = -0.3 + 0.2 * static_cast<double>((i / 20) % 3);
    p.target_z_m = 0.0;
    p.schedule_index = static_cast<int>((i / 60) % 3) - 1;
    points.push_back(p);
  }
  return points;
}

// Outcomes of a point claimed once (attempt 1), unless told otherwise.
inline PointOutcome succeeded_outcome(std::uint64_t index, double final_error_m, int attempt = 1) {
  PointOutcome outcome;
  outcome.index = index;
  outcome.attempt = attempt;
  outcome.state = State::Succeeded;
  // The store keeps the codec's document as text; any text will do here.
  outcome.result_json =
      "{\"termination\":\"converged\",\"final_error_m\":" + std::to_string(final_error_m) + "}";
  outcome.wall_time_s = 0.01;
  outcome.cached = (index % 2) == 0;
  return outcome;
}

inline PointOutcome failed_outcome(std::uint64_t index, int attempt = 1) {
  PointOutcome outcome;
  outcome.index = index;
  outcome.attempt = attempt;
  outcome.state = State::Failed;
  outcome.error = "ik failed";
  outcome.error_field = "target";
  return outcome;
}

}  // namespace floatarm::server::store::testing
