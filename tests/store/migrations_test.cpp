// Opening files: fresh, reopened, from newer code, and where nothing can be written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "migrations.hpp"
#include "store_test_support.hpp"

namespace floatarm::server::store {
namespace {

using testing::TempFolder;

TEST(StoreMigrations, FreshFileGetsTheLatestVersionAndItsPragmas) {
  TempFolder folder;
  const std::string path = folder.file("nested/folder/fresh.db");
  SqliteStore store(path);
  EXPECT_GE(store.schema_version(), 1);
  EXPECT_EQ(testing::query_int(path, "PRAGMA user_version"), store.schema_version());
  EXPECT_EQ(store.path(), path);
  EXPECT_EQ(
      testing::query_int(path,
                         "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                         "('jobs', 'job_trajectories', 'sweeps', 'sweep_points', 'studies', "
                         "'study_evaluations')"),
      6);
  // WAL is a property of the file, so a fresh connection sees it.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &stmt, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST(StoreMigrations, ReopeningAtTheLatestVersionChangesNothing) {
  TempFolder folder;
  const std::string path = folder.file("reopen.db");
  std::int64_t job = 0;
  int version = 0;
  {
    SqliteStore store(path);
    version = store.schema_version();
    job = store.insert_job("{\"a\":1}");
  }
  const auto schema_before = testing::query_int(path, "PRAGMA schema_version");
  SqliteStore store(path);
  EXPECT_EQ(store.schema_version(), version);
  // PRAGMA schema_version moves on every schema change, so no migration ran.
  EXPECT_EQ(testing::query_int(path, "PRAGMA schema_version"), schema_before);
  ASSERT_TRUE(store.job(job).has_value());
  EXPECT_EQ(store.job(job)->spec_json, "{\"a\":1}");
}

TEST(StoreMigrations, AFileFromNewerCodeIsRefused) {
  TempFolder folder;
  const std::string path = folder.file("newer.db");
  int version = 0;
  {
    SqliteStore store(path);
    version = store.schema_version();
  }
  testing::exec_sql(path, "PRAGMA user_version = " + std::to_string(version + 1));
  try {
    SqliteStore store(path);
    FAIL() << "a newer schema was accepted";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("schema version " + std::to_string(version + 1)), std::string::npos)
        << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}

// One text value from a query on its own connection.
std::string query_text(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* stmt = nullptr;
  std::string value = "<no row>";
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(stmt, 0);
    value = text ? reinterpret_cast<const char*>(text) : "<null>";
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

TEST(StoreMigrations, AVersionOneFileIsMigratedWithItsPointsRewrittenAsDocuments) {
  TempFolder folder;
  const std::string path = folder.file("version-1.db");
  // A file as version 1 wrote it: its schema, a sweep and three points.
  testing::exec_sql(path, migrations()[0] + "PRAGMA user_version = 1;");
  testing::exec_sql(
      path,
      "INSERT INTO sweeps (id, spec_json, total_points, created_ms, succeeded, failed, queued) "
      "VALUES (1, '{}', 3, 1, 1, 1, 1);"
      "INSERT INTO sweep_points (sweep_id, point_index, mass_ratio, target_x_m, target_y_m, "
      "target_z_m, schedule_index, state, termination, final_error_m, errors_cm_json, "
      "movements_json, servos, num_updates, energy_j, wall_time_s, cached) VALUES "
      "(1, 0, 3, 0.5, 1, 0, -1, 'succeeded', 'max_servos', 0.1 + 0.2, '[61.0,30.5]', "
      "'[{\"error_m\":0.61,\"completed\":true,\"updates\":14,\"energy_J\":548.25},"
      "{\"error_m\":0.305,\"completed\":true,\"updates\":3,\"energy_J\":1.5}]', 1, 17, "
      "NULL, 0.25, 1),"
      "(1, 1, 3, 1.5, 1, 0, -1, 'failed', '', NULL, '', '', 0, 0, NULL, NULL, 0),"
      "(1, 2, 3, 2.5, 1, 0, -1, 'queued', '', NULL, '', '', 0, 0, NULL, NULL, 0);");
  {
    SqliteStore store(path);
    EXPECT_EQ(store.schema_version(), latest_schema_version());
    const auto page = store.points(1, PointFilter{}, Page{10, 0});
    ASSERT_EQ(page.items.size(), 3u);
    EXPECT_DOUBLE_EQ(page.items[0].wall_time_s, 0.25);
    EXPECT_TRUE(page.items[0].cached);
    EXPECT_EQ(page.items[1].result_json, "") << "a failed point has no result";
    EXPECT_EQ(page.items[2].result_json, "");
    EXPECT_EQ(page.items[0].point.target_x_m, 0.5);
  }
  const std::string point0 = "(SELECT result_json FROM sweep_points WHERE point_index = 0)";
  EXPECT_EQ(query_text(path, "SELECT json_valid(" + point0 + ")"), "1");
  EXPECT_EQ(query_text(path, "SELECT json_extract(" + point0 + ", '$.termination')"),
            "max_servos");
  // Every digit of a double survives: 0.1 + 0.2 is not 0.3.
  EXPECT_EQ(testing::query_int(path, "SELECT json_extract(" + point0 +
                                         ", '$.final_error_m') = 0.1 + 0.2"),
            1);
  EXPECT_EQ(query_text(path, "SELECT json_type(" + point0 + ", '$.energy_J')"), "null");
  EXPECT_EQ(testing::query_int(path, "SELECT json_extract(" + point0 + ", '$.num_updates')"),
            17);
  EXPECT_EQ(testing::query_int(path, "SELECT json_extract(" + point0 + ", '$.servos')"), 1);
  EXPECT_EQ(query_text(path, "SELECT json_extract(" + point0 + ", '$.movements[1].error_m')"),
            "0.305");
  // The projection's columns are gone.
  EXPECT_EQ(testing::query_int(path, "SELECT COUNT(*) FROM pragma_table_info('sweep_points') "
                                     "WHERE name IN ('termination', 'movements_json', 'energy_j')"),
            0);
}

TEST(StoreMigrations, AVersionTwoFileGainsTheIdempotencyKeysAndKeepsItsRows) {
  TempFolder folder;
  const std::string path = folder.file("version-2.db");
  // A file as version 2 wrote it: its schema and a queued job.
  testing::exec_sql(path, migrations()[0] + migrations()[1] + "PRAGMA user_version = 2;");
  testing::exec_sql(path, "INSERT INTO jobs (id, spec_json, created_ms) VALUES (4, '{}', 1);");
  ASSERT_EQ(testing::query_int(path, "SELECT COUNT(*) FROM sqlite_master WHERE name = "
                                     "'idempotency_keys'"),
            0);
  SqliteStore store(path);
  EXPECT_EQ(store.schema_version(), latest_schema_version());
  EXPECT_EQ(testing::query_int(path, "PRAGMA user_version"), latest_schema_version());
  ASSERT_TRUE(store.job(4));
  EXPECT_EQ(store.queued_units(), 1u);
  const Admission keyed =
      store.admit_job("{}", 10, IdempotencyKey{"after-migration", "jobs", "h", 1000});
  ASSERT_TRUE(keyed.id);
  EXPECT_EQ(*keyed.id, 5);
  ASSERT_TRUE(store.key_use("after-migration", 1000));
  EXPECT_EQ(store.key_use("after-migration", 1000)->id, 5);
}

TEST(StoreMigrations, AnUnwritablePathIsAnErrorNamingIt) {
  TempFolder folder;
  // A regular file where the database's folder should be: nothing can be created below it.
  const std::string blocker = folder.file("not-a-folder");
  testing::exec_sql(blocker, "CREATE TABLE t (x)");
  const std::string path = blocker + "/store.db";
  try {
    SqliteStore store(path);
    FAIL() << "opened " << path;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
}

TEST(StoreMigrations, AVersionThreeFileGainsLeasesAndItsRunningRowsComeBack) {
  TempFolder folder;
  const std::string path = folder.file("version-3.db");
  // A file as version 3 wrote it, with a job its stopped server left running
  // (version 3 put such rows back at start-up; leases now do).
  testing::exec_sql(path, migrations()[0] + migrations()[1] + migrations()[2] +
                              "PRAGMA user_version = 3;");
  testing::exec_sql(path,
                    "INSERT INTO jobs (id, spec_json, created_ms, state, attempts, worker, started_ms) "
                    "VALUES (7, '{}', 1, 'running', 1, 'pid 99 worker 1', 2);");
  SqliteStore store(path);
  EXPECT_EQ(store.schema_version(), latest_schema_version());
  EXPECT_EQ(store.job(7)->lease_expires_ms, 0) << "no lease: already passed";
  const RecoveryReport report = store.expire_leases(3);
  EXPECT_EQ(report.jobs_requeued, 1u);
  EXPECT_EQ(store.job(7)->state, State::Queued);
  EXPECT_EQ(store.job(7)->attempts, 1) << "the interrupted attempt stays counted";
  EXPECT_EQ(testing::query_int(path, "SELECT COUNT(*) FROM sqlite_master WHERE name = 'processes'"), 1);
}

TEST(StoreMigrations, AVersionFourFileKeepsItsSweepsAsUsersSweeps) {
  TempFolder folder;
  const std::string path = folder.file("version-4.db");
  // A file as version 4 wrote it, with a sweep half done.
  testing::exec_sql(path, migrations()[0] + migrations()[1] + migrations()[2] + migrations()[3] +
                              "PRAGMA user_version = 4;");
  testing::exec_sql(path,
                    "INSERT INTO sweeps (id, spec_json, total_points, created_ms, state, queued, "
                    "succeeded) VALUES (3, '{}', 2, 1, 'running', 1, 1);"
                    "INSERT INTO sweep_points (sweep_id, point_index, mass_ratio, target_x_m, "
                    "target_y_m, target_z_m, schedule_index, state) VALUES "
                    "(3, 0, 1, 0, 0, 0, 0, 'succeeded'), (3, 1, 1, 0, 0, 0, 0, 'queued');");
  SqliteStore store(path);
  EXPECT_GE(store.schema_version(), 5);
  const auto sweep = store.sweep(3);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->study_id, 0) << "every older sweep is a user's";
  EXPECT_EQ(sweep->counts.queued, 1u);
  EXPECT_EQ(store.sweeps(std::nullopt, Page{}).total, 1u);
  EXPECT_EQ(store.queued_sweeps().size(), 1u);
  // Study sweeps work on the migrated file.
  const std::int64_t study = store.insert_study("{}", 3);
  const std::int64_t grid = store.study_sweep(study, "grid", "{}", testing::grid_points(2));
  EXPECT_EQ(store.study_sweep(study, "grid", "{}", testing::grid_points(2)), grid);
  EXPECT_EQ(store.sweeps(std::nullopt, Page{}).total, 1u);
}

}  // namespace
}  // namespace floatarm::server::store
