#include "buffered_stream.hpp"

#include <algorithm>
#include <cstring>

namespace floatarm::server::http {

ssize_t BufferedStream::read(char* destination, size_t size) {
  const std::size_t n = std::min(size, request_.size() - read_);
  std::memcpy(destination, request_.data() + read_, n);
  read_ += n;
  return static_cast<ssize_t>(n);
}

ssize_t BufferedStream::write(const char* source, size_t size) {
  const std::string_view text(source, size);
  if (response_.empty() && text.starts_with("HTTP/1.1 100 ")) return static_cast<ssize_t>(size);
  response_.append(text);
  return static_cast<ssize_t>(size);
}

void BufferedStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = peer_.remote_ip;
  port = peer_.remote_port;
}

void BufferedStream::get_local_ip_and_port(std::string& ip, int& port) const {
  ip = peer_.local_ip;
  port = peer_.local_port;
}

}  // namespace floatarm::server::http
