// Issue 12, item 1: slow clients cost the server no thread. While hundreds
// of connections trickle a request head that never ends and dozens announce a
// gigabyte body they never send, health and the job list still answer at
// once; a request that is not whole within --request-timeout-s of its first
// byte gets a 408 and is closed; a Content-Length above --max-body-bytes is a
// 413 at once (not after reading or waiting for the body); one client address
// holds at most --max-connections-per-client connections; an idle keep-alive
// connection is closed after 2 s.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "raw_api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class SlowClients : public RawApiTest {
 protected:
  void SetUp() override {
    // About 600 sockets here and as many in the server (which inherits the limit).
    ASSERT_GE(raise_open_file_limit(), 800u) << "the test holds about 600 sockets, and so does the server";
  }
};

// The attack of item 1 in the background: `slow` connections that send a
// request line and then one header line a second, never the end of the head,
// and `big` connections that announce Content-Length: 1000000000 on a POST
// and send nothing more. round() counts the header lines each slow
// connection has sent.
class Attack {
 public:
  Attack(int port, int slow, int big) {
    std::string error;
    for (int i = 0; i < slow; ++i) {
      RawConnection c;
      if (!c.connect(port, 5000ms, &error)) {
        failure_ = "slow connection " + std::to_string(i) + ": " + error;
        return;
      }
      slow_.push_back(std::move(c));
    }
    for (int i = 0; i < big; ++i) {
      RawConnection c;
      if (!c.connect(port, 5000ms, &error)) {
        failure_ = "big connection " + std::to_string(i) + ": " + error;
        return;
      }
      c.send(request_head("POST", "/api/v1/jobs",
                          {"Host: 127.0.0.1:" + std::to_string(port), "Content-Type: application/json",
                           "Content-Length: 1000000000"}));
      big_.push_back(std::move(c));
    }
    trickle_ = std::thread([this, port] {
      const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
      for (RawConnection& c : slow_) c.send("GET /api/v1/jobs HTTP/1.1\r\n" + host);
      for (int line = 1;; ++line) {
        round_.store(line);
        round_.notify_all();
        std::unique_lock lock(mutex_);
        if (stop_cv_.wait_for(lock, 1s, [this] { return stop_; })) return;
        lock.unlock();
        for (RawConnection& c : slow_) c.send("X-Slow-" + std::to_string(line) + ": still coming\r\n");
      }
    });
  }
  ~Attack() { stop(); }

  const std::string& failure() const { return failure_; }
  // Blocks until every slow connection sent its request line and `lines` header lines.
  void await_round(int lines) {
    for (int now = round_.load(); now < lines + 1; now = round_.load()) round_.wait(now);
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    stop_cv_.notify_all();
    if (trickle_.joinable()) trickle_.join();
    slow_.clear();
    big_.clear();
  }

 private:
  std::vector<RawConnection> slow_;
  std::vector<RawConnection> big_;
  std::string failure_;
  std::atomic<int> round_{0};
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread trickle_;
};

