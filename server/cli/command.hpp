#pragma once
// One subcommand of `floatarm`: its name, help and entry point. Each lives in
// its own <name>_command.cpp; main.cpp lists them (commands.hpp).

#include <cstddef>
#include <span>
#include <string_view>

#include "arguments.hpp"

namespace floatarm::server::cli {

struct Command {
  std::string_view name;
  std::string_view summary;      // one line in `floatarm --help`
  std::string_view synopsis;     // after "usage: floatarm "
  std::string_view description;  // body of `floatarm <name> --help`
  std::span<const OptionSpec> options;
  std::size_t positionals;                  // how many input files
  int (*run)(const ParsedArguments& args);  // returns the exit code
};

}  // namespace floatarm::server::cli
