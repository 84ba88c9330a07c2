#pragma once
// The CLI's own failures, beside core::SpecError (a field of the input is
// invalid). main() turns each into one line on stderr and an exit code.

#include <stdexcept>
#include <string>

namespace floatarm::server::cli {

// Exit codes (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // numerical or internal failure
inline constexpr int kExitBadInput = 2;  // bad arguments, unreadable or invalid input

// Bad command line: the message is followed by the usage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input that cannot be read or parsed, or an output that cannot be written.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace floatarm::server::cli
