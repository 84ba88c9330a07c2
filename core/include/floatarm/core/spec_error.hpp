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
  // What is wrong, for callers that answer differently (the API: 422 or 413).
  enum class Kind {
    Invalid,    // a value the format or the physics does not allow
    OverLimit,  // valid, but larger than a limit the caller set (a sweep's max_points)
  };

  SpecError(std::string field, const std::string& message, Kind kind = Kind::Invalid)
      : std::invalid_argument(field + ": " + message),
        field_(std::move(field)),
        message_(message),
        kind_(kind) {}

  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }
  Kind kind() const { return kind_; }

  // The same error with `prefix` put before the field path (`model.` + `links[0].length_m`).
  SpecError prefixed(const std::string& prefix) const {
    return SpecError(prefix + (field_.empty() || field_[0] == '[' ? "" : ".") + field_, message_,
                     kind_);
  }

 private:
  std::string field_;
  std::string message_;
  Kind kind_;
};

}  // namespace floatarm::core
