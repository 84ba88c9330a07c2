#pragma once
// A real `floatarm worker` process beside ServerProcess (tests/api/
// server_process.hpp): started with spawn_floatarm (tests/api/server_process.hpp) on a store given as a file
// or a URI, ready once it printed `floatarm: worker <id> with N threads on
// <store> (<backend>)`, stopped with SIGTERM (SIGKILL after a timeout),
// killed with SIGKILL, or paused with SIGSTOP and resumed with SIGCONT. The
// destructor kills a process still running, so no worker outlives its test.

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server_process.hpp"

namespace floatarm::apitest {

struct WorkerOptions {
  int threads = 1;
  // Short, as ServerOptions's: what a killed worker held comes back after a second.
  std::string lease_s = "1";
  std::vector<std::string> extra_args;  // e.g. {"--max-attempts", "2"}
  std::map<std::string, std::string> extra_env;
  std::chrono::milliseconds start_timeout = 20000ms;
};

class WorkerProcess {
 public:
  // `name` tells this worker's stderr file apart in `log_dir`.
  WorkerProcess(fs::path cli, std::string db, fs::path log_dir, std::string name,
                WorkerOptions options = {})
      : cli_(std::move(cli)),
        db_(std::move(db)),
        log_dir_(std::move(log_dir)),
        name_(std::move(name)),
        options_(std::move(options)) {}
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;
  ~WorkerProcess() {
    if (pid_ > 0) kill9();
    join_drain();
    if (stdout_fd_ >= 0) ::close(stdout_fd_);
  }

  // Starts the process and returns once it printed its ready line; throws
  // with its stderr when it exits first or says nothing within the timeout.
  void start() {
    launch();
    wait_ready();
  }

  // The two halves of start(), so that several processes start at once.
  void launch() {
    if (pid_ > 0) throw std::runtime_error("worker already running");
    join_drain();
    ++starts_;
    stderr_path_ = log_dir_ / (name_ + "-stderr-" + std::to_string(starts_) + ".txt");
    std::vector<std::string> args = {cli_.string(), "worker", "--db", db_, "--threads",
                                     std::to_string(options_.threads), "--lease-s", options_.lease_s};
    args.insert(args.end(), options_.extra_args.begin(), options_.extra_args.end());
    const Spawned spawned = spawn_floatarm(std::move(args), options_.extra_env, stderr_path_);
    pid_ = spawned.pid;
    stdout_fd_ = spawned.stdout_fd;
    exit_status_.reset();
    stopped_ = false;
    id_.clear();
    ready_line_.clear();
  }

  void wait_ready() {
    if (stdout_fd_ < 0) throw std::runtime_error("worker " + name_ + " not launched");
    const int fd = stdout_fd_;
    stdout_fd_ = -1;
    const std::string marker = "floatarm: worker ";
    std::string out;
    const auto deadline = Clock::now() + options_.start_timeout;
    for (;;) {
      const std::size_t at = out.find(marker);
      const std::size_t end = at == std::string::npos ? at : out.find('\n', at);
      if (end != std::string::npos) {
        ready_line_ = out.substr(at, end - at);
        const std::size_t id_from = at + marker.size();
        id_ = out.substr(id_from, out.find(' ', id_from) - id_from);
        break;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0 || !alive()) {
        ::close(fd);
        const std::string why = left <= 0 ? "said nothing within the timeout"
                                          : "exited (" + ServerProcess::describe_status(*exit_status_) + ")";
        kill9();
        throw std::runtime_error("worker " + name_ + " " + why + "; stdout: " + out +
                                 "; stderr: " + stderr_text());
      }
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(std::min<long long>(left, 200))) > 0) {
        char buffer[4096];
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n > 0) out.append(buffer, static_cast<std::size_t>(n));
        if (n == 0) wait_exit(5000ms);  // stdout closed: it is going away
      }
    }
    drain_ = std::thread([fd] {
      char buffer[4096];
      while (::read(fd, buffer, sizeof buffer) > 0) {
      }
      ::close(fd);
    });
  }

  // The process id ("host/pid/start"); its threads are "<id>#1", "<id>#2", ...
  const std::string& id() const { return id_; }
  const std::string& ready_line() const { return ready_line_; }
  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  std::string stderr_text() const { return read_file(stderr_path_); }

  // Whether a point's worker column names one of this process's threads.
  bool owns(const std::string& worker) const {
    return !id_.empty() && worker.rfind(id_ + "#", 0) == 0;
  }

  // SIGSTOP, returning once the kernel reports the process stopped (so
  // nothing of it runs afterwards); false when it is gone instead.
  bool pause() {
    if (pid_ <= 0) return false;
    ::kill(pid_, SIGSTOP);
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WUNTRACED);
    if (r == pid_ && WIFSTOPPED(status)) {
      stopped_ = true;
      return true;
    }
    if (r == pid_) {
      exit_status_ = status;
      pid_ = -1;
    }
    return false;
  }
  void resume() {
    if (pid_ > 0) ::kill(pid_, SIGCONT);
    stopped_ = false;
  }

  // SIGTERM (with SIGCONT, should it be paused), then wait up to `timeout`
  // for the exit, SIGKILL after it. Returns the raw wait status.
  int stop(std::chrono::milliseconds timeout = 15000ms) {
    if (pid_ <= 0) return exit_status_.value_or(-1);
    ::kill(pid_, SIGTERM);
    if (stopped_) resume();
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
    ::kill(pid_, SIGKILL);  // ends a stopped process too
    wait_exit(10000ms);
    join_drain();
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

  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (pid_ > 0) {
      if (!alive()) break;
      if (Clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(10ms);
    }
    return exit_status_.value_or(-1);
  }

 private:
  void join_drain() {
    if (drain_.joinable()) drain_.join();
  }

  fs::path cli_;
  std::string db_;
  fs::path log_dir_;
  std::string name_;
  WorkerOptions options_;
  fs::path stderr_path_;
  pid_t pid_ = -1;
  int stdout_fd_ = -1;  // launched, not yet ready
  std::optional<int> exit_status_;
  bool stopped_ = false;
  bool stop_timed_out_ = false;
  int starts_ = 0;
  std::string id_;
  std::string ready_line_;
  std::thread drain_;
};

}  // namespace floatarm::apitest
