// Parsing JSON text: malformed text and overflowing numbers are reported with
// their position, duplicate members with their path.

#include "floatarm/server/codec/json_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::server::codec {
namespace {

ParseError parse_error_of(std::string_view text) {
  try {
    parse_json(text);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for: " << text;
  return ParseError(0, 0, 0, "");
}

TEST(JsonText, ParsesObjectsInOrder) {
  const Json value = parse_json(R"({"z": 1, "a": [1.5, true, null, "s"], "m": {"k": -2}})");
  ASSERT_TRUE(value.is_object());
  EXPECT_EQ(value.begin().key(), "z");
  EXPECT_EQ(value["a"].size(), 4u);
  EXPECT_EQ(value["m"]["k"].get<int>(), -2);
}

TEST(JsonText, MalformedTextGivesBytePosition) {
  const ParseError e = parse_error_of(R"({"mass_kg": NaN})");
  EXPECT_EQ(e.byte(), 13u);  // the N
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.column(), 13u);
  EXPECT_NE(std::string(e.what()).find("malformed JSON at byte 13 (line 1, column 13)"),
            std::string::npos)
      << e.what();
}

TEST(JsonText, PositionCountsLines) {
  const ParseError e = parse_error_of("{\n  \"a\": 1,\n  \"b\": }");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.column(), 8u);
  EXPECT_EQ(e.byte(), 20u);
}

// JSON allows 1e999; a double does not hold it: the user's value, named by its
// path (issue 12, item 10), not a position in text that is valid JSON.
TEST(JsonText, OverflowingNumberNamesItsField) {
  try {
    parse_json(R"({"a": [1, 1e999], "b": 2})");
    FAIL() << "1e999 accepted";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "a[1]");
    EXPECT_EQ(e.message(), "must be a finite number (1e999 is beyond a double's range)");
  }
  try {
    parse_json(R"({"a": {"b\u0000": -1e400}})");
    FAIL() << "-1e400 accepted";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "a.b\\u0000");
  }
}

TEST(JsonText, DuplicateMemberWithAControlCharacterIsNamedWhole) {
  try {
    parse_json(R"({"k\u0000x": 1, "k\u0000x": 2})");
    FAIL() << "duplicate accepted";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "k\\u0000x");
    EXPECT_STREQ(e.what(), "k\\u0000x: duplicate field");
  }
}

TEST(JsonText, EmptyTruncatedAndTrailingTextAreMalformed) {
  EXPECT_EQ(parse_error_of("").byte(), 1u);
  parse_error_of(R"({"a": [1, 2)");
  parse_error_of(R"({"a": 1} x)");
  parse_error_of(R"({"a": 1,})");
  parse_error_of("{'a': 1}");
}

TEST(JsonText, DeepNestingIsRefusedWithItsPosition) {
  const std::string deep = "{\"a\": " + std::string(200000, '[') + std::string(200000, ']') + "}";
  const ParseError e = parse_error_of(deep);
  EXPECT_EQ(e.byte(), 6u + 128u);  // the 129th opening bracket
  EXPECT_NE(e.detail().find("nested deeper than 128"), std::string::npos);
  // Brackets inside strings do not count.
  EXPECT_NO_THROW(parse_json("{\"a\": \"" + std::string(1000, '[') + "\\\"\"}"));
}

TEST(JsonText, MessagesStayPrintable) {
  const ParseError e = parse_error_of("\xff\xfe");
  EXPECT_EQ(std::string(e.what()).find('\xff'), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find("\\xff"), std::string::npos) << e.detail();
}

TEST(JsonText, DuplicateMemberNamesItsPath) {
  try {
    parse_json(R"({"model": {"links": [{"length_m": 1}, {"length_m": 1, "length_m": 2}]}})");
    FAIL() << "duplicate accepted";
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "model.links[1].length_m");
    EXPECT_EQ(e.message(), "duplicate field");
  }
}

TEST(JsonText, FormatRoundTripsDoublesExactly) {
  const Json value = Json::array({0.1, 1.0 / 3.0, 6.02214076e23, -2.5e-300, 1e-6 * 100.0 / 3.0});
  const Json back = parse_json(format_json(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    EXPECT_EQ(back[i].get<double>(), value[i].get<double>());
  }
}

TEST(JsonText, FormatWritesNonFiniteAsNull) {
  const Json value = Json::array({std::numeric_limits<double>::quiet_NaN(), INFINITY});
  EXPECT_EQ(parse_json(format_json(value)), Json::array({nullptr, nullptr}));
}

}  // namespace
}  // namespace floatarm::server::codec
