// The test harness's throwaway PostgreSQL (tests/support/postgres_server.hpp):
// databases per test are independent, both connection forms reach them, a
// crash loses no committed row, and no server or folder outlives its test
// process, even one that dies without running a destructor.
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "postgres_server.hpp"

namespace floatarm::testing {
namespace {

bool connects(const std::string& conninfo_or_uri) {
  PGconn* conn = PQconnectdb(conninfo_or_uri.c_str());
  const bool ok = PQstatus(conn) == CONNECTION_OK;
  PQfinish(conn);
  return ok;
}

TEST(PostgresHarness, DatabasesPerTestAreIndependentAndBothFormsConnect) {
  PostgresServer* server = nullptr;
  FLOATARM_POSTGRES_OR_SKIP(server);
  TestDatabase a(*server, current_test_hint());
  TestDatabase b(*server, current_test_hint());
  ASSERT_NE(a.name(), b.name());
  EXPECT_TRUE(connects(a.conninfo())) << a.conninfo();
  EXPECT_TRUE(connects(a.uri())) << a.uri();

  server->exec(a.name(), "CREATE TABLE marker (x integer); INSERT INTO marker VALUES (7)");
  EXPECT_EQ(server->query_value(a.name(), "SELECT x FROM marker"), "7");
  // The other database has no such table: a test sees only its own rows.
  EXPECT_EQ(server->query_value(b.name(), "SELECT count(*) FROM pg_tables WHERE tablename = "
                                          "'marker'"),
            "0");
}

TEST(PostgresHarness, DroppedDatabaseIsGone) {
  PostgresServer* server = nullptr;
  FLOATARM_POSTGRES_OR_SKIP(server);
  std::string name;
  {
    TestDatabase db(*server, current_test_hint());
    name = db.name();
    EXPECT_EQ(server->query_value("postgres",
                                  "SELECT count(*) FROM pg_database WHERE datname = '" + name + "'"),
              "1");
  }
  EXPECT_EQ(server->query_value("postgres",
                                "SELECT count(*) FROM pg_database WHERE datname = '" + name + "'"),
            "0");
}

// A private server (not the shared one: it is crashed here).
std::unique_ptr<PostgresServer> private_server_or_skip(std::string* why) {
  try {
    return std::make_unique<PostgresServer>();
  } catch (const PostgresUnavailable& e) {
    *why = e.what();
    return nullptr;
  }
}

#define PRIVATE_SERVER_OR_SKIP(var)                                                  \
  std::string var##_why;                                                             \
  auto var = private_server_or_skip(&var##_why);                                     \
  if (!var) {                                                                        \
    if (postgres_required()) FAIL() << "FLOATARM_REQUIRE_POSTGRES=1: " << var##_why; \
    GTEST_SKIP() << "cannot start a PostgreSQL server: " << var##_why;               \
  }

TEST(PostgresHarness, CrashKeepsCommittedRowsAndRestartRecovers) {
  PRIVATE_SERVER_OR_SKIP(server);
  const std::string db = server->create_database(current_test_hint());
  server->exec(db, "CREATE TABLE t (x integer); INSERT INTO t VALUES (1), (2), (3)");
  server->crash();
  EXPECT_FALSE(server->running());
  EXPECT_FALSE(connects(server->conninfo(db))) << "a crashed server still answers";
  server->restart();
  EXPECT_TRUE(server->running());
  EXPECT_EQ(server->query_value(db, "SELECT sum(x) FROM t"), "6") << server->log_tail();
}

TEST(PostgresHarness, DestructorStopsTheServerAndRemovesItsFolder) {
  std::string folder, conninfo;
  {
    PRIVATE_SERVER_OR_SKIP(server);
    folder = server->host();
    conninfo = server->conninfo("postgres");
    ASSERT_TRUE(std::filesystem::exists(folder));
    ASSERT_TRUE(connects(conninfo));
  }
  EXPECT_FALSE(std::filesystem::exists(folder));
  EXPECT_FALSE(connects(conninfo));
}

// A test process that dies without any destructor (as on a crash or a
// ctest timeout's kill) leaves no server and no folder: the watchdog cleans up.
TEST(PostgresHarness, WatchdogCleansUpAfterAProcessThatDied) {
  {
    // Skip or fail here, in the parent, if no server can be had at all.
    PRIVATE_SERVER_OR_SKIP(probe);
  }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    try {
      auto* server = new PostgresServer();  // never deleted
      const std::string line = server->host() + "\n" + server->conninfo("postgres") + "\n";
      [[maybe_unused]] const ssize_t written = write(fds[1], line.data(), line.size());
    } catch (...) {
    }
    _exit(0);  // no destructors, no atexit handlers
  }
  close(fds[1]);
  std::string text;
  char buffer[512];
  ssize_t got = 0;
  while ((got = read(fds[0], buffer, sizeof buffer)) > 0) text.append(buffer, buffer + got);
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  const std::size_t newline = text.find('\n');
  ASSERT_NE(newline, std::string::npos) << "the child could not start a server";
  const std::string folder = text.substr(0, newline);
  const std::string conninfo = text.substr(newline + 1, text.find('\n', newline + 1) - newline - 1);

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::filesystem::exists(folder) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_FALSE(std::filesystem::exists(folder)) << folder << " outlived its process";
  EXPECT_FALSE(connects(conninfo)) << "the server outlived its process";
}

}  // namespace
}  // namespace floatarm::testing
