#include "arguments.hpp"

#include <algorithm>

#include "errors.hpp"

namespace floatarm::server::cli {

std::optional<std::string> ParsedArguments::value(std::string_view name) const {
  const auto it = values_.find(std::string(name));
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

ParsedArguments parse_arguments(std::span<const std::string> args,
                                std::span<const OptionSpec> options, std::size_t positionals) {
  ParsedArguments parsed;
  bool options_ended = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (options_ended || arg == "-" || !arg.starts_with("-")) {
      parsed.positionals_.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      parsed.help_ = true;
      continue;
    }
    const std::size_t equals = arg.find('=');
    const std::string name = arg.substr(0, equals);
    const auto spec = std::find_if(options.begin(), options.end(),
                                   [&](const OptionSpec& o) { return o.name == name; });
    if (spec == options.end()) throw UsageError("unknown option '" + name + "'");
    if (parsed.values_.contains(name)) throw UsageError("option '" + name + "' given twice");
    if (spec->value_name.empty()) {
      if (equals != std::string::npos) throw UsageError("option '" + name + "' takes no value");
      parsed.values_[name] = "";
    } else if (equals != std::string::npos) {
      parsed.values_[name] = arg.substr(equals + 1);
    } else if (i + 1 < args.size()) {
      parsed.values_[name] = args[++i];
    } else {
      throw UsageError("option '" + name + "' needs a value (" + std::string(spec->value_name) +
                       ")");
    }
  }
  if (!parsed.help_ && parsed.positionals_.size() != positionals) {
    throw UsageError("expected " + std::to_string(positionals) + " input file" +
                     (positionals == 1 ? "" : "s") + ", got " +
                     std::to_string(parsed.positionals_.size()));
  }
  return parsed;
}

}  // namespace floatarm::server::cli
