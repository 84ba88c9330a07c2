// A throwaway PostgreSQL server for tests (postgres_server.hpp).
#include "postgres_server.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <pwd.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

extern char** environ;

namespace floatarm::testing {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDefaultBindir = "/usr/lib/postgresql/15/bin";

std::string trim(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::size_t start = 0;
  while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
  return text.substr(start);
}

std::string read_file_tail(const std::string& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > bytes ? text.substr(text.size() - bytes) : text;
}

// Runs argv (searched on PATH) with stdout and stderr appended to `log`;
// returns its exit status (-1 if it could not be run or was killed).
int run(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string find_bindir() {
  std::string bindir;
  if (FILE* pipe = popen("pg_config --bindir 2>/dev/null", "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) bindir += buffer;
    pclose(pipe);
  }
  bindir = trim(bindir);
  std::error_code ignored;
  if (!bindir.empty() && fs::exists(fs::path(bindir) / "initdb", ignored)) return bindir;
  if (fs::exists(fs::path(kDefaultBindir) / "initdb", ignored)) return kDefaultBindir;
  throw PostgresUnavailable("no initdb in `pg_config --bindir` (" +
                            (bindir.empty() ? std::string("pg_config not found") : bindir) +
                            ") nor in " + kDefaultBindir + " (install postgresql-15)");
}

// A value in libpq's keyword form: quoted, with ' and \ escaped.
std::string quote_conninfo(const std::string& value) {
  std::string out = "'";
  for (const char c : value) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}

std::string percent_encode(const std::string& value) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : value) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string quote_identifier(const std::string& name) {
  std::string out = "\"";
  for (const char c : name) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// A connection of its own, closed on scope exit.
class Connection {
 public:
  explicit Connection(const std::string& conninfo) : conn_(PQconnectdb(conninfo.c_str())) {
    if (PQstatus(conn_) != CONNECTION_OK) {
      const std::string message = trim(PQerrorMessage(conn_));
      PQfinish(conn_);
      conn_ = nullptr;
      throw std::runtime_error("cannot connect to PostgreSQL: " + message);
    }
  }
  ~Connection() {
    if (conn_ != nullptr) PQfinish(conn_);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // The first column of the first row ("" when no row); throws on an error.
  std::string run(const std::string& sql) {
    PGresult* result = PQexec(conn_, sql.c_str());
    const ExecStatusType status = PQresultStatus(result);
    if (status != PGRES_TUPLES_OK && status != PGRES_COMMAND_OK) {
      const std::string message = trim(PQresultErrorMessage(result));
      PQclear(result);
      throw std::runtime_error("PostgreSQL: " + sql + ": " + message);
    }
    std::string value;
    if (status == PGRES_TUPLES_OK && PQntuples(result) > 0 && PQnfields(result) > 0 &&
        !PQgetisnull(result, 0, 0)) {
      value = PQgetvalue(result, 0, 0);
    }
    PQclear(result);
    return value;
  }

 private:
  PGconn* conn_ = nullptr;
};

}  // namespace

PostgresServer::PostgresServer() : owned_(true) {
  bindir_ = find_bindir();
  uid_t uid = geteuid();
  gid_t gid = getegid();
  if (geteuid() == 0) {
    // initdb and postgres refuse to run as root: the server runs as `postgres`.
    const passwd* pw = getpwnam("postgres");
    if (pw == nullptr) {
      throw PostgresUnavailable("running as root and there is no `postgres` user to run the "
                                "server as (install postgresql-15)");
    }
    as_postgres_user_ = true;
    uid = pw->pw_uid;
    gid = pw->pw_gid;
  }
  // In /tmp (not $TMPDIR): the socket's path must stay under 108 bytes, and
  // the `postgres` user must be able to reach the folder.
  std::string pattern = "/tmp/floatarm-pg-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) {
    throw PostgresUnavailable("cannot create a folder in /tmp: " +
                              std::error_code(errno, std::generic_category()).message());
  }
  folder_ = pattern;
  host_ = folder_;
  if (as_postgres_user_ && chown(folder_.c_str(), uid, gid) != 0) {
    const std::string why = std::error_code(errno, std::generic_category()).message();
    cleanup();
    throw PostgresUnavailable("cannot give " + folder_ + " to the postgres user: " + why);
  }
  start_watchdog();
  // The socket lives in this private folder and there is no TCP listener, so
  // no other server can hold the port: any number is free here. One derived
  // from the pid tells servers apart in `ps`.
  static std::atomic<int> counter{0};
  port_ = 20000 + static_cast<int>((getpid() * 16 + counter.fetch_add(1)) % 40000);

  std::vector<std::string> initdb;
  if (as_postgres_user_) initdb = {"runuser", "-u", "postgres", "--"};
  initdb.insert(initdb.end(), {bindir_ + "/initdb", "-A", "trust", "-U", "postgres", "-N", "-E",
                               "UTF8", "--locale=C", "-D", folder_ + "/data"});
  const std::string log = folder_ + "/initdb.log";
  if (run(initdb, log) != 0) {
    const std::string output = read_file_tail(log, 2000);
    cleanup();  // not yet running: removes the folder
    throw PostgresUnavailable("initdb failed: " + output);
  }
  try {
    start();
  } catch (...) {
    cleanup();
    throw;
  }
}

std::unique_ptr<PostgresServer> PostgresServer::attach(const std::string& conninfo) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(conninfo.c_str(), &error);
  if (options == nullptr) {
    const std::string message = error ? trim(error) : "out of memory";
    PQfreemem(error);
    throw PostgresUnavailable("FLOATARM_TEST_POSTGRES is not a conninfo: " + message);
  }
  std::unique_ptr<PostgresServer> server(new PostgresServer(Attached{}));
  for (PQconninfoOption* option = options; option->keyword != nullptr; ++option) {
    if (option->val == nullptr || *option->val == '\0') continue;
    const std::string keyword = option->keyword;
    if (keyword == "host") server->host_ = option->val;
    if (keyword == "port") server->port_ = std::atoi(option->val);
    if (keyword == "user") server->user_ = option->val;
  }
  PQconninfoFree(options);
  if (server->host_.empty() || server->port_ == 0) {
    throw PostgresUnavailable("FLOATARM_TEST_POSTGRES names no host and port: " + conninfo);
  }
  try {
    Connection probe(server->conninfo("postgres"));
    probe.run("SELECT 1");
  } catch (const std::exception& e) {
    throw PostgresUnavailable(std::string("FLOATARM_TEST_POSTGRES: ") + e.what());
  }
  server->running_ = true;
  return server;
}

PostgresServer::~PostgresServer() { cleanup(); }

void PostgresServer::cleanup() {
  if (!owned_) return;
  if (running_) {
    std::vector<std::string> args;
    if (as_postgres_user_) args = {"runuser", "-u", "postgres", "--"};
    args.insert(args.end(),
                {bindir_ + "/pg_ctl", "-D", folder_ + "/data", "-m", "immediate", "-w", "stop"});
    run(args, "/dev/null");
    running_ = false;
  }
  if (!folder_.empty()) {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
    folder_.clear();
  }
  if (watchdog_fd_ >= 0) {
    // One byte: the watchdog exits without cleaning up (done above).
    const char done = 1;
    [[maybe_unused]] const ssize_t written = write(watchdog_fd_, &done, 1);
    close(watchdog_fd_);
    watchdog_fd_ = -1;
    int status = 0;
    waitpid(static_cast<pid_t>(watchdog_pid_), &status, 0);
  }
}

// A child that waits on a pipe: this process's end closes when it exits in any
// way (a crash, a ctest timeout's kill), and then the child stops the server
// and removes the folder, so no server outlives its test process.
void PostgresServer::start_watchdog() {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return;  // no watchdog: the destructor still cleans up
  std::string script = (as_postgres_user_ ? "runuser -u postgres -- " : "") + bindir_ +
                       "/pg_ctl -D '" + folder_ + "/data' -m immediate -w stop >/dev/null 2>&1; " +
                       "rm -rf '" + folder_ + "'";
  const char* argv[] = {"/bin/sh", "-c", script.c_str(), nullptr};
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return;
  }
  if (pid == 0) {
    // Only async-signal-safe calls until exec. Its own session: a kill of
    // the test's process group leaves it to clean up.
    close(fds[1]);
    setsid();
    char byte = 0;
    ssize_t got = 0;
    do {
      got = read(fds[0], &byte, 1);
    } while (got < 0 && errno == EINTR);
    if (got > 0) _exit(0);  // the destructor cleaned up
    execv("/bin/sh", const_cast<char* const*>(argv));
    _exit(127);
  }
  close(fds[0]);
  watchdog_fd_ = fds[1];
  watchdog_pid_ = pid;
}

