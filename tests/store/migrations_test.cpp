// Opening files: fresh, reopened, from newer code, and where nothing can be written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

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

}  // namespace
}  // namespace floatarm::server::store
