#include "connection_front.hpp"

#include "handler_pool.hpp"
#include "listening_socket.hpp"

#include <fcntl.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace floatarm::server::http {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint64_t kListenKey = 0;
constexpr std::uint64_t kWakeKey = 1;
constexpr std::size_t kReadChunkBytes = 64 * 1024;
constexpr std::size_t kReadPerEventBytes = 1 << 20;  // then the next connection's turn
constexpr std::chrono::milliseconds kDeadlineSweepPeriod{100};
constexpr std::chrono::milliseconds kLingerAfterClose{2'000};
constexpr std::chrono::milliseconds kAcceptPauseWhenOutOfFiles{100};
constexpr std::size_t kFileDescriptorsKeptFree = 128;  // the database, logs, the workers' files
constexpr std::string_view kContinue = "HTTP/1.1 100 Continue\r\n\r\n";

enum class State {
  Reading,   // between requests, or reading one
  Handling,  // a whole request is with a pool thread
  Writing,   // its response is being sent
  Closing,   // the last response was sent: discard what arrives until EOF (lingering close)
};

struct Connection {
  int fd = -1;
  Peer peer;
  State state = State::Reading;
  std::uint32_t watched_events = 0;  // 0 = not in the epoll set
  std::string received;              // bytes not yet handed to a handler
  bool request_started = false;
  Clock::time_point request_started_at;
  Clock::time_point idle_since;
  std::size_t complete_at_bytes = 0;  // known end of the request being read (0 = not known)
  bool continue_sent = false;
  bool peer_closed = false;  // the peer sent EOF: answer what is buffered, then close
  std::string sending;
  std::size_t sent = 0;
  Clock::time_point last_write_progress;
  bool close_after_write = false;
  Clock::time_point closing_deadline;
  std::size_t requests = 0;
};

}  // namespace

struct ConnectionFront::Impl {
  FrontOptions options;
  RequestHandler handler;
  RefusalWriter refusal;

  int listen_fd = -1;
  int epoll_fd = -1;
  int wake_fd = -1;
  std::atomic<bool> stopping{false};

  // The event loop's own state: touched by run()'s thread only.
  std::unordered_map<std::uint64_t, Connection> connections;
  std::unordered_map<std::string, std::size_t> connections_per_client;
  std::uint64_t next_connection = 2;
  std::size_t buffered_request_bytes = 0;
  std::size_t requests_handling = 0;
  Clock::time_point last_activity = Clock::now();
  bool accepting = true;
  Clock::time_point accept_paused_until;

  HandlerPool pool;

  Impl(FrontOptions o, RequestHandler h, RefusalWriter r)
      : options(std::move(o)),
        handler(std::move(h)),
        refusal(std::move(r)),
        pool(handler, refusal, [this] { wake(); }) {
    if (options.max_connections == 0) options.max_connections = connections_the_descriptor_limit_allows(kFileDescriptorsKeptFree);
    if (options.max_buffered_request_bytes == 0) {
      options.max_buffered_request_bytes = std::max<std::size_t>(64u << 20, 16 * options.framing.max_body_bytes);
    }
    wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    if (wake_fd < 0 || epoll_fd < 0) throw std::runtime_error(std::string("cannot start the HTTP front: ") + std::strerror(errno));
  }

  ~Impl() {
    for (auto& [id, connection] : connections) ::close(connection.fd);
    if (listen_fd >= 0) ::close(listen_fd);
    ::close(epoll_fd);
    ::close(wake_fd);
  }

  void wake() const {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
  }

  // --- epoll bookkeeping ------------------------------------------------

  void watch(std::uint64_t id, Connection& connection, std::uint32_t events) {
    if (events == connection.watched_events) return;
    epoll_event event{};
    event.events = events;
    event.data.u64 = id;
    const int operation = connection.watched_events == 0 ? EPOLL_CTL_ADD : (events == 0 ? EPOLL_CTL_DEL : EPOLL_CTL_MOD);
    epoll_ctl(epoll_fd, operation, connection.fd, operation == EPOLL_CTL_DEL ? nullptr : &event);
    connection.watched_events = events;
  }

  void close_connection(std::uint64_t id) {
    const auto found = connections.find(id);
    if (found == connections.end()) return;
    Connection& connection = found->second;
    watch(id, connection, 0);
    ::close(connection.fd);
    buffered_request_bytes -= connection.received.size();
    const auto client = connections_per_client.find(connection.peer.remote_ip);
    if (client != connections_per_client.end() && --client->second == 0) connections_per_client.erase(client);
    connections.erase(found);
  }

