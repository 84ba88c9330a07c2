#pragma once
// A throwaway PostgreSQL server for tests: a private cluster in a temporary
// folder (initdb -A trust -U postgres), listening on a Unix socket in that
// folder only (listen_addresses=''), so it never meets the machine's own
// clusters. Each test takes a database of its own (create_database), so tests
// stay independent while the server, whose initdb costs most, is shared.
//
// shared_postgres() is the one server of a test process: the one named by
// FLOATARM_TEST_POSTGRES (a conninfo; scripts/with-postgres.sh starts one for
// a whole ctest run, so the processes ctest runs per test share it), else one
// started on first use and stopped when the process exits. A test that needs
// to crash or restart its server starts a PostgresServer of its own.
//
// When no server can be had, a PostgreSQL test is skipped with the reason
// (a developer machine without PostgreSQL), or fails when
// FLOATARM_REQUIRE_POSTGRES=1 (scripts/test.sh, which CI runs):
// FLOATARM_POSTGRES_OR_SKIP.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace floatarm::testing {

// Why a server could not be started or reached.
class PostgresUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PostgresServer {
 public:
  // Starts a private server (initdb, pg_ctl start -w). Throws
  // PostgresUnavailable naming the step that failed and its output.
  PostgresServer();
  // A running server named by a libpq conninfo, not owned: crash, restart
  // and stop throw, and the destructor leaves it running.
  static std::unique_ptr<PostgresServer> attach(const std::string& conninfo);
  // Stops an owned server and removes its folder (also after a failed test;
  // a watchdog process does the same if this process dies without it).
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  bool owned() const { return owned_; }
  const std::string& host() const { return host_; }  // the socket folder
  int port() const { return port_; }
  const std::string& user() const { return user_; }

  // libpq keyword form and URI form of `database` on this server.
  std::string conninfo(const std::string& database) const;
  std::string uri(const std::string& database) const;

  // A new empty database with a unique name made from `hint` (e.g. the test's
  // name); returns the name.
  std::string create_database(const std::string& hint = "test");
  // Drops it, closing any connection still open to it (no error if absent).
  void drop_database(const std::string& name);
  // One value from `sql` on `database`, on a connection of its own (a probe
  // independent of the code under test); throws on an SQL error.
  std::string query_value(const std::string& database, const std::string& sql) const;
  void exec(const std::string& database, const std::string& sql) const;

  // pg_ctl stop -m immediate: every backend is killed at once, as in a crash
  // of the database machine; restart() recovers from the WAL.
  void crash();
  void restart();
  void stop();  // a clean (fast) stop
  bool running() const { return running_; }

  // The last lines of the server's log, for failure messages.
  std::string log_tail(std::size_t bytes = 4000) const;

 private:
  struct Attached {};
  explicit PostgresServer(Attached) {}
  void start();
  void cleanup();  // stop if running, remove the folder, release the watchdog
  void start_watchdog();

  bool owned_ = false;
  bool running_ = false;
  std::string bindir_;
  std::string folder_;  // owned: holds data/, the socket and server.log
  std::string host_;
  int port_ = 0;
  std::string user_ = "postgres";
  bool as_postgres_user_ = false;  // root: run the server's programs via runuser
  int watchdog_fd_ = -1;
  long watchdog_pid_ = -1;
};

// The test process's shared server (see above), or nullptr with the reason
// in *why_not. Started at most once; stopped at exit.
PostgresServer* shared_postgres(std::string* why_not);

// Whether FLOATARM_REQUIRE_POSTGRES=1: a missing server is then a failure.
bool postgres_required();

// A fresh database on the shared server for one test, dropped afterwards.
class TestDatabase {
 public:
  TestDatabase(PostgresServer& server, const std::string& hint);
  ~TestDatabase();
  TestDatabase(const TestDatabase&) = delete;
  TestDatabase& operator=(const TestDatabase&) = delete;

  PostgresServer& server() const { return server_; }
  const std::string& name() const { return name_; }
  std::string conninfo() const { return server_.conninfo(name_); }
  std::string uri() const { return server_.uri(name_); }

 private:
  PostgresServer& server_;
  std::string name_;
};

// The current gtest test's name as a database name hint.
std::string current_test_hint();

}  // namespace floatarm::testing

// In a test body or SetUp (it returns from that function): sets `server`
// (a PostgresServer*) to the shared server, or skips the test with the reason,
// or fails it when FLOATARM_REQUIRE_POSTGRES=1.
#define FLOATARM_POSTGRES_OR_SKIP(server)                                              \
  do {                                                                                 \
    std::string floatarm_pg_why_;                                                      \
    server = ::floatarm::testing::shared_postgres(&floatarm_pg_why_);                  \
    if (server == nullptr) {                                                           \
      if (::floatarm::testing::postgres_required()) {                                  \
        FAIL() << "PostgreSQL is required (FLOATARM_REQUIRE_POSTGRES=1) and none "     \
                  "could be started: "                                                 \
               << floatarm_pg_why_;                                                    \
      }                                                                                \
      GTEST_SKIP() << "no PostgreSQL server for this test (set FLOATARM_TEST_POSTGRES " \
                      "or install postgresql-15): "                                    \
                   << floatarm_pg_why_;                                                \
    }                                                                                  \
  } while (false)
