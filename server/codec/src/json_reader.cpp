#include "floatarm/server/codec/json_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>

#include "floatarm/server/codec/csv.hpp"

namespace floatarm::server::codec {
namespace {

using core::SpecError;

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// "a string", "an array", ... for messages such as "must be a number, not a string".
std::string describe(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

[[noreturn]] void wrong_type(const Json& value, const std::string& path,
                             const std::string& wanted) {
  throw SpecError(path, "must be " + wanted + ", not " + describe(value));
}

}  // namespace

void refuse_float_as_integer(const Json& value, const std::string& path) {
  const double x = value.get<double>();
  constexpr double kInt64 = 9223372036854775808.0;  // 2^63
  if (x == std::trunc(x) && std::abs(x) < kInt64) {
    throw SpecError(path, "must be an integer written without a decimal point or exponent (" +
                              std::to_string(static_cast<std::int64_t>(x)) + ")");
  }
  throw SpecError(path, "must be an integer, not " + format_number(x));
}

std::string escape_control(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      out += c;
    } else {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\u00";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    }
  }
  return out;
}

std::string member_path(std::string_view parent, std::string_view key) {
  std::string path(parent);
  if (!path.empty()) path += '.';
  path += escape_control(key);
  return path;
}

std::string element_path(std::string_view parent, std::size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

ObjectReader::ObjectReader(const Json& value, std::string path)
    : value_(value), path_(std::move(path)) {
  if (!value_.is_object()) wrong_type(value_, path_, "an object");
}

bool ObjectReader::has(std::string_view key) const { return value_.contains(key); }

const Json* ObjectReader::get(std::string_view key) {
  const auto it = value_.find(key);
  if (it == value_.end()) return nullptr;
  claimed_.emplace_back(key);
  return &*it;
}

const Json& ObjectReader::require(std::string_view key) {
  const Json* value = get(key);
  if (value == nullptr) throw SpecError(path_of(key), "is required");
  return *value;
}

void ObjectReader::forbid(std::string_view key, const std::string& message) const {
  if (has(key)) throw SpecError(path_of(key), message);
}

bool ObjectReader::read_number(std::string_view key, double& out) {
  const Json* value = get(key);
  if (value != nullptr) out = codec::read_number(*value, path_of(key));
  return value != nullptr;
}

bool ObjectReader::read_integer(std::string_view key, int& out) {
  const Json* value = get(key);
  if (value != nullptr) out = codec::read_integer(*value, path_of(key));
  return value != nullptr;
}

bool ObjectReader::read_string(std::string_view key, std::string& out) {
  const Json* value = get(key);
  if (value != nullptr) out = codec::read_string(*value, path_of(key));
  return value != nullptr;
}

bool ObjectReader::read_bool(std::string_view key, bool& out) {
  const Json* value = get(key);
  if (value == nullptr) return false;
  if (!value->is_boolean()) throw core::SpecError(path_of(key), "must be true or false");
  out = value->get<bool>();
  return true;
}

bool ObjectReader::read_vec3(std::string_view key, core::Vec3& out) {
  const Json* value = get(key);
  if (value != nullptr) out = codec::read_vec3(*value, path_of(key));
  return value != nullptr;
}

bool ObjectReader::read_vector(std::string_view key, core::VecX& out) {
  const Json* value = get(key);
  if (value != nullptr) out = codec::read_vector(*value, path_of(key));
  return value != nullptr;
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : value_.items()) {
    if (std::find(claimed_.begin(), claimed_.end(), key) == claimed_.end()) {
      throw SpecError(path_of(key), "unknown field");
    }
  }
}

double read_number(const Json& value, const std::string& path) {
  if (value.is_string()) {
    const std::string text = lowercase(value.get<std::string>());
    for (const char* special :
         {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"}) {
      if (text == special) {
        throw SpecError(path, "must be a finite number (JSON has no NaN or Infinity), not \"" +
                                  value.get<std::string>() + "\"");
      }
    }
  }
  if (!value.is_number()) wrong_type(value, path, "a number");
  const double number = value.get<double>();
  // The parser refuses overflowing literals; this catches values built in code.
  if (!std::isfinite(number)) throw SpecError(path, "must be a finite number");
  return number;
}

int read_integer(const Json& value, const std::string& path) {
  if (value.is_number_float()) refuse_float_as_integer(value, path);
  if (!value.is_number_integer()) wrong_type(value, path, "an integer");
  const bool fits = value.is_number_unsigned()
                        ? value.get<std::uint64_t>() <= std::numeric_limits<int>::max()
                        : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              value.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) throw SpecError(path, "is out of the integer range");
  return value.get<int>();
}

std::string read_string(const Json& value, const std::string& path) {
  if (!value.is_string()) wrong_type(value, path, "a string");
  return value.get<std::string>();
}

const Json& read_array(const Json& value, const std::string& path) {
  if (!value.is_array()) wrong_type(value, path, "an array");
  return value;
}

core::VecX read_vector(const Json& value, const std::string& path,
                       std::optional<std::size_t> size) {
  const Json& array = read_array(value, path);
  if (size && array.size() != *size) {
    throw SpecError(
        path, "expected " + std::to_string(*size) + " values, got " + std::to_string(array.size()));
  }
  core::VecX result(static_cast<Eigen::Index>(array.size()));
  for (std::size_t i = 0; i < array.size(); ++i) {
    result(static_cast<Eigen::Index>(i)) = read_number(array[i], element_path(path, i));
  }
  return result;
}

core::Vec3 read_vec3(const Json& value, const std::string& path) {
  return read_vector(value, path, 3);
}

}  // namespace floatarm::server::codec
