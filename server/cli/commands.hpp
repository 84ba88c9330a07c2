#pragma once
// The subcommands. To add one (`run`, `sweep`, `serve`, ...): write
// <name>_command.cpp defining `const Command& <name>_command()`, declare it
// here and add it to the table in main.cpp.

#include "command.hpp"

namespace floatarm::server::cli {

const Command& dynamics_command();
const Command& simulate_command();
const Command& run_command();
const Command& reproduce_command();
const Command& sweep_command();
const Command& study_command();
const Command& bound_command();
const Command& serve_command();
const Command& worker_command();
const Command& store_command();

}  // namespace floatarm::server::cli
