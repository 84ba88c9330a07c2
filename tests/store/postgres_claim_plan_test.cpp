// The plan of a claim on PostgreSQL after a large sweep arrives. Without
// statistics that count its points the planner took the queued index for a
// few rows and claimed 8 points by reading and sorting all 200 000 queued
// ones (65 ms a claim instead of 0.7 ms) until autovacuum analysed the table
// a minute or more later. admit_sweep now refreshes them (sweeps.cpp); the
// claim's LIMIT is a constant of its statement, so the plan PostgreSQL
// prepares once for every later claim reads the index in order too.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "floatarm/server/store/store.hpp"
#include "postgres_database_test.hpp"
#include "store_test_support.hpp"

namespace floatarm::server::store {
namespace {

using PostgresClaimPlan = testing::PostgresDatabaseTest;

std::vector<NewPoint> many_points(std::uint64_t n) {
  std::vector<NewPoint> points(n);
  for (std::uint64_t i = 0; i < n; ++i) points[i].index = i;
  return points;
}

TEST_F(PostgresClaimPlan, ALargeSweepIsCountedByThePlannerAndClaimedThroughTheIndexInOrder) {
  auto store = open_store(database_->conninfo());
  const std::int64_t sweep = store->insert_sweep("{}", many_points(20000));
  // The statistics count the new points (reltuples is -1 before any ANALYZE).
  EXPECT_GE(std::stod(query("SELECT reltuples FROM pg_class WHERE oid = 'sweep_points'::regclass")),
            15000.0);
  // The claim's point scan as a prepared statement's generic plan (the
  // sweep a parameter, as the store runs it after five executions): the
  // queued index in order, no sort of the whole queue.
  exec(R"sql(
CREATE FUNCTION claim_plan(sweep bigint) RETURNS text LANGUAGE plpgsql AS $$
DECLARE line text; plan text := '';
BEGIN
  SET LOCAL plan_cache_mode = force_generic_plan;
  EXECUTE 'PREPARE pick(bigint) AS SELECT point_index FROM sweep_points WHERE sweep_id = $1 '
          'AND state = ''queued'' ORDER BY point_index LIMIT 8 FOR UPDATE SKIP LOCKED';
  FOR line IN EXECUTE 'EXPLAIN EXECUTE pick(' || sweep || ')' LOOP plan := plan || line || E'\n'; END LOOP;
  DEALLOCATE pick;
  RETURN plan;
END $$;)sql");
  const std::string plan = query("SELECT claim_plan(" + std::to_string(sweep) + ")");
  EXPECT_NE(plan.find("Index Scan using sweep_points_queued"), std::string::npos) << plan;
  EXPECT_EQ(plan.find("Sort"), std::string::npos) << plan;
  // And the store's claims take the lowest queued points, batch after batch.
  for (int k = 0; k < 20; ++k) {
    const std::vector<PointRow> claimed = store->claim_points(sweep, "w", 8);
    ASSERT_EQ(claimed.size(), 8u);
    EXPECT_EQ(claimed.front().index, static_cast<std::uint64_t>(8 * k));
  }
}

}  // namespace
}  // namespace floatarm::server::store
