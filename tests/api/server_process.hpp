#pragma once
// A real `floatarm serve` process for the API tests and the HTTP benchmark:
// started with fork and exec on an ephemeral port (`--port 0`) and a database in
// a temporary folder, its port read from the line it prints on stdout, stopped
// with SIGTERM (SIGKILL after a timeout) or killed with SIGKILL. Header-only,
// so bench/api_bench.cpp includes it without a library of its own.
//
// Every wait here is bounded: a server that never prints its port, never exits
// or never finishes a job makes a test fail with what it last saw, not hang.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>


#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace floatarm::apitest {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh folder under the system's temporary directory, removed with
// everything in it when the object goes.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "floatarm_api") {
    std::string pattern = (fs::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("mkdtemp failed: " + std::string(std::strerror(errno)));
    }
    path_ = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

// One HTTP exchange: the status (0 when there was no response at all), the
// body, the headers, and the body parsed as JSON on demand.
struct Reply {
  int status = 0;
  std::string body;
  httplib::Headers headers;
  std::string transport_error;  // set when status == 0

  Json json() const {
    try {
      return Json::parse(body);
    } catch (const std::exception& e) {
      throw std::runtime_error("response body is not JSON (" + std::string(e.what()) +
                               "), status " + std::to_string(status) + ": " + body.substr(0, 400));
    }
  }
  bool is_json() const { return Json::accept(body); }
  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
  std::string describe() const {
    if (status == 0) return "no response (" + transport_error + ")";
    return "status " + std::to_string(status) + ", body " + body.substr(0, 600);
  }
};

// A thin client: one connection per object (httplib::Client is not shared
// between threads), JSON bodies, an optional bearer token.
class Api {
 public:
  Api(std::string host, int port) : client_(std::make_unique<httplib::Client>(host, port)) {
    client_->set_connection_timeout(5, 0);
    client_->set_read_timeout(60, 0);
    client_->set_write_timeout(30, 0);
    client_->set_keep_alive(true);
    client_->set_tcp_nodelay(true);  // as curl and browsers do
  }

  void set_token(std::string token) { token_ = std::move(token); }
  // Off: headers and body leave in separate segments (Nagle), as with
  // httplib's default client; the server must still read the body.
  void set_tcp_nodelay(bool on) { client_->set_tcp_nodelay(on); }

  Reply get(const std::string& path) { return wrap(client_->Get(path.c_str(), headers())); }

  Reply post(const std::string& path, const std::string& body,
             const std::string& content_type = "application/json") {
    return wrap(client_->Post(path.c_str(), headers(), body, content_type.c_str()));
  }
  Reply post(const std::string& path, const char* body) { return post(path, std::string(body)); }
  Reply post(const std::string& path, const Json& body) { return post(path, body.dump()); }

  // For the token tests: exactly these headers, no configured token.
  Reply post_with_headers(const std::string& path, const std::string& body,
                          const httplib::Headers& extra) {
    return wrap(client_->Post(path.c_str(), extra, body, "application/json"));
  }

 private:
  httplib::Headers headers() const {
    httplib::Headers h;
    if (!token_.empty()) h.emplace("Authorization", "Bearer " + token_);
    return h;
  }
  static Reply wrap(const httplib::Result& result) {
    Reply reply;
    if (!result) {
      reply.transport_error = httplib::to_string(result.error());
      return reply;
    }
    reply.status = result->status;
    reply.body = result->body;
    reply.headers = result->headers;
    return reply;
  }

  std::unique_ptr<httplib::Client> client_;
  std::string token_;
};

struct ServerOptions {
  static ServerOptions with(std::vector<std::string> args, int workers = 2) {
    ServerOptions o;
    o.extra_args = std::move(args);
    o.workers = workers;
    return o;
  }
  int workers = 2;
  // A short lease: what a killed server held comes back a second after the
  // restart, not the default 30 s (the durability tests kill -9 servers).
  std::string lease_s = "1";
  std::vector<std::string> extra_args;               // e.g. {"--token", "t"}
  std::map<std::string, std::string> extra_env;      // added to the environment
  std::chrono::milliseconds start_timeout = 20000ms;
  // Where the stderr files go; empty = the database file's folder. Needed
  // when `db` is a URI (postgresql://...), which has no folder.
  fs::path log_dir;
};

// A process started by spawn_floatarm: its pid and the read end of its stdout.
struct Spawned {
  pid_t pid = -1;
  int stdout_fd = -1;
};

