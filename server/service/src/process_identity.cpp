#include "floatarm/server/service/process_identity.hpp"

#include <unistd.h>

#include <array>

namespace floatarm::server::service {
namespace {

std::string host_name() {
  std::array<char, 256> name{};
  if (::gethostname(name.data(), name.size() - 1) != 0 || name[0] == '\0') return "unknown-host";
  std::string host(name.data());
  // '/' and '#' separate the parts of a worker's name.
  for (char& c : host) {
    if (c == '/' || c == '#') c = '_';
  }
  return host;
}

}  // namespace

store::ProcessInfo this_process(const std::string& role, unsigned threads) {
  store::ProcessInfo process;
  process.host = host_name();
  process.pid = static_cast<std::int64_t>(::getpid());
  process.started_ms = store::now_ms();
  process.id = process.host + "/" + std::to_string(process.pid) + "/" +
               std::to_string(process.started_ms);
  process.role = role;
  process.threads = threads;
  process.version = FLOATARM_VERSION;
  return process;
}

std::string worker_name(const store::ProcessInfo& process, unsigned number) {
  return process.id + "#" + std::to_string(number);
}

}  // namespace floatarm::server::service