void PostgresServer::start() {
  std::vector<std::string> args;
  if (as_postgres_user_) args = {"runuser", "-u", "postgres", "--"};
  args.insert(args.end(),
              {bindir_ + "/pg_ctl", "-D", folder_ + "/data", "-l", folder_ + "/server.log", "-o",
               "-c listen_addresses='' -k " + folder_ + " -p " + std::to_string(port_) +
                   " -c fsync=off -c max_connections=200",
               "-w", "-t", "60", "start"});
  const std::string log = folder_ + "/pg_ctl.log";
  if (run(args, log) != 0) {
    throw PostgresUnavailable("pg_ctl start failed: " + read_file_tail(log, 1000) +
                              "\nserver log: " + log_tail(2000));
  }
  running_ = true;
}

void PostgresServer::crash() {
  if (!owned_) throw std::logic_error("PostgresServer::crash: the server is not this test's");
  std::vector<std::string> args;
  if (as_postgres_user_) args = {"runuser", "-u", "postgres", "--"};
  args.insert(args.end(),
              {bindir_ + "/pg_ctl", "-D", folder_ + "/data", "-m", "immediate", "-w", "stop"});
  if (run(args, folder_ + "/pg_ctl.log") != 0) {
    throw std::runtime_error("pg_ctl stop -m immediate failed: " + log_tail(1000));
  }
  running_ = false;
}