// Starts `args` (args[0] is the program) with stdin from /dev/null, stdout on
// a pipe, stderr into `stderr_path`, in this process's environment less
// FLOATARM_TOKEN (a developer's token must not change what the tests see)
// plus `extra_env`. The child gets SIGKILL when this process dies (Linux's
// parent-death signal), so a test killed without its destructors running (a
// crash, ctest's timeout) leaves no server or worker behind. The signal comes
// when the *thread* that started the child ends: start processes from the
// test's main thread (or one that outlives them). Throws when the program
// cannot be started.
inline Spawned spawn_floatarm(std::vector<std::string> args,
                              const std::map<std::string, std::string>& extra_env,
                              const fs::path& stderr_path) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string key = entry.substr(0, entry.find('='));
    if (key == "FLOATARM_TOKEN" || extra_env.count(key) != 0) continue;
    env_text.push_back(entry);
  }
  for (const auto& [key, value] : extra_env) env_text.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (std::string& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string stderr_file = stderr_path.string();

  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  int report[2];  // the child's errno when it cannot exec; closed by a successful exec
  if (::pipe2(report, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("pipe2 failed");
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    int error = 0;
    if (::getppid() != parent) ::_exit(127);  // the parent died before the prctl
    // Sources above 2 first, so none is overwritten by another's dup2.
    const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const int err = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int sources[3] = {in < 0 ? -1 : ::fcntl(in, F_DUPFD_CLOEXEC, 10),
                            ::fcntl(out[1], F_DUPFD_CLOEXEC, 10),
                            err < 0 ? -1 : ::fcntl(err, F_DUPFD_CLOEXEC, 10)};
    for (int target = 0; target < 3 && error == 0; ++target) {
      if (sources[target] < 0 || ::dup2(sources[target], target) < 0) error = errno != 0 ? errno : EBADF;
    }
    if (error == 0) {
      ::execve(argv[0], argv.data(), envp.data());
      error = errno;
    }
    [[maybe_unused]] const ssize_t written = ::write(report[1], &error, sizeof error);
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(report[1]);
  if (pid < 0) {
    const int error = errno;
    ::close(out[0]);
    ::close(report[0]);
    throw std::runtime_error("fork: " + std::string(std::strerror(error)));
  }
  int error = 0;
  ssize_t got = 0;
  do {
    got = ::read(report[0], &error, sizeof error);
  } while (got < 0 && errno == EINTR);
  ::close(report[0]);
  if (got == static_cast<ssize_t>(sizeof error)) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(out[0]);
    throw std::runtime_error("cannot start " + args[0] + " (stderr " + stderr_file + "): " + std::strerror(error));
  }
  return Spawned{pid, out[0]};
}

// `floatarm serve --db <db> --port 0 --workers N --lease-s S [extra]`, its stdout on a
// pipe (drained by a thread after the port line, so the server never blocks
// on a full pipe), its stderr in a file beside the database.
class ServerProcess {
 public:
  ServerProcess(fs::path cli, fs::path db, ServerOptions options = {})
      : cli_(std::move(cli)), db_(std::move(db)), options_(std::move(options)) {}
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() {
    if (pid_ > 0) kill9();
    join_drain();
  }

  // Starts the process and returns once it printed its port; throws with the
  // server's stderr when it exits first or says nothing within the timeout.
  void start() {
    if (pid_ > 0) throw std::runtime_error("server already running");
    join_drain();
    ++starts_;
    const fs::path logs = options_.log_dir.empty() ? db_.parent_path() : options_.log_dir;
    stderr_path_ = logs / ("server-stderr-" + std::to_string(starts_) + ".txt");

    std::vector<std::string> args = {cli_.string(), "serve", "--db", db_.string(), "--port", "0",
                                     "--workers", std::to_string(options_.workers), "--lease-s",
                                     options_.lease_s};
    args.insert(args.end(), options_.extra_args.begin(), options_.extra_args.end());
    const Spawned spawned = spawn_floatarm(std::move(args), options_.extra_env, stderr_path_);
    const int stdout_fd = spawned.stdout_fd;
    pid_ = spawned.pid;
    exit_status_.reset();

    // Read stdout until the line `floatarm: listening on http://HOST:PORT`.
    const std::string marker = "floatarm: listening on http://";
    std::string out;
    const auto deadline = Clock::now() + options_.start_timeout;
    port_ = 0;
    while (port_ == 0) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) {
        ::close(stdout_fd);
        kill9();
        throw std::runtime_error("the server printed no port within " +
                                 std::to_string(options_.start_timeout.count()) +
                                 " ms; stdout: " + out + "; stderr: " + stderr_text());
      }
      pollfd p{stdout_fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 200)));
      if (ready > 0) {
        char buffer[4096];
        const ssize_t n = ::read(stdout_fd, buffer, sizeof buffer);
        if (n > 0) {
          out.append(buffer, static_cast<std::size_t>(n));
        } else if (n == 0) {  // stdout closed: the server is going away
          ::close(stdout_fd);
          const int status = wait_exit(5000ms);
          throw std::runtime_error("the server closed stdout before printing its port (" +
                                   describe_status(status) + "); stdout: " + out +
                                   "; stderr: " + stderr_text());
        }
      }
      const std::size_t at = out.find(marker);
      if (at != std::string::npos) {
        const std::size_t end = out.find('\n', at);
        if (end != std::string::npos) {
          const std::string address = out.substr(at + marker.size(), end - at - marker.size());
          const std::size_t colon = address.rfind(':');
          host_ = address.substr(0, colon);
          port_ = std::atoi(address.c_str() + colon + 1);
          if (port_ <= 0) {
            ::close(stdout_fd);
            kill9();
            throw std::runtime_error("cannot read a port from: " + out);
          }
        }
      }
      if (port_ == 0 && !alive()) {
        ::close(stdout_fd);
        throw std::runtime_error("the server exited before printing its port (" +
                                 describe_status(*exit_status_) + "); stdout: " + out +
                                 "; stderr: " + stderr_text());
      }
    }
    startup_stdout_ = out;
    drain_ = std::thread([read_fd = stdout_fd] {
      char buffer[4096];
      while (::read(read_fd, buffer, sizeof buffer) > 0) {
      }
      ::close(read_fd);
    });
  }

  int port() const { return port_; }
  const std::string& host() const { return host_; }
  pid_t pid() const { return pid_; }
  const fs::path& db() const { return db_; }
  Api api() const { return Api(host_.empty() ? "127.0.0.1" : host_, port_); }
  std::string stderr_text() const { return read_file(stderr_path_); }

  // SIGTERM, then wait up to `timeout` for the exit (SIGKILL after it).
  // Returns the raw wait status (use exited_with / describe_status).
  int stop(std::chrono::milliseconds timeout = 15000ms) {
    if (pid_ <= 0) return exit_status_.value_or(-1);
    ::kill(pid_, SIGTERM);
    int status = wait_exit(timeout);
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      status = wait_exit(5000ms);
      stop_timed_out_ = true;
    }
    join_drain();
    return status;
  }
  bool stop_timed_out() const { return stop_timed_out_; }

  void kill9() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    wait_exit(10000ms);
    join_drain();
  }

  void send_signal(int signal) const {
    if (pid_ > 0) ::kill(pid_, signal);
  }

  bool alive() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_status_ = status;
      pid_ = -1;
      return false;
    }
    return true;
  }

  // Waits up to `timeout` for the process to end; returns its wait status
  // (or -1 when it is still running).
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (pid_ > 0) {
      if (!alive()) break;
      if (Clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(10ms);
    }
    return exit_status_.value_or(-1);
  }

  static bool exited_with(int status, int code) {
    return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == code;
  }
  static std::string describe_status(int status) {
    if (status < 0) return "still running";
    if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
    return "wait status " + std::to_string(status);
  }

 private:
  void join_drain() {
    if (drain_.joinable()) drain_.join();
  }

  fs::path cli_;
  fs::path db_;
  ServerOptions options_;
  fs::path stderr_path_;
  pid_t pid_ = -1;
  std::optional<int> exit_status_;
  std::string host_;
  int port_ = 0;
  int starts_ = 0;
  bool stop_timed_out_ = false;
  std::string startup_stdout_;
  std::thread drain_;
};

