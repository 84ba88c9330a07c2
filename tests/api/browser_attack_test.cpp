// Issue 12, item 8: what a web page in the user's browser can make the
// server do. DNS rebinding gives a foreign name the loopback address, so a
// request whose Host is not this machine (the loopback names, an IP literal,
// or an --allowed-host name) is refused with 403, reads too. A cross-site
// POST (a form or a text/plain fetch needs no CORS preflight) carries its
// Origin: one that is neither this server's own nor --cors-origin is refused
// with 403 before anything is submitted. All without a --token.

#include "raw_api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class BrowserAttacks : public RawApiTest {
 protected:
  RawRead get_with_host(const std::string& host, const std::string& path = "/api/v1/health") {
    RawRead read;
    exchange(port(), request_head("GET", path, {"Host: " + host}), 5000ms, &read);
    return read;
  }
  RawRead post_with(const std::string& path, const std::string& body,
                    const std::vector<std::string>& lines) {
    std::vector<std::string> all = lines;
    all.push_back("Content-Length: " + std::to_string(body.size()));
    RawRead read;
    exchange(port(), request_head("POST", path, all) + body, 5000ms, &read);
    return read;
  }
  std::string port_text() { return std::to_string(port()); }
};

TEST_F(BrowserAttacks, ForeignHostIs403OnReadsAndPosts) {
  start_server();
  for (const std::string& host : {std::string("evil.example.com"), "evil.example.com:" + port_text()}) {
    for (const char* path : {"/api/v1/health", "/api/v1/jobs", "/"}) {
      const RawRead read = get_with_host(host, path);
      EXPECT_TRUE(is_raw_error(read, 403, std::nullopt)) << "GET " << path << " with Host: " << host;
      if (!read.response || read.response->status != 403) continue;
      const std::string message = error_message(read);
      EXPECT_NE(message.find("evil.example.com"), std::string::npos) << "the 403 names the host: " << message;
      EXPECT_NE(message.find("--allowed-host"), std::string::npos) << "the 403 says how to allow it: " << message;
    }
    const RawRead post = post_with("/api/v1/jobs", kQuickScenario,
                                   {"Host: " + host, "Content-Type: application/json"});
    EXPECT_TRUE(is_raw_error(post, 403, std::nullopt)) << "POST /api/v1/jobs with Host: " << host;
  }
  EXPECT_EQ(job_count(), 0) << "a POST under a foreign Host submitted a job";
  expect_still_healthy("foreign Host headers");
}

TEST_F(BrowserAttacks, LoopbackNamesAndIpLiteralsAreAllowedHosts) {
  start_server();
  for (const std::string& host :
       {"127.0.0.1:" + port_text(), "localhost:" + port_text(), std::string("127.0.0.1"),
        std::string("localhost"), "10.1.2.3:" + port_text(), std::string("192.168.0.7"),
        "[::1]:" + port_text(), std::string("[::1]")}) {
    const RawRead read = get_with_host(host);
    ASSERT_TRUE(read.response) << "Host: " << host << ": " << read.describe();
    EXPECT_EQ(read.response->status, 200) << "Host: " << host << ": " << read.describe();
  }
  const RawRead post = post_with("/api/v1/jobs", kQuickScenario,
                                 {"Host: localhost:" + port_text(), "Content-Type: application/json"});
  ASSERT_TRUE(post.response) << post.describe();
  EXPECT_EQ(post.response->status, 202) << "POST with Host: localhost:PORT: " << post.describe();
}

TEST_F(BrowserAttacks, AllowedHostOptionAllowsThatName) {
  start_server(ServerOptions::with({"--allowed-host", "floatarm.lab"}));
  for (const std::string& host :
       {"floatarm.lab:" + port_text(), std::string("floatarm.lab"), "127.0.0.1:" + port_text()}) {
    const RawRead read = get_with_host(host);
    ASSERT_TRUE(read.response) << "Host: " << host << ": " << read.describe();
    EXPECT_EQ(read.response->status, 200) << "Host: " << host << ": " << read.describe();
  }
  // Only that name: not a name under it, not another one.
  for (const std::string& host : {"evil.floatarm.lab:" + port_text(), "evil.example.com:" + port_text()}) {
    EXPECT_TRUE(is_raw_error(get_with_host(host), 403, std::nullopt)) << "Host: " << host;
  }
}

