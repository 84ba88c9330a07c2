#pragma once
// A small command-line parser shared by the subcommands: long options only
// (`--name`, `--name VALUE`, `--name=VALUE`), `-h`/`--help` everywhere, `--`
// ends the options, `-` is a positional (standard input).

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace floatarm::server::cli {

struct OptionSpec {
  std::string_view name;        // "--output"
  std::string_view value_name;  // "FILE"; empty for a flag
  std::string_view help;
};

class ParsedArguments {
 public:
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help() const { return help_; }
  bool flag(std::string_view name) const { return values_.contains(std::string(name)); }
  std::optional<std::string> value(std::string_view name) const;

 private:
  friend ParsedArguments parse_arguments(std::span<const std::string>, std::span<const OptionSpec>,
                                         std::size_t);
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> values_;  // flags map to ""
  bool help_ = false;
};

// Throws UsageError for an unknown option, a missing value, a repeated option
// or a positional count other than `positionals` (not checked with --help).
ParsedArguments parse_arguments(std::span<const std::string> args,
                                std::span<const OptionSpec> options, std::size_t positionals);

}  // namespace floatarm::server::cli