// Polls `fetch` every `period` until `done(value)` holds or `timeout` passes;
// returns the last value and whether the condition held.
template <typename Fetch, typename Done>
auto poll_until(Fetch fetch, Done done, std::chrono::milliseconds timeout,
                std::chrono::milliseconds period = 20ms) -> std::pair<decltype(fetch()), bool> {
  const auto deadline = Clock::now() + timeout;
  while (true) {
    auto value = fetch();
    if (done(value)) return {std::move(value), true};
    if (Clock::now() >= deadline) return {std::move(value), false};
    std::this_thread::sleep_for(period);
  }
}

inline bool is_final_state(const std::string& state) {
  return state == "succeeded" || state == "failed" || state == "cancelled";
}

// GET `path` until its "state" is final (or `state` when given); returns the
// last body (an empty object when the server never answered with JSON).
inline std::pair<Json, bool> wait_for_state(Api& api, const std::string& path,
                                            std::chrono::milliseconds timeout,
                                            const std::string& state = "") {
  return poll_until(
      [&] {
        const Reply r = api.get(path);
        return r.status == 200 && r.is_json() ? r.json() : Json::object();
      },
      [&](const Json& j) {
        if (!j.contains("state") || !j["state"].is_string()) return false;
        const std::string s = j["state"].get<std::string>();
        return state.empty() ? is_final_state(s) : s == state;
      },
      timeout);
}

}  // namespace floatarm::apitest
