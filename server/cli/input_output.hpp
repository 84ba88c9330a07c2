#pragma once
// Files in and out of the CLI. Failures are InputErrors naming the file.

#include <optional>
#include <string>

#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::cli {

// The whole file, or standard input for "-".
std::string read_text(const std::string& path);
// read_text + codec::parse_json; a malformed document is an InputError with its byte position.
codec::Json read_json(const std::string& path);
// To `path` if given, else to standard output.
void write_text(const std::optional<std::string>& path, const std::string& text);

}  // namespace floatarm::server::cli
