#include "floatarm/server/codec/json_text.hpp"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"

namespace floatarm::server::codec {
namespace {

constexpr std::size_t kMaxDepth = 128;

// nlohmann's messages start "[json.exception.parse_error.101] parse error at
// line 1, column 7: "; the position is reported separately, so keep the rest.
std::string strip_prefix(std::string message) {
  if (const auto bracket = message.find("] ");
      message.starts_with("[json.exception.") && bracket != std::string::npos) {
    message.erase(0, bracket + 2);
  }
  if (message.starts_with("parse error")) {
    if (const auto colon = message.find(": "); colon != std::string::npos) {
      message.erase(0, colon + 2);
    }
  }
  return message;
}

// nlohmann quotes the bytes it last read; keep the message one printable line.
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    }
  }
  return out;
}

[[noreturn]] void throw_parse_error(std::string_view text, std::size_t byte,
                                    const std::string& detail) {
  // Line and column of the 1-based byte nlohmann reports (the offending character).
  byte = std::max<std::size_t>(1, std::min(byte, text.size() + 1));
  const std::string_view before = text.substr(0, byte - 1);
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const std::size_t newline = before.rfind('\n');
  const std::size_t column = newline == std::string_view::npos ? byte : byte - 1 - newline;
  throw ParseError(byte, line, column, printable(detail));
}

// Refuses nesting deeper than kMaxDepth before building anything, so a hostile
// document cannot exhaust memory or stack; the text is not validated here.
void check_depth(std::string_view text) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // skip the escaped character
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) {
        throw_parse_error(text, i + 1,
                          "nested deeper than " + std::to_string(kMaxDepth) + " levels");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// Builds the document (a SAX consumer, so the byte position of every error is
// known) and refuses, by a SpecError naming the path, a duplicate member, a
// number beyond a double's range and a value over the limits, before it is
// placed: what is built never exceeds them.
class StrictDomBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  explicit StrictDomBuilder(const ParseLimits& limits) : limits_(limits) {}

  bool null() { return put(nullptr) != nullptr; }
  bool boolean(bool value) { return put(value) != nullptr; }
  bool number_integer(number_integer_t value) { return put(value) != nullptr; }
  bool number_unsigned(number_unsigned_t value) { return put(value) != nullptr; }
  bool number_float(number_float_t value, const string_t&) { return put(value) != nullptr; }
  bool string(string_t& value) { return put(std::move(value)) != nullptr; }
  bool binary(binary_t& value) { return put(Json::binary(std::move(value))) != nullptr; }

  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& name) {
    if (open_.back().value->contains(name)) {
      return refuse(core::SpecError(member_path(open_.back().path, name), "duplicate field"));
    }
    key_ = std::move(name);
    return true;
  }

  bool parse_error(std::size_t byte, const std::string& token,
                   const nlohmann::detail::exception& e) {
    // 406: a number literal beyond a double's range, a value the user gave.
    if (e.id == 406) {
      return refuse(core::SpecError(next_path(), "must be a finite number (" +
                                                     escape_control(token) +
                                                     " is beyond a double's range)"));
    }
    error_byte_ = byte;
    error_detail_ = strip_prefix(e.what());
    return false;
  }

  Json& root() { return root_; }
  const std::optional<core::SpecError>& refusal() const { return refusal_; }
  std::size_t error_byte() const { return error_byte_; }
  const std::string& error_detail() const { return error_detail_; }

 private:
  struct Open {
    Json* value;
    std::string path;
    std::string pattern;                        // the path with "[]" for indices
    const ParseLimits::Array* limit = nullptr;  // an array's, when one applies
  };

  bool refuse(core::SpecError error) {
    refusal_ = std::move(error);
    return false;
  }

  // The path of the value about to be placed.
  std::string next_path() const {
    if (open_.empty()) return "";
    const Open& parent = open_.back();
    return parent.value->is_array() ? element_path(parent.path, parent.value->size())
                                    : member_path(parent.path, key_);
  }

  // Places `value` in the innermost open container (or as the root) and
  // returns it; nullptr, with the refusal, when a limit does not allow it.
  Json* put(Json value) {
    values_ += value.is_structured() ? ParseLimits::kContainerWeight : 1;
    if (values_ > limits_.max_values) {
      refuse(core::SpecError("",
                             "holds more than " + std::to_string(limits_.max_values) +
                                 " values (an array or object counting as " +
                                 std::to_string(ParseLimits::kContainerWeight) + ")",
                             core::SpecError::Kind::OverLimit));
      return nullptr;
    }
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Open& parent = open_.back();
    if (parent.value->is_array()) {
      if (parent.limit != nullptr && parent.value->size() >= parent.limit->max_elements) {
        refuse(core::SpecError(parent.path, parent.limit->message, parent.limit->kind));
        return nullptr;
      }
      parent.value->push_back(std::move(value));
      return &parent.value->back();
    }
    return &((*parent.value)[key_] = std::move(value));
  }

  bool open(Json container) {
    Open placed;
    if (!open_.empty()) {
      const Open& parent = open_.back();
      placed.path = next_path();
      if (!limits_.arrays.empty()) {
        placed.pattern = parent.value->is_array() ? parent.pattern + "[]"
                                                  : member_path(parent.pattern, key_);
      }
    }
    if (container.is_array()) {
      for (const ParseLimits::Array& limit : limits_.arrays) {
        if (limit.path == placed.pattern) placed.limit = &limit;
      }
    }
    placed.value = put(std::move(container));
    if (placed.value == nullptr) return false;
    open_.push_back(std::move(placed));
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  const ParseLimits& limits_;
  Json root_;
  std::vector<Open> open_;  // innermost last; each lives inside the one before
  string_t key_;
  std::size_t values_ = 0;
  std::optional<core::SpecError> refusal_;
  std::size_t error_byte_ = 0;
  std::string error_detail_;
};

