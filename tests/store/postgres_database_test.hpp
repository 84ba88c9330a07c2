#pragma once
// A test with a PostgreSQL database of its own on the shared test server
// (tests/support/postgres_server.hpp), skipped (or failed, when
// FLOATARM_REQUIRE_POSTGRES is set) without one; dropped after the test.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "postgres_server.hpp"

namespace floatarm::server::store::testing {

class PostgresDatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    FLOATARM_POSTGRES_OR_SKIP(server_);
    database_ = std::make_unique<floatarm::testing::TestDatabase>(
        *server_, floatarm::testing::current_test_hint());
  }
  void TearDown() override { database_.reset(); }

  void exec(const std::string& sql) { server_->exec(database_->name(), sql); }
  std::string query(const std::string& sql) { return server_->query_value(database_->name(), sql); }

  floatarm::testing::PostgresServer* server_ = nullptr;
  std::unique_ptr<floatarm::testing::TestDatabase> database_;
};

}  // namespace floatarm::server::store::testing