void PostgresServer::stop() {
  if (!owned_) throw std::logic_error("PostgresServer::stop: the server is not this test's");
  if (!running_) return;
  std::vector<std::string> args;
  if (as_postgres_user_) args = {"runuser", "-u", "postgres", "--"};
  args.insert(args.end(),
              {bindir_ + "/pg_ctl", "-D", folder_ + "/data", "-m", "fast", "-w", "stop"});
  if (run(args, folder_ + "/pg_ctl.log") != 0) {
    throw std::runtime_error("pg_ctl stop failed: " + log_tail(1000));
  }
  running_ = false;
}

void PostgresServer::restart() {
  if (!owned_) throw std::logic_error("PostgresServer::restart: the server is not this test's");
  if (running_) stop();
  start();
}

std::string PostgresServer::conninfo(const std::string& database) const {
  return "host=" + quote_conninfo(host_) + " port=" + std::to_string(port_) +
         " user=" + quote_conninfo(user_) + " dbname=" + quote_conninfo(database);
}

std::string PostgresServer::uri(const std::string& database) const {
  return "postgresql://" + percent_encode(user_) + "@/" + percent_encode(database) +
         "?host=" + percent_encode(host_) + "&port=" + std::to_string(port_);
}

std::string PostgresServer::create_database(const std::string& hint) {
  static std::atomic<int> counter{0};
  std::string name = "t";
  for (const char c : hint) {
    if (name.size() >= 40) break;
    const unsigned char u = static_cast<unsigned char>(c);
    name += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '_';
  }
  // Appended piece by piece: GCC 12 at -O2 warns (-Wrestrict, a false
  // positive) on "_" + std::to_string(...).
  name += '_';
  name += std::to_string(getpid());
  name += '_';
  name += std::to_string(counter.fetch_add(1));
  Connection admin(conninfo("postgres"));
  admin.run("CREATE DATABASE " + quote_identifier(name));
  return name;
}

void PostgresServer::drop_database(const std::string& name) {
  Connection admin(conninfo("postgres"));
  admin.run("DROP DATABASE IF EXISTS " + quote_identifier(name) + " WITH (FORCE)");
}

std::string PostgresServer::query_value(const std::string& database,
                                        const std::string& sql) const {
  Connection connection(conninfo(database));
  return connection.run(sql);
}

void PostgresServer::exec(const std::string& database, const std::string& sql) const {
  Connection connection(conninfo(database));
  connection.run(sql);
}

std::string PostgresServer::log_tail(std::size_t bytes) const {
  if (folder_.empty()) return "";
  return read_file_tail(folder_ + "/server.log", bytes);
}

PostgresServer* shared_postgres(std::string* why_not) {
  struct Shared {
    std::unique_ptr<PostgresServer> server;
    std::string why;
  };
  static Shared shared = [] {
    Shared made;
    try {
      const char* named = std::getenv("FLOATARM_TEST_POSTGRES");
      if (named != nullptr && *named != '\0') {
        made.server = PostgresServer::attach(named);
      } else {
        made.server = std::make_unique<PostgresServer>();
      }
    } catch (const std::exception& e) {
      made.why = e.what();
    }
    return made;
  }();
  if (!shared.server && why_not != nullptr) *why_not = shared.why;
  return shared.server.get();
}

bool postgres_required() {
  const char* value = std::getenv("FLOATARM_REQUIRE_POSTGRES");
  return value != nullptr && std::string(value) == "1";
}

TestDatabase::TestDatabase(PostgresServer& server, const std::string& hint)
    : server_(server), name_(server.create_database(hint)) {}

TestDatabase::~TestDatabase() {
  try {
    if (server_.running()) server_.drop_database(name_);
  } catch (...) {
    // A database left behind goes with its server.
  }
}

std::string current_test_hint() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info == nullptr) return "test";
  return std::string(info->name());
}

}  // namespace floatarm::testing
