#pragma once
// Connections to one database, one per concurrently calling thread (a PGconn
// must not be used by two threads at once). A connection that broke is
// dropped when its lease ends and the next acquire connects anew, so a
// restarted server or a dropped network costs the calls in flight (they
// throw; callers retry later), not the store.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pg_connection.hpp"

namespace floatarm::server::store::pg {

class ConnectionPool {
 public:
  ConnectionPool(std::string conninfo, std::string redacted)
      : conninfo_(std::move(conninfo)), redacted_(std::move(redacted)) {}

  class Lease {
   public:
    Lease(ConnectionPool& pool, std::unique_ptr<Connection> connection)
        : pool_(pool), connection_(std::move(connection)) {}
    ~Lease() { pool_.release(std::move(connection_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Connection& operator*() { return *connection_; }
    Connection* operator->() { return connection_.get(); }

   private:
    ConnectionPool& pool_;
    std::unique_ptr<Connection> connection_;
  };

  // An idle healthy connection, or a new one (which throws pg::Error naming
  // the redacted location when the server cannot be reached).
  Lease acquire() {
    std::vector<std::unique_ptr<Connection>> broken;  // closed outside the lock
    {
      std::lock_guard lock(mutex_);
      while (!idle_.empty()) {
        auto connection = std::move(idle_.back());
        idle_.pop_back();
        if (connection->healthy()) return Lease(*this, std::move(connection));
        broken.push_back(std::move(connection));
      }
    }
    // Connecting takes a round trip or more: not under the lock.
    return Lease(*this, std::make_unique<Connection>(conninfo_, redacted_));
  }

  // Idle connections past `kept` are closed (each costs a server process).
  void release_idle(std::size_t kept) {
    std::vector<std::unique_ptr<Connection>> closing;
    std::lock_guard lock(mutex_);
    while (idle_.size() > kept) {
      closing.push_back(std::move(idle_.back()));
      idle_.pop_back();
    }
  }

 private:
  void release(std::unique_ptr<Connection> connection) {
    if (!connection || !connection->healthy()) return;  // dropped; the next use reconnects
    std::lock_guard lock(mutex_);
    idle_.push_back(std::move(connection));
  }

  std::string conninfo_;
  std::string redacted_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Connection>> idle_;
};

}  // namespace floatarm::server::store::pg