bool is_scalar(const Json& value) { return !value.is_array() && !value.is_object(); }

void format_value(const Json& value, int depth, std::string& out) {
  constexpr auto kReplace = Json::error_handler_t::replace;
  if (is_scalar(value)) {
    out += value.dump(-1, ' ', false, kReplace);
    return;
  }
  if (value.empty()) {
    out += value.is_array() ? "[]" : "{}";
    return;
  }
  // Arrays of numbers (vectors, matrix rows) stay on one line.
  if (value.is_array() && std::all_of(value.begin(), value.end(), is_scalar)) {
    out += '[';
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (i > 0) out += ", ";
      out += value[i].dump(-1, ' ', false, kReplace);
    }
    out += ']';
    return;
  }
  const std::string indent(static_cast<std::size_t>(2 * (depth + 1)), ' ');
  out += value.is_array() ? "[\n" : "{\n";
  bool first = true;
  for (auto it = value.begin(); it != value.end(); ++it) {
    out += first ? "" : ",\n";
    first = false;
    out += indent;
    if (value.is_object()) out += Json(it.key()).dump(-1, ' ', false, kReplace) + ": ";
    format_value(*it, depth + 1, out);
  }
  out +=
      '\n' + std::string(static_cast<std::size_t>(2 * depth), ' ') + (value.is_array() ? ']' : '}');
}

}  // namespace

ParseError::ParseError(std::size_t byte, std::size_t line, std::size_t column,
                       const std::string& detail)
    : std::invalid_argument("malformed JSON at byte " + std::to_string(byte) + " (line " +
                            std::to_string(line) + ", column " + std::to_string(column) +
                            "): " + detail),
      byte_(byte),
      line_(line),
      column_(column),
      detail_(detail) {}

ParseLimits request_limits(std::size_t max_entries) {
  constexpr std::size_t kDocumentValues = std::size_t{1} << 16;
  constexpr std::size_t kValuesPerEntry = 12;
  ParseLimits limits;
  const std::size_t room = std::numeric_limits<std::size_t>::max() - kDocumentValues;
  limits.max_values = kDocumentValues + std::min(max_entries, room / kValuesPerEntry) * kValuesPerEntry;
  return limits;
}

Json parse_json(std::string_view text, const ParseLimits& limits) {
  check_depth(text);
  StrictDomBuilder builder(limits);
  if (Json::sax_parse(text, &builder)) return std::move(builder.root());
  if (builder.refusal()) throw *builder.refusal();
  throw_parse_error(text, builder.error_byte(), builder.error_detail());
}

std::string format_json(const Json& value) {
  std::string out;
  format_value(value, 0, out);
  out += '\n';
  return out;
}

}  // namespace floatarm::server::codec
