// The strict reader every decoder uses: claimed members, unknown members,
// types and non-finite values, each named by path.

#include "floatarm/server/codec/json_reader.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace floatarm::server::codec {
namespace {

using core::SpecError;

template <class F>
SpecError error_of(F&& f) {
  try {
    f();
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "no SpecError";
  return SpecError("", "");
}

TEST(JsonReader, ControlCharactersAreEscapedInPathsAndNeverCut) {
  EXPECT_EQ(escape_control(std::string("a\0b", 3)), "a\\u0000b");
  EXPECT_EQ(escape_control("\x01\n\x7f\x1f"), "\\u0001\\u000a\\u007f\\u001f");
  EXPECT_EQ(escape_control("masse_\xc3\xa9"), "masse_\xc3\xa9");  // UTF-8 stays as written
  EXPECT_EQ(member_path("a", std::string("k\0x", 3)), "a.k\\u0000x");
  const Json object = Json::parse("{\"ok\": 1, \"bad\\u0000key\": 2}");
  const SpecError e = error_of([&] {
    ObjectReader reader(object, "");
    reader.get("ok");
    reader.finish();
  });
  EXPECT_STREQ(e.what(), "bad\\u0000key: unknown field");
}

TEST(JsonReader, PathsJoin) {
  EXPECT_EQ(member_path("", "mass_kg"), "mass_kg");
  EXPECT_EQ(member_path("links[0]", "body"), "links[0].body");
  EXPECT_EQ(element_path("links", 3), "links[3]");
  EXPECT_EQ(element_path("a.b", 0), "a.b[0]");
}

TEST(JsonReader, PrefixPutsThePathInFront) {
  const SpecError e = error_of([] {
    with_prefix("model", [] { throw SpecError("links[1].body.mass_kg", "must be > 0"); });
  });
  EXPECT_EQ(e.field(), "model.links[1].body.mass_kg");
  EXPECT_EQ(e.message(), "must be > 0");
  EXPECT_EQ(error_of([] { with_prefix("states", [] { throw SpecError("[2]", "x"); }); }).field(),
            "states[2]");
}

TEST(JsonReader, UnclaimedMemberIsUnknown) {
  const Json value = {{"length_m", 1.0}, {"lenght_m", 2.0}};
  ObjectReader in(value, "links[0]");
  double length = 0.0;
  EXPECT_TRUE(in.read_number("length_m", length));
  EXPECT_EQ(length, 1.0);
  const SpecError e = error_of([&] { in.finish(); });
  EXPECT_EQ(e.field(), "links[0].lenght_m");
  EXPECT_EQ(e.message(), "unknown field");
}

TEST(JsonReader, AbsentMemberLeavesTheDefault) {
  const Json empty = Json::object();
  ObjectReader in(empty, "");
  double mass = 7.0;
  EXPECT_FALSE(in.read_number("mass_kg", mass));
  EXPECT_EQ(mass, 7.0);
  EXPECT_NO_THROW(in.finish());
  EXPECT_EQ(error_of([&] { in.require("model"); }).field(), "model");
}

TEST(JsonReader, NotAnObject) {
  const Json array = Json::array();
  const SpecError e = error_of([&] { ObjectReader(array, "base.body"); });
  EXPECT_EQ(e.field(), "base.body");
  EXPECT_EQ(e.message(), "must be an object, not an array");
}

TEST(JsonReader, NumbersMustBeFiniteNumbers) {
  EXPECT_EQ(read_number(Json(2), "x"), 2.0);
  EXPECT_EQ(read_number(Json(-0.5), "x"), -0.5);
  EXPECT_EQ(error_of([] { read_number(Json("heavy"), "mass_kg"); }).message(),
            "must be a number, not a string");
  EXPECT_EQ(error_of([] { read_number(Json(true), "x"); }).message(),
            "must be a number, not a boolean");
  EXPECT_EQ(error_of([] { read_number(Json(nullptr), "x"); }).message(),
            "must be a number, not null");
  for (const char* special : {"NaN", "nan", "Infinity", "-Infinity", "inf", "-inf"}) {
    const SpecError e = error_of([&] { read_number(Json(special), "length_m"); });
    EXPECT_EQ(e.field(), "length_m");
    EXPECT_NE(e.message().find("JSON has no NaN or Infinity"), std::string::npos) << e.message();
  }
  // Values built in code (the parser already refuses overflowing literals).
  EXPECT_EQ(
      error_of([] { read_number(Json(std::numeric_limits<double>::infinity()), "x"); }).field(),
      "x");
}

TEST(JsonReader, Integers) {
  EXPECT_EQ(read_integer(Json(3), "n"), 3);
  EXPECT_EQ(read_integer(Json(-3), "n"), -3);
  EXPECT_NE(error_of([] { read_integer(Json(1.5), "n"); }).message().find("integer"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_integer(Json(2.0), "n"); }).message().find("integer"),
            std::string::npos);
  EXPECT_EQ(error_of([] { read_integer(Json(1LL << 40), "n"); }).message(),
            "is out of the integer range");
  EXPECT_EQ(error_of([] { read_integer(Json("2"), "n"); }).message(),
            "must be an integer, not a string");
  EXPECT_EQ(error_of([] { read_integer(Json(1.5), "n"); }).message(), "must be an integer, not 1.5");
  EXPECT_EQ(error_of([] { read_integer(Json(1e300), "n"); }).message(),
            "must be an integer, not 1e+300");
  EXPECT_EQ(error_of([] { read_integer(Json(1e3), "n"); }).message(),
            "must be an integer written without a decimal point or exponent (1000)");
}

TEST(JsonReader, VectorsCheckSizeAndElements) {
  EXPECT_EQ(read_vec3(Json::array({1, 2, 3}), "com_m"), core::Vec3(1, 2, 3));
  const SpecError size = error_of([] { read_vec3(Json::array({1, 2}), "com_m"); });
  EXPECT_EQ(size.field(), "com_m");
  EXPECT_EQ(size.message(), "expected 3 values, got 2");
  const SpecError element = error_of([] { read_vec3(Json::array({1, "NaN", 3}), "com_m"); });
  EXPECT_EQ(element.field(), "com_m[1]");
  EXPECT_EQ(error_of([] { read_vector(Json(1.0), "q"); }).message(),
            "must be an array, not a number");
  EXPECT_EQ(read_vector(Json::array(), "q").size(), 0);
}

enum class Colour { Red, Green };

TEST(JsonReader, EnumsListTheChoices) {
  const auto read = [](const Json& v) {
    return read_enum<Colour>(v, "colour", {{"red", Colour::Red}, {"green", Colour::Green}});
  };
  EXPECT_EQ(read(Json("green")), Colour::Green);
  const SpecError e = error_of([&] { read(Json("blue")); });
  EXPECT_EQ(e.field(), "colour");
  EXPECT_EQ(e.message(), "must be one of \"red\", \"green\" (got \"blue\")");
  EXPECT_EQ(error_of([&] { read(Json(1)); }).message(), "must be a string, not a number");
}

}  // namespace
}  // namespace floatarm::server::codec