TEST_F(SlowClients, HealthAndJobsAnswerWhileSlowClientsHoldConnections) {
  start_server();
  Attack attack(port(), 500, 64);
  ASSERT_TRUE(attack.failure().empty()) << attack.failure();
  attack.await_round(2);  // every slow connection is two header lines in

  // 50 probes on fresh connections and 50 on one keep-alive connection,
  // alternating health and the job list; each is timed from its connect (or
  // its send) to its whole response. A probe without a 200 within a second
  // counts as a second; after five of those the server has failed already.
  std::vector<double> fresh_ms;
  std::vector<double> kept_ms;
  std::vector<std::string> failures;
  const char* paths[] = {"/api/v1/health", "/api/v1/jobs"};
  for (int i = 0; i < 50 && failures.size() < 5; ++i) {
    const auto t0 = Clock::now();
    RawConnection c;
    std::string error;
    RawRead read;
    if (c.connect(port(), 1000ms, &error)) {
      c.send(get_request(paths[i % 2]));
      read = c.read_response(1000ms);
    } else {
      read.error = error;
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!read.response || read.response->status != 200) {
      failures.push_back(std::string("fresh ") + paths[i % 2] + ": " + read.describe());
      fresh_ms.push_back(1000.0);
    } else {
      fresh_ms.push_back(ms);
    }
  }
  const std::size_t fresh_failures = failures.size();
  RawConnection kept;
  ASSERT_TRUE(kept.connect(port(), 1000ms));
  for (int i = 0; i < 50 && failures.size() < fresh_failures + 5; ++i) {
    const auto t0 = Clock::now();
    RawRead read;
    if (kept.send(get_request(paths[i % 2]))) read = kept.read_response(1000ms);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!read.response || read.response->status != 200) {
      failures.push_back(std::string("keep-alive ") + paths[i % 2] + ": " + read.describe());
      kept_ms.push_back(1000.0);
      if (!kept.connect(port(), 1000ms)) break;  // a fresh one for the next probe
    } else {
      kept_ms.push_back(ms);
    }
  }
  std::string why;
  for (const std::string& f : failures) why += "\n  " + f;
  EXPECT_TRUE(failures.empty()) << failures.size() << " probes failed:" << why;
  const double fresh_p99 = percentile_of(fresh_ms, 0.99);
  const double kept_p99 = percentile_of(kept_ms, 0.99);
  EXPECT_LT(fresh_p99, 100.0) << "p99 of " << fresh_ms.size() << " probes on fresh connections";
  EXPECT_LT(kept_p99, 100.0) << "p99 of " << kept_ms.size() << " probes on a keep-alive connection";
  attack.stop();
  expect_still_healthy("500 slow heads and 64 unsent gigabyte bodies");
}

TEST_F(SlowClients, HeadNotWholeWithinTheRequestTimeoutIs408AndClose) {
  start_server(ServerOptions::with({"--request-timeout-s", "2"}));
  // Within the timeout a slow head is fine: 4 lines over about a second.
  {
    RawConnection c;
    ASSERT_TRUE(c.connect(port()));
    ASSERT_TRUE(c.send("GET /api/v1/health HTTP/1.1\r\n"));
    for (int i = 0; i < 3; ++i) {
      std::this_thread::sleep_for(300ms);  // the client's pace, not a synchronisation
      ASSERT_TRUE(c.send("X-Slow-" + std::to_string(i) + ": ok\r\n"));
    }
    ASSERT_TRUE(c.send(host_line() + "\r\n\r\n"));
    const RawRead read = c.read_response(3000ms);
    ASSERT_TRUE(read.response) << read.describe();
    EXPECT_EQ(read.response->status, 200) << "a head completed in 1 s, timeout 2 s: " << read.describe();
  }
  // A head that keeps coming, a line every 400 ms, and never ends.
  RawConnection c;
  ASSERT_TRUE(c.connect(port()));
  const auto first_byte = Clock::now();
  ASSERT_TRUE(c.send("GET /api/v1/health HTTP/1.1\r\n" + host_line() + "\r\n"));
  RawRead read;
  for (int line = 0; seconds_since(first_byte) < 5.0; ++line) {
    read = c.read_response(400ms);
    if (read.response || read.closed) break;
    c.send("X-Slow-" + std::to_string(line) + ": still coming\r\n");  // fails once closed: fine
  }
  const double answered = seconds_since(first_byte);
  EXPECT_TRUE(is_raw_error(read, 408, std::nullopt)) << "a head still incomplete after 2 s";
  EXPECT_LE(answered, 3.0) << "the 408 must come within the timeout + 1 s";
  EXPECT_GE(answered, 1.5) << "the request had 2 s to arrive";
  EXPECT_TRUE(c.closed_within(1000ms)) << "the connection must be closed after the 408";
  EXPECT_LE(seconds_since(first_byte), 3.5);
  expect_still_healthy("a 408 for a slow head");
}

