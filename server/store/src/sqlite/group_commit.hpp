#pragma once
// Group commit: the small writes of many threads in one transaction, written
// by one thread of the store's own.
//
// Every write of the hot path (a job submitted, a job or point claimed, a
// result stored) is acknowledged only once it is committed, and a commit costs
// about the same whatever it holds: the writer lock, BEGIN IMMEDIATE, WAL
// frames for every page touched, COMMIT. With one transaction per write, 32
// clients submitting while the workers claimed and finished made the writer
// lock the queue every request waited in (docs/benchmarks.md, "HTTP API").
//
// Here a caller queues its operation and waits. The writer thread takes
// everything queued, runs each operation in one transaction, commits once and
// wakes each caller; what arrives meanwhile is the next batch. No timer: a
// lone write commits at once, and a batch is as large as the number of writes
// that arrived while the previous one was written (the technique of
// PostgreSQL's and InnoDB's log writers).
//
// Why a thread and not "the first caller leads": the workers run at a lower
// priority (worker_pool.cpp). A worker leading a batch that holds the HTTP
// threads' submissions would be preempted by those very threads while they
// wait for it. The writer thread has the priority of the thread that opened
// the store, so no submission ever waits for a worker's time slice.
//
// Isolation: each operation runs inside its own SAVEPOINT, so one that throws
// is rolled back alone and its caller gets the exception; the others commit.
// When the COMMIT itself fails, nothing of the batch is stored and every
// caller gets that error. An operation must use only the connection it is
// given (calling back into the Store from one would wait for itself).
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "connection_pool.hpp"
#include "sqlite_connection.hpp"

namespace floatarm::server::store {

class GroupCommit {
 public:
  explicit GroupCommit(ConnectionPool& pool);
  ~GroupCommit();  // writes what is queued, then stops the thread
  GroupCommit(const GroupCommit&) = delete;
  GroupCommit& operator=(const GroupCommit&) = delete;

  // What has been written so far: transactions, and operations in them.
  struct Totals {
    std::uint64_t batches = 0, operations = 0;
  };
  Totals totals();
  std::size_t waiting();  // operations queued for the next batch

  // Runs op(connection) inside a transaction shared with concurrent writers;
  // returns its result once that transaction is committed.
  template <class Op>
  auto run(Op&& op) -> std::invoke_result_t<Op&, sqlite::Connection&> {
    using Result = std::invoke_result_t<Op&, sqlite::Connection&>;
    if constexpr (std::is_void_v<Result>) {
      submit([&](sqlite::Connection& connection) { op(connection); });
    } else {
      std::optional<Result> result;
      submit([&](sqlite::Connection& connection) { result.emplace(op(connection)); });
      return std::move(*result);
    }
  }

 private:
  // Shared by the caller and the writer, so the writer may notify after the
  // caller has already seen `done` and gone.
  struct Ticket {
    void (*invoke)(void* op, sqlite::Connection& connection) = nullptr;
    void* op = nullptr;  // the caller's operation, alive until `done`
    std::exception_ptr error;
    std::mutex mutex;
    std::condition_variable woken;
    bool done = false;
  };

  template <class Op>
  void submit(Op&& op) {
    auto ticket = std::make_shared<Ticket>();
    ticket->op = &op;
    ticket->invoke = [](void* erased, sqlite::Connection& connection) {
      (*static_cast<Op*>(erased))(connection);
    };
    enqueue(ticket);
    std::unique_lock lock(ticket->mutex);
    ticket->woken.wait(lock, [&] { return ticket->done; });
    if (ticket->error) std::rethrow_exception(ticket->error);
  }

  void enqueue(std::shared_ptr<Ticket> ticket);
  void write_batches();
  void write(const std::vector<std::shared_ptr<Ticket>>& batch);

  ConnectionPool& pool_;
  std::mutex mutex_;
  std::condition_variable queued_or_stopping_;
  std::vector<std::shared_ptr<Ticket>> queued_;
  bool stopping_ = false;
  Totals totals_;
  std::thread writer_;  // last: started once everything above exists
};

}  // namespace floatarm::server::store