  // --- accepting --------------------------------------------------------

  // A connection refused at the door: its answer, best effort, then closed.
  void refuse_at_accept(int fd, int status, const std::string& message) {
    const std::string response = refusal(status, message, "");
    [[maybe_unused]] const ssize_t n = ::send(fd, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    ::shutdown(fd, SHUT_WR);
    ::close(fd);
  }

  void pause_accepting(Clock::time_point now) {
    epoll_ctl(epoll_fd, EPOLL_CTL_DEL, listen_fd, nullptr);
    accepting = false;
    accept_paused_until = now + kAcceptPauseWhenOutOfFiles;
  }

  void resume_accepting() {
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.u64 = kListenKey;
    epoll_ctl(epoll_fd, EPOLL_CTL_ADD, listen_fd, &event);
    accepting = true;
  }

  void accept_connections(Clock::time_point now) {
    for (;;) {
      sockaddr_storage remote{};
      socklen_t remote_size = sizeof remote;
      const int fd = accept4(listen_fd, reinterpret_cast<sockaddr*>(&remote), &remote_size, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EINTR || errno == ECONNABORTED) continue;
        if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) pause_accepting(now);
        return;
      }
      Peer peer;
      peer.remote_ip = socket_address_text(remote, &peer.remote_port);
      if (connections.size() >= options.max_connections) {
        refuse_at_accept(fd, 503, "the server holds its maximum of " + std::to_string(options.max_connections) +
                                      " connections: retry later");
        continue;
      }
      std::size_t& from_client = connections_per_client[peer.remote_ip];
      if (from_client >= options.max_connections_per_client) {
        refuse_at_accept(fd, 503, "too many connections from " + peer.remote_ip + " (at most " +
                                      std::to_string(options.max_connections_per_client) +
                                      ", --max-connections-per-client): retry later");
        continue;
      }
      ++from_client;
      sockaddr_storage local{};
      socklen_t local_size = sizeof local;
      if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &local_size) == 0) {
        peer.local_ip = socket_address_text(local, &peer.local_port);
      }
      // Responses are written in one piece, but a request's reply must not
      // wait for the client's delayed ACK (Nagle).
      const int yes = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
      const std::uint64_t id = next_connection++;
      Connection& connection = connections[id];
      connection.fd = fd;
      connection.peer = std::move(peer);
      connection.idle_since = now;
      watch(id, connection, EPOLLIN);
    }
  }

  // --- reading ----------------------------------------------------------

  std::size_t max_received_bytes() const {
    return options.framing.max_head_bytes + options.framing.max_body_bytes + kReadChunkBytes;
  }

  void on_readable(std::uint64_t id, Connection& connection, Clock::time_point now) {
    std::array<char, kReadChunkBytes> buffer;
    std::size_t read_now = 0;
    while (read_now < kReadPerEventBytes) {
      const ssize_t n = ::recv(connection.fd, buffer.data(), buffer.size(), 0);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        close_connection(id);
        return;
      }
      if (n == 0) {
        connection.peer_closed = true;
        if (connection.state == State::Closing) {
          close_connection(id);
          return;
        }
        watch(id, connection, 0);
        break;
      }
      read_now += static_cast<std::size_t>(n);
      if (connection.state == State::Closing) continue;  // discarded
      if (buffered_request_bytes + static_cast<std::size_t>(n) > options.max_buffered_request_bytes) {
        refuse(id, connection, 503, "the server is receiving too many request bytes at once: retry later", now);
        return;
      }
      connection.received.append(buffer.data(), static_cast<std::size_t>(n));
      buffered_request_bytes += static_cast<std::size_t>(n);
      if (connection.received.size() >= max_received_bytes()) break;
    }
    if (connection.state == State::Reading) advance(id, connection, now);
  }

  // Reading: is a whole request buffered? Then it goes to the pool.
  void advance(std::uint64_t id, Connection& connection, Clock::time_point now) {
    if (!connection.request_started) {
      // Empty lines before a request line are ignored (RFC 9112 §2.2).
      std::size_t blank = 0;
      while (blank < connection.received.size() &&
             (connection.received[blank] == '\r' || connection.received[blank] == '\n')) {
        ++blank;
      }
      if (blank > 0) {
        connection.received.erase(0, blank);
        buffered_request_bytes -= blank;
      }
    }
    if (connection.received.empty()) {
      if (connection.peer_closed) close_connection(id);
      return;
    }
    if (!connection.request_started) {
      connection.request_started = true;
      connection.request_started_at = now;
    }
    if (connection.complete_at_bytes != 0 && connection.received.size() < connection.complete_at_bytes) {
      if (connection.peer_closed) close_connection(id);
      return;
    }
    const Framing framing = frame_request(connection.received, options.framing);
    switch (framing.status) {
      case Framing::Status::Refused:
        refuse(id, connection, framing.refusal_status, framing.refusal, now, framing.refusal_field);
        return;
      case Framing::Status::Incomplete:
        if (connection.peer_closed) {
          close_connection(id);
          return;
        }
        connection.complete_at_bytes = framing.complete_at_bytes;
        if (framing.expects_continue && !connection.continue_sent) {
          connection.continue_sent = true;
          const ssize_t n = ::send(connection.fd, kContinue.data(), kContinue.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
          if (n != static_cast<ssize_t>(kContinue.size())) close_connection(id);
        }
        return;
      case Framing::Status::Complete:
        dispatch(id, connection, framing.request_bytes);
        return;
    }
  }

  void dispatch(std::uint64_t id, Connection& connection, std::size_t request_bytes) {
    HandlerTask task;
    task.connection = id;
    task.fd = connection.fd;
    // The whole buffer is one request (the common case, a big body's too):
    // moved, not copied.
    if (request_bytes == connection.received.size()) {
      task.request = std::move(connection.received);
      connection.received.clear();
    } else {
      task.request = connection.received.substr(0, request_bytes);
    }
    task.peer = connection.peer;
    task.close_requested = ++connection.requests >= options.max_requests_per_connection ||
                           stopping.load(std::memory_order_relaxed);
    connection.received.erase(0, request_bytes);
    buffered_request_bytes -= request_bytes;
    if (connection.received.empty() && connection.received.capacity() > kReadChunkBytes) {
      std::string().swap(connection.received);  // a big body's buffer goes back
    }
    connection.request_started = false;
    connection.complete_at_bytes = 0;
    connection.continue_sent = false;
    connection.state = State::Handling;
    ++requests_handling;
    last_activity = Clock::now();
    watch(id, connection, 0);  // nothing is read while the request is handled
    pool.submit(std::move(task));
  }

  // --- writing ----------------------------------------------------------

  void send_response(std::uint64_t id, Connection& connection, std::string response, bool close, Clock::time_point now,
                     std::size_t already_sent = 0) {
    connection.sending = std::move(response);
    connection.sent = already_sent;
    connection.close_after_write = close;
    connection.last_write_progress = now;
    connection.state = State::Writing;
    on_writable(id, connection, now);
  }

  // The front's own answer (framing, deadline, limits): the connection closes after it.
  void refuse(std::uint64_t id, Connection& connection, int status, const std::string& message, Clock::time_point now,
              const std::string& field = "") {
    buffered_request_bytes -= connection.received.size();
    std::string().swap(connection.received);
    connection.request_started = false;
    send_response(id, connection, refusal(status, message, field), true, now);
  }

  void on_writable(std::uint64_t id, Connection& connection, Clock::time_point now) {
    while (connection.sent < connection.sending.size()) {
      const ssize_t n = ::send(connection.fd, connection.sending.data() + connection.sent,
                               connection.sending.size() - connection.sent, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) {
          watch(id, connection, EPOLLOUT);
          return;
        }
        close_connection(id);
        return;
      }
      connection.sent += static_cast<std::size_t>(n);
      connection.last_write_progress = now;
    }
    std::string().swap(connection.sending);
    if (connection.close_after_write) {
      begin_lingering_close(id, connection, now);
      return;
    }
    connection.state = State::Reading;
    connection.idle_since = now;
    if (!connection.peer_closed) watch(id, connection, EPOLLIN);
    advance(id, connection, now);  // a pipelined request may be waiting
  }

  // Closing at once would reset the connection if the client is still
  // sending (a refused body), and a reset can destroy the response before the
  // client reads it: stop writing, discard what arrives, close at EOF or soon.
  void begin_lingering_close(std::uint64_t id, Connection& connection, Clock::time_point now) {
    if (connection.peer_closed) {
      close_connection(id);
      return;
    }
    ::shutdown(connection.fd, SHUT_WR);
    connection.state = State::Closing;
    connection.closing_deadline = now + kLingerAfterClose;
    watch(id, connection, EPOLLIN);
  }

  void on_handled(HandlerResult& result, Clock::time_point now) {
    --requests_handling;
    last_activity = now;
    const auto found = connections.find(result.connection);
    if (found == connections.end()) return;
    send_response(found->first, found->second, std::move(result.handled.response), result.handled.close, now,
                  result.sent);
  }

  void take_done(Clock::time_point now) {
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd, &count, sizeof count);
    for (HandlerResult& result : pool.take_results()) on_handled(result, now);
  }

  // --- deadlines --------------------------------------------------------

  void enforce_deadlines(Clock::time_point now) {
    std::vector<std::uint64_t> idle, late, stalled;
    for (auto& [id, connection] : connections) {
      switch (connection.state) {
        case State::Reading:
          if (connection.request_started) {
            if (now - connection.request_started_at > options.request_timeout) late.push_back(id);
          } else if (now - connection.idle_since > options.keep_alive_timeout) {
            idle.push_back(id);
          }
          break;
        case State::Writing:
          if (now - connection.last_write_progress > options.write_timeout) stalled.push_back(id);
          break;
        case State::Closing:
          if (now > connection.closing_deadline) stalled.push_back(id);
          break;
        case State::Handling:
          break;
      }
    }
    for (const std::uint64_t id : idle) close_connection(id);
    for (const std::uint64_t id : stalled) close_connection(id);
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", std::chrono::duration<double>(options.request_timeout).count());
    for (const std::uint64_t id : late) {
      refuse(id, connections.at(id), 408,
             std::string("the request was not complete within ") + seconds + " s of its first byte (--request-timeout-s)",
             now);
    }
  }

  // --- the loop ---------------------------------------------------------

  void on_event(const epoll_event& event, Clock::time_point now) {
    const auto found = connections.find(event.data.u64);
    if (found == connections.end()) return;
    const std::uint64_t id = found->first;
    Connection& connection = found->second;
    if ((event.events & EPOLLOUT) && connection.state == State::Writing) {
      on_writable(id, connection, now);
      return;
    }
    if (event.events & (EPOLLIN | EPOLLHUP | EPOLLERR)) {
      if (connection.state == State::Writing) {
        if (event.events & EPOLLERR) close_connection(id);
        return;
      }
      on_readable(id, connection, now);
    }
  }

  void run() {
    resume_accepting();
    epoll_event wake_event{};
    wake_event.events = EPOLLIN;
    wake_event.data.u64 = kWakeKey;
    epoll_ctl(epoll_fd, EPOLL_CTL_ADD, wake_fd, &wake_event);
    pool.start(options.handler_threads);

    std::array<epoll_event, 256> events;
    Clock::time_point last_sweep = Clock::now();
    while (!stopping.load()) {
      const int n = epoll_wait(epoll_fd, events.data(), static_cast<int>(events.size()),
                               static_cast<int>(kDeadlineSweepPeriod.count()));
      const Clock::time_point now = Clock::now();
      for (int i = 0; i < n; ++i) {
        if (events[i].data.u64 == kListenKey) {
          accept_connections(now);
        } else if (events[i].data.u64 == kWakeKey) {
          take_done(now);
        } else {
          on_event(events[i], now);
        }
      }
      if (now - last_sweep >= kDeadlineSweepPeriod) {
        enforce_deadlines(now);
        last_sweep = now;
      }
      if (!accepting && now >= accept_paused_until) resume_accepting();
      if (options.when_idle && requests_handling == 0 && buffered_request_bytes == 0 &&
          now - last_activity >= options.idle_period) {
        options.when_idle();
        last_activity = Clock::now();
      }
    }
    finish();
  }

  // Stop: no new connections; what the pool holds is answered, best effort;
  // then every connection is closed.
  void finish() {
    if (accepting) epoll_ctl(epoll_fd, EPOLL_CTL_DEL, listen_fd, nullptr);
    ::close(listen_fd);
    listen_fd = -1;
    pool.stop();
    take_done(Clock::now());
    std::vector<std::uint64_t> ids;
    for (const auto& [id, connection] : connections) ids.push_back(id);
    for (const std::uint64_t id : ids) close_connection(id);
  }
};

ConnectionFront::ConnectionFront(FrontOptions options, RequestHandler handler, RefusalWriter refusal)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(handler), std::move(refusal))) {}

ConnectionFront::~ConnectionFront() = default;

int ConnectionFront::bind(const std::string& host, int port) {
  const ListeningSocket socket = listen_on(host, port);
  impl_->listen_fd = socket.fd;
  return socket.port;
}

void ConnectionFront::run() { impl_->run(); }

void ConnectionFront::stop() {
  impl_->stopping.store(true);
  impl_->wake();
}

}  // namespace floatarm::server::http
