#pragma once
// Strict reading of decoded JSON into core types. Every error is a
// core::SpecError whose field is the path of the offending value relative to
// the value being decoded (`links[0].body.mass_kg`); callers that embed a
// value in a larger document add their prefix with with_prefix().
//
// ObjectReader is the one place unknown members are rejected: each member a
// decoder understands is claimed with get()/require(), and finish() reports
// the first member nobody claimed, so a typo never falls back to a default.

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/core/types.hpp"
#include "floatarm/server/codec/json.hpp"

namespace floatarm::server::codec {

// `text` with every control character (below U+0020, and U+007F) written as
// \u00XX: what a user wrote, whole and on one line, for an error's field or
// message (an embedded NUL would otherwise cut the C string of what()).
std::string escape_control(std::string_view text);

// `parent.key`, or `key` when parent is the root (""); the key escape_control()ed.
std::string member_path(std::string_view parent, std::string_view key);
// `parent[index]`.
std::string element_path(std::string_view parent, std::size_t index);

// Runs `decode` and puts `prefix` before the field of any SpecError it throws.
template <class Decode>
auto with_prefix(const std::string& prefix, Decode&& decode) -> decltype(decode()) {
  try {
    return decode();
  } catch (const core::SpecError& e) {
    throw e.prefixed(prefix);
  }
}

class ObjectReader {
 public:
  // Throws SpecError(path, "must be an object") unless `value` is an object.
  ObjectReader(const Json& value, std::string path);
  ObjectReader(Json&&, std::string) = delete;  // it keeps a reference to the value

  const std::string& path() const { return path_; }
  std::string path_of(std::string_view key) const { return member_path(path_, key); }
  bool has(std::string_view key) const;

  // Claims `key`; nullptr when it is absent (a JSON null is returned as a value).
  const Json* get(std::string_view key);
  // Claims `key`; throws SpecError(path.key, "is required") when it is absent.
  const Json& require(std::string_view key);
  // Throws SpecError(path.key, message) if `key` is present (claims nothing).
  void forbid(std::string_view key, const std::string& message) const;

  // Typed optional members: leave `out` alone when absent, return whether present.
  bool read_number(std::string_view key, double& out);
  bool read_integer(std::string_view key, int& out);
  bool read_string(std::string_view key, std::string& out);
  // true or false; anything else is "must be true or false".
  bool read_bool(std::string_view key, bool& out);
  bool read_vec3(std::string_view key, core::Vec3& out);
  bool read_vector(std::string_view key, core::VecX& out);

  // Throws SpecError(path.key, "unknown field") for the first member not claimed.
  void finish() const;

 private:
  const Json& value_;
  std::string path_;
  std::vector<std::string> claimed_;
};

// A finite number. Strings such as "NaN" or "inf" get a message saying JSON has none.
double read_number(const Json& value, const std::string& path);
// An integer in [INT_MIN, INT_MAX] (2.0 is not an integer; write 2).
int read_integer(const Json& value, const std::string& path);
// Throws SpecError(path, ...) for a float where an integer is wanted, saying
// how to write it (2.0 -> 2) or that it is none (1.5, 1e300).
[[noreturn]] void refuse_float_as_integer(const Json& value, const std::string& path);
std::string read_string(const Json& value, const std::string& path);
// An array; throws "must be an array".
const Json& read_array(const Json& value, const std::string& path);
// An array of finite numbers; with `size`, exactly that many.
core::VecX read_vector(const Json& value, const std::string& path,
                       std::optional<std::size_t> size = std::nullopt);
core::Vec3 read_vec3(const Json& value, const std::string& path);

// A string that must be one of `choices`; the message lists them.
template <class Enum>
Enum read_enum(const Json& value, const std::string& path,
               std::initializer_list<std::pair<std::string_view, Enum>> choices) {
  const std::string text = read_string(value, path);
  std::string listed;
  for (const auto& [name, choice] : choices) {
    if (name == text) return choice;
    listed += (listed.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  }
  throw core::SpecError(path,
                        "must be one of " + listed + " (got \"" + escape_control(text) + "\")");
}

}  // namespace floatarm::server::codec
