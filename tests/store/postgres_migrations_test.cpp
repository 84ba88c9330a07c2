// The PostgreSQL schema's migrations from an older version, on a database of
// the test's own (tests/support/postgres_server.hpp). PostgreSQL's migration
// 1 creates version 4 at once, so a version-4 database is made here by
// taking migration 5 back by hand: what it added dropped, its row in
// schema_migrations deleted.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "floatarm/server/store/store.hpp"
#include "migrations.hpp"
#include "postgres_database_test.hpp"
#include "store_test_support.hpp"

namespace floatarm::server::store {
namespace {

using PostgresMigrations = testing::PostgresDatabaseTest;

TEST_F(PostgresMigrations, AVersionFourDatabaseKeepsItsSweepsAsUsersSweeps) {
  open_store(database_->conninfo());  // the latest schema
  exec("DROP INDEX sweeps_by_study; "
       "ALTER TABLE sweeps DROP COLUMN study_id, DROP COLUMN grid_key; "
       "DELETE FROM schema_migrations WHERE version = 5;");
  ASSERT_EQ(query("SELECT MAX(version) FROM schema_migrations"), "4");
  // A sweep as version 4 wrote it, half done.
  exec("INSERT INTO sweeps (id, spec_json, total_points, created_ms, state, queued, succeeded) "
       "VALUES (3, '{}', 2, 1, 'running', 1, 1);"
       "INSERT INTO sweep_points (sweep_id, point_index, mass_ratio, target_x_m, target_y_m, "
       "target_z_m, schedule_index, state) VALUES "
       "(3, 0, 1, 0, 0, 0, 0, 'succeeded'), (3, 1, 1, 0, 0, 0, 0, 'queued');"
       "SELECT setval(pg_get_serial_sequence('sweeps', 'id'), 3);");

  auto store = open_store(database_->conninfo());
  EXPECT_EQ(store->schema_version(), latest_schema_version()) << "numbered as SQLite's";
  EXPECT_EQ(query("SELECT MAX(version) FROM schema_migrations"),
            std::to_string(latest_schema_version()));
  const auto sweep = store->sweep(3);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->study_id, 0) << "every older sweep is a user's";
  EXPECT_EQ(sweep->counts.queued, 1u);
  EXPECT_EQ(store->sweeps(std::nullopt, Page{}).total, 1u);
  ASSERT_EQ(store->queued_sweeps().size(), 1u);
  EXPECT_EQ(query("SELECT grid_key FROM sweeps WHERE id = 3"), "");
  // Study sweeps work on the migrated database, one per key.
  const std::int64_t study = store->insert_study("{}", 3);
  const std::int64_t grid = store->study_sweep(study, "grid", "{}", testing::grid_points(2));
  EXPECT_EQ(store->study_sweep(study, "grid", "{}", testing::grid_points(2)), grid);
  EXPECT_EQ(query("SELECT COUNT(*) FROM sweeps WHERE study_id <> 0"), "1");
  EXPECT_EQ(store->sweeps(std::nullopt, Page{}).total, 1u);
}

}  // namespace
}  // namespace floatarm::server::store
