#pragma once
// The one error type for invalid input: it names the offending field by its
// path (`links[1].body.mass_kg`) so a user can find and fix it. Runtime
// outcomes of a simulation (unreachable target, numerical failure) are not
// errors; they are statuses on results.

#include <stdexcept>
#include <string>

namespace floatarm::core {

class SpecError : public std::invalid_argument {
 public:
  SpecError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)), message_(message) {}

  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

  // The same error with `prefix` put before the field path (`model.` + `links[0].length_m`).
  SpecError prefixed(const std::string& prefix) const {
    return SpecError(prefix + (field_.empty() || field_[0] == '[' ? "" : ".") + field_, message_);
  }

 private:
  std::string field_;
  std::string message_;
};

}  // namespace floatarm::core
