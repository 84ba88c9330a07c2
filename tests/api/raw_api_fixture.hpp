#pragma once
// The API fixture with raw-socket requests (raw_http.hpp): the Host header a
// browser on this machine would send, the checks that a reply is the API's
// error document and that the server closed the connection after it, and
// that the server still answers afterwards.

#include "api_fixture.hpp"
#include "raw_http.hpp"

namespace floatarm::apitest {

class RawApiTest : public ApiTest {
 protected:
  int port() { return server().port(); }
  // "Host: 127.0.0.1:PORT", as a browser or curl on this machine sends it.
  std::string host_line() { return "Host: 127.0.0.1:" + std::to_string(port()); }

  // The whole POST request, with a Content-Length.
  std::string post_request(const std::string& path, const std::string& body,
                           std::vector<std::string> extra = {}) {
    std::vector<std::string> lines = {host_line(), "Content-Type: application/json",
                                      "Content-Length: " + std::to_string(body.size())};
    lines.insert(lines.end(), extra.begin(), extra.end());
    return request_head("POST", path, lines) + body;
  }
  std::string get_request(const std::string& path, std::vector<std::string> extra = {}) {
    std::vector<std::string> lines = {host_line()};
    lines.insert(lines.end(), extra.begin(), extra.end());
    return request_head("GET", path, lines);
  }

  // GET /health answers 200 on a fresh connection: the server is still up.
  void expect_still_healthy(const std::string& after) {
    Api probe = api();
    const Reply health = probe.get("/api/v1/health");
    EXPECT_EQ(health.status, 200) << "after " << after << ": " << health.describe()
                                  << "; server stderr: " << server().stderr_text();
  }

  // The number of jobs the server holds (nothing submitted behind a refusal).
  long long job_count() {
    Api probe = api();
    const Reply r = probe.get("/api/v1/jobs?limit=1");
    if (r.status != 200 || !r.is_json()) return -1;
    return r.json().value("total", -1LL);
  }
};

// The read produced a response that is the API's error document with this
// status (and field, when given).
inline ::testing::AssertionResult is_raw_error(const RawRead& read, int status,
                                               const std::optional<std::string>& field) {
  if (!read.response) {
    return ::testing::AssertionFailure() << "expected status " << status << ", got "
                                         << read.describe();
  }
  return is_error(read.response->reply(), status, field);
}

inline std::string error_message(const RawRead& read) {
  if (!read.response || !read.response->reply().is_json()) return {};
  const Json body = read.response->reply().json();
  return body.contains("error") && body["error"].is_string() ? body["error"].get<std::string>()
                                                             : std::string();
}

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace floatarm::apitest
