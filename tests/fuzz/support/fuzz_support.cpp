#include "fuzz_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "floatarm/server/codec/json.hpp"

namespace floatarm::fuzz {
namespace {

using server::codec::Json;

constexpr double kRoundingTolerance = 1e-15;

struct Difference {
  std::string path;
  std::string what;
};

std::string quoted(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::optional<Difference> compare(const Json& a, const Json& b, const std::string& path,
                                  bool approximate,
                                  std::initializer_list<std::string_view> approximate_keys) {
  if (a.type() != b.type()) return Difference{path, quoted(a) + " vs " + quoted(b)};
  if (a.is_object()) {
    if (a.size() != b.size()) return Difference{path, "different member counts"};
    for (auto x = a.begin(), y = b.begin(); x != a.end(); ++x, ++y) {
      if (x.key() != y.key()) return Difference{path, "member \"" + x.key() + "\" vs \"" + y.key() + "\""};
      const bool inexact = approximate || std::find(approximate_keys.begin(), approximate_keys.end(),
                                                    x.key()) != approximate_keys.end();
      if (auto d = compare(*x, *y, path + "." + x.key(), inexact, approximate_keys)) return d;
    }
    return std::nullopt;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return Difference{path, "different lengths"};
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (auto d = compare(a[i], b[i], path + "[" + std::to_string(i) + "]", approximate,
                           approximate_keys)) {
        return d;
      }
    }
    return std::nullopt;
  }
  if (a.is_number_float() && approximate) {
    const double x = a.get<double>();
    const double y = b.get<double>();
    if (std::abs(x - y) <= kRoundingTolerance) return std::nullopt;
  }
  if (a != b) return Difference{path, quoted(a) + " vs " + quoted(b)};
  return std::nullopt;
}

}  // namespace

void finding(std::string_view what, std::string_view detail) {
  std::fprintf(stderr, "finding: %.*s: %.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(detail.size()), detail.data());
  std::abort();
}

void require_same_document(std::string_view first, std::string_view second,
                           std::initializer_list<std::string_view> approximate) {
  if (first == second) return;
  const Json a = must_succeed("the first encoding is not JSON", [&] { return Json::parse(first); });
  const Json b = must_succeed("the second encoding is not JSON", [&] { return Json::parse(second); });
  if (const auto d = compare(a, b, "", false, approximate)) {
    finding("decode(encode(s)) != s",
            "at " + (d->path.empty() ? std::string("the root") : d->path) + ": " + d->what +
                "\nfirst encoding:  " + std::string(first) + "\nsecond encoding: " +
                std::string(second));
  }
}

}  // namespace floatarm::fuzz
