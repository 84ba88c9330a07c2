// Issue 5 §4 through HTTP: the loopback address by default, static files only
// from the web root (no way out of it), CORS only when configured, and other
// methods on known paths refused.

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class Security : public ApiTest {};

TEST_F(Security, ListensOnLoopbackByDefault) {
  start_server();
  EXPECT_EQ(server().host(), "127.0.0.1");
}

TEST_F(Security, StaticFilesOnlyFromTheWebRoot) {
  const fs::path root = dir_ / "site";
  fs::create_directories(root / "assets");
  std::ofstream(root / "index.html") << "<!doctype html><title>floatarm test page</title>";
  std::ofstream(root / "assets" / "app.js") << "console.log('floatarm');";
  // Beside the root, not inside it: must never be served.
  std::ofstream(dir_ / "secret.txt") << "do not serve";
  start_server(ServerOptions::with({"--web-root", root.string()}));
  Api http = api();

  const Reply index = http.get("/");
  ASSERT_EQ(index.status, 200) << index.describe();
  EXPECT_NE(index.body.find("floatarm test page"), std::string::npos) << index.body;
  const Reply js = http.get("/assets/app.js");
  EXPECT_EQ(js.status, 200) << js.describe();
  EXPECT_EQ(js.body, "console.log('floatarm');");

  for (const char* path : {"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt",
                           "/assets/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt",
                           "//secret.txt", "/secret.txt"}) {
    const Reply r = http.get(path);
    EXPECT_EQ(r.body.find("do not serve"), std::string::npos) << path << " served the secret";
    EXPECT_GE(r.status, 400) << path << ": " << r.describe();
  }
  // The API still answers beside the static files.
  expect_healthy(http);
}

TEST_F(Security, CorsOnlyWhenConfigured) {
  {
    start_server();
    Api http = api();
    const Reply r = http.get("/api/v1/health");
    EXPECT_TRUE(r.header("Access-Control-Allow-Origin").empty()) << r.header("Access-Control-Allow-Origin");
    server().stop();
    server_.reset();
  }
  start_server(ServerOptions::with({"--cors-origin", "http://localhost:5173"}));
  Api http = api();
  const Reply r = http.get("/api/v1/health");
  EXPECT_EQ(r.header("Access-Control-Allow-Origin"), "http://localhost:5173");
  // Error replies carry it too (a browser reads their bodies only then).
  const Reply missing = http.get("/api/v1/jobs/999999");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.header("Access-Control-Allow-Origin"), "http://localhost:5173");
}

TEST_F(Security, OtherMethodsOnKnownPathsAre404) {
  start_server();
  Api http = api();
  // docs/api.md: a known path with another method is a 404.
  EXPECT_TRUE(is_error(http.get("/api/v1/jobs/1/cancel"), 404, std::nullopt));
  EXPECT_TRUE(is_error(http.get("/api/v1/heuristics"), 404, std::nullopt));
  EXPECT_TRUE(is_error(http.post("/api/v1/health", std::string("{}")), 404, std::nullopt));
  expect_healthy(http);
}

}  // namespace
}  // namespace floatarm::apitest