// The brief's "--allowed-host NAME (repeatable)": each occurrence adds a name.
TEST_F(BrowserAttacks, AllowedHostTakesACommaSeparatedList) {
  start_server(ServerOptions::with({"--allowed-host", "floatarm.lab,arms.lab.example"}));
  for (const std::string& host : {"floatarm.lab:" + port_text(), "arms.lab.example:" + port_text()}) {
    const RawRead read = get_with_host(host);
    ASSERT_TRUE(read.response) << "Host: " << host << ": " << read.describe();
    EXPECT_EQ(read.response->status, 200) << "Host: " << host << ": " << read.describe();
  }
  EXPECT_TRUE(is_raw_error(get_with_host("evil.example.com:" + port_text()), 403, std::nullopt));
}

TEST_F(BrowserAttacks, CrossSitePostIs403AndSubmitsNothing) {
  start_server();
  // A page on evil.example.com posting to the server through the user's
  // browser: Host is the server's own, Origin the page's.
  const std::vector<std::string> cases[] = {
      {host_line(), "Origin: http://evil.example.com", "Content-Type: text/plain"},
      {host_line(), "Origin: http://evil.example.com", "Content-Type: application/json"},
      {host_line(), "Origin: http://127.0.0.1:" + std::to_string(port() + 1), "Content-Type: text/plain"},
      {host_line(), "Origin: null", "Content-Type: text/plain"},
  };
  for (const auto& lines : cases) {
    const RawRead read = post_with("/api/v1/jobs", kQuickScenario, lines);
    EXPECT_TRUE(is_raw_error(read, 403, std::nullopt)) << "POST /api/v1/jobs with " << lines[1];
  }
  Json sweep;
  sweep["axes"]["mass_ratios"] = {3};
  EXPECT_TRUE(is_raw_error(post_with("/api/v1/sweeps", sweep.dump(), cases[0]), 403, std::nullopt))
      << "a cross-site sweep";
  EXPECT_EQ(job_count(), 0) << "a cross-site POST submitted a job";
  Api http = api();
  EXPECT_EQ(http.get("/api/v1/sweeps").json().value("total", -1), 0) << "a cross-site POST submitted a sweep";
  expect_still_healthy("cross-site POSTs");
}

TEST_F(BrowserAttacks, SameOriginPostIsAccepted) {
  start_server();
  // The dashboard served by this server posts with its own origin.
  const RawRead own = post_with("/api/v1/jobs", kQuickScenario,
                                {host_line(), "Origin: http://127.0.0.1:" + port_text(),
                                 "Content-Type: application/json"});
  ASSERT_TRUE(own.response) << own.describe();
  EXPECT_EQ(own.response->status, 202) << "Origin http://127.0.0.1:PORT: " << own.describe();
  const RawRead local = post_with("/api/v1/jobs", kQuickScenario,
                                  {"Host: localhost:" + port_text(), "Origin: http://localhost:" + port_text(),
                                   "Content-Type: application/json"});
  ASSERT_TRUE(local.response) << local.describe();
  EXPECT_EQ(local.response->status, 202) << "Origin http://localhost:PORT: " << local.describe();
  EXPECT_EQ(job_count(), 2);
}

TEST_F(BrowserAttacks, ConfiguredCorsOriginMayPost) {
  start_server(ServerOptions::with({"--cors-origin", "http://app.example"}));
  const RawRead read = post_with("/api/v1/jobs", kQuickScenario,
                                 {host_line(), "Origin: http://app.example", "Content-Type: application/json"});
  ASSERT_TRUE(read.response) << read.describe();
  EXPECT_EQ(read.response->status, 202) << "Origin = --cors-origin: " << read.describe();
  EXPECT_EQ(read.response->header("Access-Control-Allow-Origin"), "http://app.example");
  // Any other origin still may not.
  EXPECT_TRUE(is_raw_error(post_with("/api/v1/jobs", kQuickScenario,
                                     {host_line(), "Origin: http://evil.example.com", "Content-Type: text/plain"}),
                           403, std::nullopt))
      << "another origin with --cors-origin set";
  EXPECT_EQ(job_count(), 1);
}

}  // namespace
}  // namespace floatarm::apitest
