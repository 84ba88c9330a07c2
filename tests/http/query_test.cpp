// Query strings read strictly from the raw target (issue 12, item 9).

#include "floatarm/server/http/query.hpp"

#include <gtest/gtest.h>

#include "floatarm/server/service/service_error.hpp"

namespace floatarm::server::http {
namespace {

using service::ServiceError;

httplib::Request request_for(const std::string& target) {
  httplib::Request request;
  request.target = target;
  return request;
}

std::string field_of_error(const std::function<void()>& call) {
  try {
    call();
  } catch (const ServiceError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(Query, AValueKeepsEveryByteAfterTheFirstEquals) {
  EXPECT_EQ(parse_query("/x?mass_ratio=abc=3").at("mass_ratio"), "abc=3");
  EXPECT_EQ(field_of_error([] { query_number(request_for("/x?mass_ratio=abc=3"), "mass_ratio"); }), "mass_ratio");
  EXPECT_EQ(field_of_error([] { query_page(request_for("/x?limit=abc=2")); }), "limit");
}

TEST(Query, ValuesArePercentDecoded) {
  EXPECT_EQ(parse_query("/x?a=1%2E5&b=x+y").at("a"), "1.5");
  EXPECT_EQ(parse_query("/x?a=1%2E5&b=x+y").at("b"), "x y");
  EXPECT_EQ(*query_number(request_for("/x?mass_ratio=1%2E5"), "mass_ratio"), 1.5);
}

TEST(Query, ABadEscapeOrARepeatedNameIsRefused) {
  EXPECT_EQ(field_of_error([] { parse_query("/x?limit=%zz"); }), "limit");
  EXPECT_EQ(field_of_error([] { parse_query("/x?limit=%4"); }), "limit");
  EXPECT_EQ(field_of_error([] { parse_query("/x?limit=1&limit=2"); }), "limit");
}

TEST(Query, AParameterWithoutANameIsRefused) {
  // Found by tests/fuzz's query target: "=1&=2" was "given twice", naming "".
  EXPECT_EQ(field_of_error([] { parse_query("/x?=1"); }), "query");
  EXPECT_EQ(field_of_error([] { parse_query("/x?=1&=2"); }), "query");
  EXPECT_EQ(field_of_error([] { parse_query("/x?=%zz"); }), "query");
}

TEST(Query, AnUnknownNameIsRefusedByName) {
  EXPECT_EQ(field_of_error([] { check_query_names(request_for("/jobs?limt=5"), {"state", "limit", "offset"}); }),
            "limt");
  EXPECT_EQ(field_of_error([] { check_query_names(request_for("/jobs?limit=5"), {"state", "limit", "offset"}); }),
            "(no error)");
  EXPECT_EQ(field_of_error([] { check_query_names(request_for("/health?x"), {}); }), "x");
}

TEST(Query, AControlByteInANameIsShownEscaped) {
  try {
    check_query_names(request_for("/jobs?a%00b=1"), {});
    FAIL() << "accepted";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.field(), "a\\x00b");
    EXPECT_NE(std::string(e.what()).find("a\\x00b"), std::string::npos);
  }
}

}  // namespace
}  // namespace floatarm::server::http
