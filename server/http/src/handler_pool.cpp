#include "handler_pool.hpp"

#include <sys/socket.h>

#include <algorithm>

namespace floatarm::server::http {

void HandlerPool::start(unsigned threads) {
  for (unsigned i = 0; i < std::max(1u, threads); ++i) threads_.emplace_back([this] { run_thread(false); });
  for (std::size_t i = 0; i < kLargeRequestsAtOnce; ++i) threads_.emplace_back([this] { run_thread(true); });
}

void HandlerPool::submit(HandlerTask task) {
  const bool large = task.request.size() > kLargeRequestBytes;
  {
    std::lock_guard lock(mutex_);
    (large ? large_tasks_ : small_tasks_).push_back(std::move(task));
  }
  (large ? large_ready_ : small_ready_).notify_one();
}

std::vector<HandlerResult> HandlerPool::take_results() {
  std::vector<HandlerResult> results;
  std::lock_guard lock(mutex_);
  results.swap(results_);
  return results;
}

void HandlerPool::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  small_ready_.notify_all();
  large_ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
}

void HandlerPool::run_thread(bool large_lane) {
  std::deque<HandlerTask>& tasks = large_lane ? large_tasks_ : small_tasks_;
  std::condition_variable& ready = large_lane ? large_ready_ : small_ready_;
  for (;;) {
    HandlerTask task;
    {
      std::unique_lock lock(mutex_);
      ready.wait(lock, [&] { return !tasks.empty() || stopping_; });
      if (tasks.empty()) return;  // stopping, nothing left
      task = std::move(tasks.front());
      tasks.pop_front();
    }
    HandlerResult result{task.connection, {}, 0};
    try {
      result.handled = handler_(task.request, task.peer, task.close_requested);
    } catch (const std::exception& e) {
      result.handled = {refusal_(500, std::string("internal error: ") + e.what(), ""), true};
    }
    // The response goes out from here when the socket takes it, one wake-up
    // of the loop sooner; the loop writes what is left. Safe: while a
    // request is handled the loop neither reads, writes nor closes its
    // connection, and a connection has one request in a handler at a time.
    const ssize_t n =
        ::send(task.fd, result.handled.response.data(), result.handled.response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) result.sent = static_cast<std::size_t>(n);
    {
      std::lock_guard lock(mutex_);
      results_.push_back(std::move(result));
    }
    wake_();
  }
}

}  // namespace floatarm::server::http
