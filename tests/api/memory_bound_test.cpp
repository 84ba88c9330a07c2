// Issue 12, item 4: memory is bounded, and given back. Bodies just under
// --max-body-bytes whose lists are far over the server's points (a 6 MB sweep
// of 10^6 targets) are refused while they are parsed, so neither one of them
// nor 16 at once builds their document; the heuristics endpoint, open to
// anyone, does not make the server grow either; and once the API is idle,
// what the requests freed goes back to the kernel (docs/api.md,
// "Connections and security"). The server's VmHWM and VmRSS are read from
// /proc. Built only without sanitizers (tests/CMakeLists.txt): their
// allocator keeps freed memory in quarantine by design.

#include <fstream>
#include <sstream>
#include <thread>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class MemoryBound : public ApiTest {};

double status_mib(pid_t pid, const std::string& key) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  }
  return -1.0;
}

std::string million_target_sweep() {
  std::string body = R"({"axes":{"targets":[)";
  body.reserve(6'100'000);
  for (int i = 0; i < 1'000'000; ++i) body += i == 0 ? "[1,0]" : ",[1,0]";
  return body + "]}}";
}

std::string heuristics_request() {
  Json points = Json::array();
  for (int i = 0; i < 10'000; ++i) points.push_back({{"mass_ratio", 5 + i % 40}, {"delta_e_percent", 10 + i % 80}});
  return Json{{"points", points}}.dump();
}

TEST_F(MemoryBound, RefusedBigBodiesPeakUnder300MiBAndTheServerShrinksWhenIdle) {
  start_server();
  const pid_t pid = server().pid();
  const std::string sweep = million_target_sweep();
  ASSERT_LT(sweep.size(), 8u << 20) << "the body must be read (under --max-body-bytes)";

  // Six one after the other, as the issue's attack.
  for (int i = 0; i < 6; ++i) {
    const Reply reply = api().post("/api/v1/sweeps", sweep);
    ASSERT_TRUE(is_error(reply, 413, "axes.targets")) << reply.describe();
  }
  // Sixteen at once.
  std::vector<std::thread> senders;
  std::atomic<int> refused{0};
  for (int i = 0; i < 16; ++i) {
    senders.emplace_back([&] {
      if (is_error(api().post("/api/v1/sweeps", sweep), 413, "axes.targets")) ++refused;
    });
  }
  for (std::thread& t : senders) t.join();
  EXPECT_EQ(refused.load(), 16);
  // Twenty connections asking for the heuristics of 10 000 points each, ten times.
  const std::string heuristics = heuristics_request();
  std::vector<std::thread> askers;
  std::atomic<int> answered{0};
  for (int i = 0; i < 20; ++i) {
    askers.emplace_back([&] {
      Api client = api();
      for (int k = 0; k < 10; ++k) answered += client.post("/api/v1/heuristics", heuristics).status == 200;
    });
  }
  for (std::thread& t : askers) t.join();
  EXPECT_EQ(answered.load(), 200);

  const double peak = status_mib(pid, "VmHWM");
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(peak, 300.0) << "peak resident memory, MiB";
  // Idle: back under 100 MiB within 10 s.
  double resident = status_mib(pid, "VmRSS");
  for (int i = 0; i < 40 && resident >= 100.0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    resident = status_mib(pid, "VmRSS");
  }
  EXPECT_LT(resident, 100.0) << "resident memory 10 s after the load, MiB (peak " << peak << ")";
  Api http = api();
  expect_healthy(http);
}

}  // namespace
}  // namespace floatarm::apitest
