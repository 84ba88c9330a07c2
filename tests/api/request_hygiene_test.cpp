// Issue 12, item 10, its HTTP parts: a path with an encoded NUL is a 400,
// never a file or a route that the part before the NUL names; the bearer
// scheme is case-insensitive (RFC 9110 §11.1: "bearer" and "BEARER" are
// "Bearer"), the token itself is not. (A gigabyte Content-Length is a 413
// at once: slow_clients_test.cpp.)

#include "raw_api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class RequestHygiene : public RawApiTest {};

TEST_F(RequestHygiene, EncodedNulInThePathIs400) {
  const fs::path root = dir_ / "site";
  fs::create_directories(root);
  std::ofstream(root / "index.html") << "<!doctype html><title>floatarm nul page</title>";
  start_server(ServerOptions::with({"--web-root", root.string()}));
  for (const char* target : {"/index.html%00.txt", "/index.html%00", "/%00", "/api/v1/health%00",
                             "/api/v1/jobs%00/1"}) {
    RawRead read;
    exchange(port(), get_request(target), 5000ms, &read);
    EXPECT_TRUE(is_raw_error(read, 400, std::nullopt)) << "GET " << target;
    if (read.response) {
      EXPECT_EQ(read.response->body.find("floatarm nul page"), std::string::npos) << target << " served the file";
    }
  }
  // Without the NUL both are still served.
  Api http = api();
  const Reply index = http.get("/index.html");
  EXPECT_EQ(index.status, 200) << index.describe();
  EXPECT_NE(index.body.find("floatarm nul page"), std::string::npos);
  expect_healthy(http);
}

TEST_F(RequestHygiene, BearerSchemeIsCaseInsensitive) {
  start_server(ServerOptions::with({"--token", "s3cret-token"}));
  Api http = api();
  int accepted = 0;
  for (const char* scheme : {"Bearer", "bearer", "BEARER", "bEaReR"}) {
    const Reply r = http.post_with_headers("/api/v1/jobs", kQuickScenario,
                                           {{"Authorization", std::string(scheme) + " s3cret-token"}});
    EXPECT_EQ(r.status, 202) << "Authorization: " << scheme << " <token>: " << r.describe();
    if (r.status == 202) ++accepted;
  }
  // The token is compared exactly.
  Api other = api();
  EXPECT_TRUE(is_error(other.post_with_headers("/api/v1/jobs", kQuickScenario,
                                               {{"Authorization", "bearer S3CRET-TOKEN"}}),
                       401, std::nullopt))
      << "the token's case matters";
  Api third = api();
  EXPECT_TRUE(is_error(third.post_with_headers("/api/v1/jobs", kQuickScenario,
                                               {{"Authorization", "Bearers3cret-token"}}),
                       401, std::nullopt))
      << "a scheme without its space";
  EXPECT_EQ(job_count(), accepted);
}

}  // namespace
}  // namespace floatarm::apitest
