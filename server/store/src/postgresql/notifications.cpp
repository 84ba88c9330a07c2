// Waking idle workers (store.hpp, "waking idle workers"): one connection of
// the store LISTENs on floatarm_work; every admission NOTIFYs in its
// transaction, and expire_leases when it queues units again. A notification
// arrives only at commit and is lost while the listener is disconnected, so a
// reconnect answers "maybe" (true) and the workers' polling stays as the
// fallback (worker_pool.cpp polls less often when notifications work).
#include <poll.h>

#include <chrono>

#include "store_impl.hpp"

namespace floatarm::server::store {

namespace pg {

bool Connection::wait_for_notification(int timeout_ms) {
  if (!healthy()) throw Error("PostgreSQL (" + redacted_ + "): the connection is closed", "", true);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    if (PQconsumeInput(connection_) == 0) {
      broken_ = true;
      throw Error("PostgreSQL (" + redacted_ + "): the listening connection broke", "", true);
    }
    bool notified = false;
    while (PGnotify* notification = PQnotifies(connection_)) {
      notified = true;
      PQfreemem(notification);
    }
    if (notified) return true;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd socket{PQsocket(connection_), POLLIN, 0};
    if (socket.fd < 0) {
      broken_ = true;
      throw Error("PostgreSQL (" + redacted_ + "): the listening connection has no socket", "", true);
    }
    ::poll(&socket, 1, static_cast<int>(left.count()));
  }
}

}  // namespace pg

bool PostgresStore::wait_for_work(int timeout_ms) {
  std::lock_guard lock(impl_->listener_mutex);
  if (!impl_->listener || !impl_->listener->healthy()) {
    impl_->listener.reset();
    auto listener = std::make_unique<pg::Connection>(impl_->conninfo, impl_->redacted);
    listener->exec_script(std::string("LISTEN ") + kWorkChannel);
    impl_->listener = std::move(listener);
    return true;  // what was announced while no one listened is lost: look now
  }
  try {
    return impl_->listener->wait_for_notification(timeout_ms);
  } catch (const pg::Error&) {
    impl_->listener.reset();
    throw;
  }
}

}  // namespace floatarm::server::store
