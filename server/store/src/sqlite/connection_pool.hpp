#pragma once
// Connections to one file, one per concurrently calling thread: a SQLite
// connection must not be used by two threads at once (opened NOMUTEX), and
// opening one per call would redo the pragmas and lose the statement cache.
#include <sqlite3.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sqlite_connection.hpp"

namespace floatarm::server::store {

class ConnectionPool {
 public:
  explicit ConnectionPool(std::string path) : path_(std::move(path)) {}

  // A connection held by the caller until the lease ends.
  class Lease {
   public:
    Lease(ConnectionPool& pool, std::unique_ptr<sqlite::Connection> connection)
        : pool_(pool), connection_(std::move(connection)) {}
    ~Lease() { pool_.release(std::move(connection_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    sqlite::Connection& operator*() { return *connection_; }
    sqlite::Connection* operator->() { return connection_.get(); }

   private:
    ConnectionPool& pool_;
    std::unique_ptr<sqlite::Connection> connection_;
  };

  // Idle connections past `kept` are closed, and the kept ones give back
  // their page caches: a burst of concurrent readers opens one connection
  // each, and each fills up to its cache_size on use.
  void release_idle_memory(std::size_t kept) {
    std::vector<std::unique_ptr<sqlite::Connection>> closing;
    {
      std::lock_guard lock(mutex_);
      while (idle_.size() > kept) {
        closing.push_back(std::move(idle_.back()));
        idle_.pop_back();
      }
      for (const auto& connection : idle_) sqlite3_db_release_memory(connection->handle());
    }
  }

  // An idle connection, or a new one when every connection is in use.
  Lease acquire() {
    {
      std::lock_guard lock(mutex_);
      if (!idle_.empty()) {
        auto connection = std::move(idle_.back());
        idle_.pop_back();
        return Lease(*this, std::move(connection));
      }
    }
    // Opened outside the lock: other threads need not wait for the pragmas.
    auto connection = std::make_unique<sqlite::Connection>(path_);
    connection->set_writer_lock(&writer_lock_);
    return Lease(*this, std::move(connection));
  }

 private:
  void release(std::unique_ptr<sqlite::Connection> connection) {
    std::lock_guard lock(mutex_);
    idle_.push_back(std::move(connection));
  }

  std::string path_;
  std::mutex mutex_;
  std::mutex writer_lock_;  // one writing transaction at a time in this process
  std::vector<std::unique_ptr<sqlite::Connection>> idle_;
};

}  // namespace floatarm::server::store
