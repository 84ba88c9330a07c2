#pragma once
// Who this process is to the store: an id unique across machines and
// restarts, "host/pid/start" (the host's name, the process id, the start in
// ms since the epoch), so two machines' `floatarm worker` processes, or one
// restarted with a reused pid, never share a worker name.

#include <string>

#include "floatarm/server/store/rows.hpp"

namespace floatarm::server::service {

// `role`: "serve" or "worker"; `threads`: its worker threads.
store::ProcessInfo this_process(const std::string& role, unsigned threads);

// The name worker thread `number` (1, 2, ...) claims under: "<process id>#<number>".
std::string worker_name(const store::ProcessInfo& process, unsigned number);

}  // namespace floatarm::server::service
