#pragma once
// The threads that handle whole requests for the connection front
// (connection_front.hpp): tasks in, responses out. A request over
// kLargeRequestBytes (256 KiB: 10 000 heuristics points, a 5 MB answer; a 6 MB
// sweep body) goes to one of kLargeRequestsAtOnce threads of its own, the rest
// to the others. Big bodies therefore never hold the threads the small
// requests need, at most two are handled at once, and what they allocate
// stays in those two threads' malloc arenas: spread over every thread's arena,
// twenty 5 MB answers left 400 MB resident until the next trim.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "connection_front.hpp"

namespace floatarm::server::http {

inline constexpr std::size_t kLargeRequestBytes = 256 << 10;
inline constexpr std::size_t kLargeRequestsAtOnce = 2;

struct HandlerTask {
  std::uint64_t connection = 0;
  int fd = -1;  // written to directly when the socket takes the whole response
  std::string request;
  Peer peer;
  bool close_requested = false;
};

struct HandlerResult {
  std::uint64_t connection = 0;
  HandledRequest handled;
  std::size_t sent = 0;  // bytes of the response already written
};

class HandlerPool {
 public:
  // `wake` is called (from a pool thread) after each result is ready.
  HandlerPool(RequestHandler& handler, RefusalWriter& refusal, std::function<void()> wake)
      : handler_(handler), refusal_(refusal), wake_(std::move(wake)) {}
  ~HandlerPool() { stop(); }
  HandlerPool(const HandlerPool&) = delete;
  HandlerPool& operator=(const HandlerPool&) = delete;

  void start(unsigned threads);
  void submit(HandlerTask task);
  std::vector<HandlerResult> take_results();
  void stop();  // handles what was submitted, then joins

 private:
  void run_thread(bool large_lane);

  RequestHandler& handler_;
  RefusalWriter& refusal_;
  std::function<void()> wake_;
  std::mutex mutex_;
  std::condition_variable small_ready_;
  std::condition_variable large_ready_;
  std::deque<HandlerTask> small_tasks_;
  std::deque<HandlerTask> large_tasks_;
  std::vector<HandlerResult> results_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace floatarm::server::http
