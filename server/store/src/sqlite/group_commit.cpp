// The writer thread of group_commit.hpp: one transaction per batch, each
// operation in a savepoint.
#include "group_commit.hpp"

namespace floatarm::server::store {

GroupCommit::GroupCommit(ConnectionPool& pool)
    : pool_(pool), writer_([this] { write_batches(); }) {}

GroupCommit::~GroupCommit() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  queued_or_stopping_.notify_one();
  writer_.join();
}

GroupCommit::Totals GroupCommit::totals() {
  std::lock_guard lock(mutex_);
  return totals_;
}

std::size_t GroupCommit::waiting() {
  std::lock_guard lock(mutex_);
  return queued_.size();
}

void GroupCommit::enqueue(std::shared_ptr<Ticket> ticket) {
  bool was_empty = false;
  {
    std::lock_guard lock(mutex_);
    was_empty = queued_.empty();
    queued_.push_back(std::move(ticket));
  }
  // A non-empty queue has been signalled already; the writer takes it whole.
  if (was_empty) queued_or_stopping_.notify_one();
}

void GroupCommit::write_batches() {
  std::vector<std::shared_ptr<Ticket>> batch;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      queued_or_stopping_.wait(lock, [&] { return stopping_ || !queued_.empty(); });
      if (queued_.empty()) return;  // stopping, and nothing left to write
      batch.swap(queued_);
      totals_.batches += 1;
      totals_.operations += batch.size();
    }
    write(batch);
    for (const auto& ticket : batch) {
      {
        std::lock_guard lock(ticket->mutex);
        ticket->done = true;
      }
      ticket->woken.notify_one();
    }
    batch.clear();
  }
}

void GroupCommit::write(const std::vector<std::shared_ptr<Ticket>>& batch) {
  try {
    auto connection = pool_.acquire();
    sqlite::Transaction transaction(*connection);
    if (batch.size() == 1) {
      // Alone in its transaction: that is its savepoint. Thrown, the
      // Transaction rolls back and nothing is committed.
      batch.front()->invoke(batch.front()->op, *connection);
      transaction.commit();
      return;
    }
    for (const auto& ticket : batch) {
      connection->prepare("SAVEPOINT batched_write")->run();
      try {
        ticket->invoke(ticket->op, *connection);
        connection->prepare("RELEASE batched_write")->run();
      } catch (...) {
        // This operation alone is undone; the rest of the batch goes on.
        ticket->error = std::current_exception();
        connection->prepare("ROLLBACK TO batched_write")->run();
        connection->prepare("RELEASE batched_write")->run();
      }
    }
    transaction.commit();
  } catch (...) {
    // The transaction is lost (rolled back by the Transaction): every
    // operation of the batch failed, with this error where it had none.
    for (const auto& ticket : batch) {
      if (!ticket->error) ticket->error = std::current_exception();
    }
  }
}

}  // namespace floatarm::server::store