TEST_F(SlowClients, BodyNotWholeWithinTheRequestTimeoutIs408AndClose) {
  start_server(ServerOptions::with({"--request-timeout-s", "2"}));
  RawConnection c;
  ASSERT_TRUE(c.connect(port()));
  const std::string body = "{" + std::string(98, ' ') + "}";  // a valid job, when whole
  const auto first_byte = Clock::now();
  ASSERT_TRUE(c.send(request_head("POST", "/api/v1/jobs",
                                  {host_line(), "Content-Type: application/json", "Content-Length: 100"})));
  RawRead read;
  std::size_t sent = 0;
  while (seconds_since(first_byte) < 5.0) {
    read = c.read_response(400ms);
    if (read.response || read.closed) break;
    if (sent + 5 < body.size()) {  // 5 bytes every 400 ms: never the last one in time
      c.send(body.substr(sent, 5));
      sent += 5;
    }
  }
  const double answered = seconds_since(first_byte);
  EXPECT_TRUE(is_raw_error(read, 408, std::nullopt)) << "a body still incomplete after 2 s";
  EXPECT_LE(answered, 3.0) << "the 408 must come within the timeout + 1 s";
  EXPECT_TRUE(c.closed_within(1000ms)) << "the connection must be closed after the 408";
  EXPECT_EQ(job_count(), 0);
  expect_still_healthy("a 408 for a slow body");
}

TEST_F(SlowClients, GigabyteContentLengthIs413AtOnceAndClose) {
  start_server();  // --max-body-bytes: 8 MiB by default
  for (const char* path : {"/api/v1/jobs", "/api/v1/sweeps"}) {
    RawConnection c;
    ASSERT_TRUE(c.connect(port()));
    const auto start = Clock::now();
    ASSERT_TRUE(c.send(request_head("POST", path,
                                    {host_line(), "Content-Type: application/json",
                                     "Content-Length: 1000000000"})));
    const RawRead read = c.read_response(3000ms);
    const double seconds = seconds_since(start);
    EXPECT_TRUE(is_raw_error(read, 413, std::nullopt)) << path << " announcing 1 GB, sending nothing";
    EXPECT_LT(seconds, 1.0) << path << ": the 413 must not wait for the body";
    EXPECT_TRUE(c.closed_within(1000ms)) << path << ": the connection must be closed after the 413";
  }
  EXPECT_EQ(job_count(), 0);
  expect_still_healthy("gigabyte Content-Lengths");
}

TEST_F(SlowClients, FifthConnectionFromOneClientIs503) {
  start_server(ServerOptions::with({"--max-connections-per-client", "4"}));
  // Four connections, each known to the server (it answered on each).
  std::vector<RawConnection> held(4);
  for (std::size_t i = 0; i < held.size(); ++i) {
    ASSERT_TRUE(held[i].connect(port()));
    ASSERT_TRUE(held[i].send(get_request("/api/v1/health")));
    const RawRead read = held[i].read_response(2000ms);
    ASSERT_TRUE(read.response && read.response->status == 200) << "connection " << i << ": " << read.describe();
  }
  RawConnection fifth;
  ASSERT_TRUE(fifth.connect(port()));
  fifth.send(get_request("/api/v1/health"));  // may fail if the 503 and the close came first
  const RawRead refused = fifth.read_response(2000ms);
  EXPECT_TRUE(is_raw_error(refused, 503, std::nullopt)) << "a 5th connection with 4 allowed";
  EXPECT_TRUE(fifth.closed_within(1000ms)) << "the 5th connection must be closed";

  // The limit is on connections held at once: with one closed, a new one is served.
  held[0].close();
  auto [status, served] = poll_until(
      [&] {
        RawConnection again;
        if (!again.connect(port())) return 0;
        again.send(get_request("/api/v1/health"));
        const RawRead read = again.read_response(1000ms);
        return read.response ? read.response->status : 0;
      },
      [](int s) { return s == 200; }, 1000ms, 20ms);  // well before the held ones idle out (2 s)
  EXPECT_TRUE(served) << "after one of the four closed, a new connection got " << status;
}

TEST_F(SlowClients, IdleKeepAliveConnectionIsClosedAfterTwoSeconds) {
  start_server();
  RawConnection c;
  ASSERT_TRUE(c.connect(port()));
  ASSERT_TRUE(c.send(get_request("/api/v1/health")));
  const RawRead read = c.read_response(2000ms);
  ASSERT_TRUE(read.response && read.response->status == 200) << read.describe();
  const auto idle_from = Clock::now();
  EXPECT_TRUE(c.closed_within(4000ms)) << "an idle keep-alive connection is closed after 2 s";
  const double idle = seconds_since(idle_from);
  EXPECT_GE(idle, 1.5);
  EXPECT_LE(idle, 3.5);
}

}  // namespace
}  // namespace floatarm::apitest
