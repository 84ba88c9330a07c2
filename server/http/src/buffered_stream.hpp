#pragma once
// An httplib::Stream over one request the front has already read whole, and
// the response httplib writes into a string: a pool thread never waits on a
// socket (connection_front.hpp).

#include <httplib.h>

#include <string>
#include <string_view>

namespace floatarm::server::http {

struct Peer {
  std::string remote_ip;
  int remote_port = 0;
  std::string local_ip;
  int local_port = 0;
};

class BufferedStream final : public httplib::Stream {
 public:
  BufferedStream(std::string_view request, const Peer& peer, std::string& response)
      : request_(request), peer_(peer), response_(response) {}

  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* destination, size_t size) override;
  // The front answered "Expect: 100-continue" itself when the body was late:
  // httplib's own interim 100 response is not passed on.
  ssize_t write(const char* source, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  // No socket: httplib only compares it with FD_SETSIZE.
  socket_t socket() const override { return -1; }

 private:
  std::string_view request_;
  std::size_t read_ = 0;
  const Peer& peer_;
  std::string& response_;
};

}  // namespace floatarm::server::http
