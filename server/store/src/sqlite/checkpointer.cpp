#include "checkpointer.hpp"

#include <sqlite3.h>

#include "sqlite_connection.hpp"

namespace floatarm::server::store {

Checkpointer::Checkpointer(std::string path) : path_(std::move(path)) {
  thread_ = std::thread([this] { run(); });
}

Checkpointer::~Checkpointer() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Checkpointer::run() {
  // Its own connection: checkpoints never queue behind the pool's writers.
  sqlite::Connection connection(path_);
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, kPeriod, [this] { return stopping_; });
    const bool last = stopping_;
    lock.unlock();
    // Errors (SQLITE_BUSY while another process checkpoints) are left to the next round.
    sqlite3_wal_checkpoint_v2(connection.handle(), nullptr,
                              last ? SQLITE_CHECKPOINT_TRUNCATE : SQLITE_CHECKPOINT_PASSIVE, nullptr,
                              nullptr);
    if (last) return;
    lock.lock();
  }
}

}  // namespace floatarm::server::store
