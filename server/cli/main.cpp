// `floatarm`: dispatches to one subcommand per file (commands.hpp) and turns
// every failure into one line on stderr and an exit code (docs/cli.md).

#include <array>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "errors.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::server::cli {
namespace {

#ifndef FLOATARM_VERSION
#define FLOATARM_VERSION "unknown"
#endif

const std::array kCommands = {&serve_command(),    &worker_command(),    &store_command(),
                               &run_command(),      &sweep_command(),     &study_command(),
                               &bound_command(),    &reproduce_command(), &dynamics_command(),
                               &simulate_command()};

const Command* find_command(const std::string& name) {
  for (const Command* command : kCommands) {
    if (command->name == name) return command;
  }
  return nullptr;
}

void print_usage(std::ostream& out) {
  out << "usage: floatarm <command> [options] <input.json>\n"
         "       floatarm <command> --help\n"
         "       floatarm --help | --version\n\n"
         "commands:\n";
  for (const Command* command : kCommands) {
    out << "  " << command->name << std::string(12 - command->name.size(), ' ') << command->summary
        << '\n';
  }
  out << "\nexit codes: 0 ok, 1 numerical or internal failure, 2 bad input or usage\n";
}

void print_command_usage(const Command& command, std::ostream& out) {
  out << "usage: floatarm " << command.synopsis << '\n';
}

void print_command_help(const Command& command, std::ostream& out) {
  print_command_usage(command, out);
  out << '\n' << command.description << "\n\noptions:\n";
  const auto row = [&out](std::string left, std::string_view help) {
    out << "  " << left << std::string(left.size() < 20 ? 20 - left.size() : 1, ' ') << help
        << '\n';
  };
  for (const OptionSpec& option : command.options) {
    std::string left(option.name);
    if (!option.value_name.empty()) left.append(" ").append(option.value_name);
    row(left, option.help);
  }
  row("-h, --help", "show this help");
}

// "model.links[0].mass_kg: must be > 0"; a whole-document error has no field.
std::string describe(const core::SpecError& e) {
  return (e.field().empty() ? std::string("input") : e.field()) + ": " + e.message();
}

int run_command(const Command& command, const std::vector<std::string>& args) {
  try {
    const ParsedArguments parsed = parse_arguments(args, command.options, command.positionals);
    if (parsed.help()) {
      print_command_help(command, std::cout);
      return kExitOk;
    }
    return command.run(parsed);
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    print_command_usage(command, std::cerr);
    std::cerr << "run 'floatarm " << command.name << " --help' for the options\n";
    return kExitBadInput;
  }
}

int dispatch(const std::vector<std::string>& args) {
  if (args.empty()) {
    std::cerr << "error: no command given\n";
    print_usage(std::cerr);
    return kExitBadInput;
  }
  const std::string& first = args[0];
  if (first == "-h" || first == "--help" || (first == "help" && args.size() == 1)) {
    print_usage(std::cout);
    return kExitOk;
  }
  if (first == "--version") {
    std::cout << "floatarm " << FLOATARM_VERSION << '\n';
    return kExitOk;
  }
  // `floatarm help <command>` is `floatarm <command> --help`.
  const bool help = first == "help" && args.size() == 2;
  const std::string& name = help ? args[1] : first;
  const Command* command = find_command(name);
  if (command == nullptr) {
    std::cerr << "error: unknown " << (name.starts_with("-") ? "option '" : "command '") << name
              << "'\n";
    print_usage(std::cerr);
    return kExitBadInput;
  }
  if (help) {
    print_command_help(*command, std::cout);
    return kExitOk;
  }
  return run_command(*command, std::vector<std::string>(args.begin() + 1, args.end()));
}

}  // namespace
}  // namespace floatarm::server::cli

int main(int argc, char** argv) {
  using namespace floatarm::server::cli;
  try {
    return dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const floatarm::core::SpecError& e) {
    std::cerr << "error: " << describe(e) << '\n';
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitFailure;
  } catch (...) {
    std::cerr << "error: unknown internal failure\n";
    return kExitFailure;
  }
}
