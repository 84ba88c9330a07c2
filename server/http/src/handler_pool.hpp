#pragma once
// The threads that handle whole requests for the connection front
// (connection_front.hpp): tasks in, responses out. Small requests go first;
// a request over kLargeRequestBytes waits while kLargeRequestsAtOnce large
// ones are being handled, so big bodies can neither take every thread nor
// multiply the peak memory by the pool's size.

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

inline constexpr std::size_t kLargeRequestBytes = 1 << 20;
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
  bool take_task(HandlerTask& task, bool& large);
  void run_thread();

  RequestHandler& handler_;
  RefusalWriter& refusal_;
  std::function<void()> wake_;
  std::mutex mutex_;
  std::condition_variable task_ready_;
  std::deque<HandlerTask> small_tasks_;
  std::deque<HandlerTask> large_tasks_;
  std::size_t large_running_ = 0;
  std::vector<HandlerResult> results_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace floatarm::server::http
