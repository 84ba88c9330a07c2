#pragma once
// The store's contract suite runs every test against every backend (store.hpp:
// "tests/store runs one contract suite against every backend"): a test
// fixture derived from StoreContract is instantiated with
// FLOATARM_STORE_BACKENDS(Fixture), once on a temporary SQLite file and once
// on a fresh database of the shared throwaway PostgreSQL server
// (tests/support/postgres_server.hpp). Its test names end in /sqlite or
// /postgresql.
//
// Each backend has a probe that reads the database on a connection of its own
// (sqlite3 on the file, libpq), independently of the store's code, so a test
// can check the store's counters against its rows. The SQL is plain enough to
// mean the same on both.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>

#include "floatarm/server/store/store.hpp"
#include "store_test_support.hpp"
#ifdef FLOATARM_WITH_POSTGRESQL
#include "postgres_server.hpp"
#endif

namespace floatarm::server::store::testing {

enum class Backend { Sqlite, Postgresql };

inline std::string backend_name(Backend backend) {
  return backend == Backend::Sqlite ? "sqlite" : "postgresql";
}

class StoreContract : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::Sqlite) {
      location_ = folder_.file("store.db");
      return;
    }
#ifdef FLOATARM_WITH_POSTGRESQL
    floatarm::testing::PostgresServer* server = nullptr;
    FLOATARM_POSTGRES_OR_SKIP(server);
    database_ = std::make_unique<floatarm::testing::TestDatabase>(
        *server, floatarm::testing::current_test_hint());
    location_ = database_->conninfo();
#else
    GTEST_SKIP() << "this build has no PostgreSQL backend";
#endif
  }

  void TearDown() override {
    // Stores close before their database is dropped.
    store_.reset();
  }

  Backend backend() const { return GetParam(); }
  // What open_store is given: the SQLite file or the PostgreSQL conninfo.
  const std::string& location() const { return location_; }

  // A new store object on this test's database: another "process" when a
  // test opens more than one.
  std::unique_ptr<Store> open(const StoreOptions& options = {}) {
    return open_store(location_, options);
  }

  // The test's first store, opened on first use with `options`.
  Store& store(const StoreOptions& options = {}) {
    if (!store_) store_ = open(options);
    return *store_;
  }
  void close_store() { store_.reset(); }

  // The probe: one integer from `sql`, on a connection of its own.
  std::int64_t query_int(const std::string& sql) {
#ifdef FLOATARM_WITH_POSTGRESQL
    if (backend() == Backend::Postgresql) {
      const std::string value = database_->server().query_value(database_->name(), sql);
      return value.empty() ? -1 : std::stoll(value);
    }
#endif
    return testing::query_int(location_, sql);
  }
  void exec(const std::string& sql) {
#ifdef FLOATARM_WITH_POSTGRESQL
    if (backend() == Backend::Postgresql) {
      database_->server().exec(database_->name(), sql);
      return;
    }
#endif
    exec_sql(location_, sql);
  }

  std::int64_t count_rows(const std::string& table) {
    return query_int("SELECT COUNT(*) FROM " + table);
  }

  std::uint64_t count_points(std::int64_t sweep_id, State state) {
    return static_cast<std::uint64_t>(
        query_int("SELECT COUNT(*) FROM sweep_points WHERE sweep_id = " + std::to_string(sweep_id) +
                  " AND state = '" + std::string(to_string(state)) + "'"));
  }

  // A sweep's counters (read through `reader`) equal COUNT(*) by state of its rows.
  ::testing::AssertionResult counters_match_rows(Store& reader, std::int64_t sweep_id) {
    const auto sweep = reader.sweep(sweep_id);
    if (!sweep) return ::testing::AssertionFailure() << "no sweep " << sweep_id;
    const PointCounts& c = sweep->counts;
    const std::uint64_t counters[] = {c.queued, c.running, c.succeeded, c.failed, c.cancelled};
    for (int i = 0; i < 5; ++i) {
      const State state = static_cast<State>(i);
      const std::uint64_t rows = count_points(sweep_id, state);
      if (rows != counters[i]) {
        return ::testing::AssertionFailure()
               << to_string(state) << ": counter " << counters[i] << ", rows " << rows;
      }
    }
    if (c.total() != sweep->total_points) {
      return ::testing::AssertionFailure()
             << "counters sum to " << c.total() << ", total_points " << sweep->total_points;
    }
    return ::testing::AssertionSuccess();
  }
  ::testing::AssertionResult counters_match_rows(std::int64_t sweep_id) {
    return counters_match_rows(store(), sweep_id);
  }

 private:
  TempFolder folder_;
  std::string location_;
#ifdef FLOATARM_WITH_POSTGRESQL
  std::unique_ptr<floatarm::testing::TestDatabase> database_;
#endif
  std::unique_ptr<Store> store_;
};

struct BackendName {
  std::string operator()(const ::testing::TestParamInfo<Backend>& info) const {
    return backend_name(info.param);
  }
};

}  // namespace floatarm::server::store::testing

#ifdef FLOATARM_WITH_POSTGRESQL
#define FLOATARM_STORE_BACKEND_VALUES                                \
  ::testing::Values(::floatarm::server::store::testing::Backend::Sqlite, \
                    ::floatarm::server::store::testing::Backend::Postgresql)
#else
#define FLOATARM_STORE_BACKEND_VALUES \
  ::testing::Values(::floatarm::server::store::testing::Backend::Sqlite)
#endif

// Runs every TEST_P of `fixture` on each backend of this build.
#define FLOATARM_STORE_BACKENDS(fixture)                           \
  INSTANTIATE_TEST_SUITE_P(Backends, fixture, FLOATARM_STORE_BACKEND_VALUES, \
                           ::floatarm::server::store::testing::BackendName())
