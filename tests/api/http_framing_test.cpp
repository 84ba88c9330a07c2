// Issue 12, items 6 and 7: how the server reads requests off a connection.
// Pipelined requests (several in one write) are each answered, in order;
// message framing follows RFC 9112 §6.3: conflicting or combined
// Content-Length and Transfer-Encoding headers are a 400 and the connection
// is closed (its remaining bytes cannot be trusted), a chunked body is read,
// a POST with neither is a 411 at once (not a wait for bytes that never
// come), an overlong request line is a 414 and an overlong head a 431. No
// case is ever a 5xx, every refusal is the API's error document, and the
// server answers afterwards.

#include "raw_api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class HttpFraming : public RawApiTest {
 protected:
  // Sends `bytes` on a fresh connection and reads one response.
  RawRead send_one(const std::string& bytes, std::chrono::milliseconds timeout = 5000ms) {
    RawConnection connection;
    std::string error;
    RawRead read;
    if (!connection.connect(port(), 5000ms, &error)) {
      read.error = error;
      return read;
    }
    connection.send(bytes);
    read = connection.read_response(timeout);
    last_closed_ = read.response && connection.closed_within(1000ms);
    return read;
  }
  bool last_closed_ = false;  // whether the server closed after send_one's response
};

TEST_F(HttpFraming, TwoPipelinedGetsGetTwoResponsesInOrder) {
  start_server();
  RawConnection connection;
  ASSERT_TRUE(connection.connect(port()));
  // One write: both requests reach the server in one segment.
  ASSERT_TRUE(connection.send(
      "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"
      "GET /api/v1/openapi.json HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  const RawRead first = connection.read_response(5000ms);
  ASSERT_TRUE(first.response) << "first response: " << first.describe();
  EXPECT_EQ(first.response->status, 200) << first.describe();
  const Reply health = first.response->reply();
  ASSERT_TRUE(health.is_json()) << health.body;
  EXPECT_EQ(health.json().value("status", ""), "ok") << "the first response is health's: " << health.body;

  const RawRead second = connection.read_response(5000ms);
  ASSERT_TRUE(second.response) << "second response: " << second.describe();
  EXPECT_EQ(second.response->status, 200) << second.describe();
  const Reply openapi = second.response->reply();
  ASSERT_TRUE(openapi.is_json()) << openapi.body.substr(0, 300);
  EXPECT_TRUE(openapi.json().contains("openapi")) << "the second response is the OpenAPI document";
  // The second asked to close.
  EXPECT_TRUE(connection.closed_within(1000ms)) << "the server kept the connection after Connection: close";
  expect_still_healthy("two pipelined GETs");
}

TEST_F(HttpFraming, PipelinedPostWithABodyBetweenTwoGets) {
  start_server();
  const std::string job = kQuickScenario;
  RawConnection connection;
  ASSERT_TRUE(connection.connect(port()));
  ASSERT_TRUE(connection.send(
      "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"
      "POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
      std::to_string(job.size()) + "\r\n\r\n" + job +
      "GET /api/v1/openapi.json HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  const RawRead first = connection.read_response(5000ms);
  ASSERT_TRUE(first.response) << "first response: " << first.describe();
  EXPECT_EQ(first.response->status, 200) << first.describe();
  EXPECT_EQ(first.response->reply().json().value("status", ""), "ok") << first.describe();

  const RawRead second = connection.read_response(5000ms);
  ASSERT_TRUE(second.response) << "second response (the POST's): " << second.describe();
  ASSERT_EQ(second.response->status, 202) << second.describe();
  const Json accepted = second.response->reply().json();
  EXPECT_TRUE(accepted.contains("id") && accepted["id"].is_number_integer()) << accepted.dump();

  const RawRead third = connection.read_response(5000ms);
  ASSERT_TRUE(third.response) << "third response: " << third.describe();
  EXPECT_EQ(third.response->status, 200) << third.describe();
  EXPECT_TRUE(third.response->reply().json().contains("openapi"));
  EXPECT_TRUE(connection.closed_within(1000ms));
  EXPECT_EQ(job_count(), 1) << "exactly the pipelined job was submitted";
}

// A job body both Content-Lengths would frame as valid JSON: whichever a
// server picked, only refusing the request is right.
TEST_F(HttpFraming, TwoDifferentContentLengthsAre400AndClose) {
  start_server();
  const std::string body = "{}" + std::string(10, ' ');  // "{}" under 2, "{}" + spaces under 12
  const RawRead read = send_one(request_head("POST", "/api/v1/jobs",
                                             {host_line(), "Content-Type: application/json",
                                              "Content-Length: 2", "Content-Length: 12"}) +
                                body);
  EXPECT_TRUE(is_raw_error(read, 400, std::nullopt)) << "two Content-Length headers";
  EXPECT_TRUE(last_closed_) << "the connection must close: its framing is unknown";
  EXPECT_EQ(job_count(), 0) << "nothing may be submitted";
  expect_still_healthy("two Content-Lengths");
}

TEST_F(HttpFraming, ContentLengthListIs400AndClose) {
  start_server();
  const std::string body = "{}   " + std::string(1, ' ');  // valid JSON under 5 or 6
  const RawRead read = send_one(request_head("POST", "/api/v1/jobs",
                                             {host_line(), "Content-Type: application/json",
                                              "Content-Length: 5, 6"}) +
                                body);
  EXPECT_TRUE(is_raw_error(read, 400, std::nullopt)) << "Content-Length: 5, 6";
  EXPECT_TRUE(last_closed_);
  EXPECT_EQ(job_count(), 0);
  expect_still_healthy("Content-Length: 5, 6");
}

TEST_F(HttpFraming, ContentLengthWithTransferEncodingIs400AndClose) {
  start_server();
  // Chunked, the body is "{}", a valid job. Which framing a proxy in front
  // used is unknown (request smuggling): only a 400 and a close are right.
  const std::string chunked = "2\r\n{}\r\n0\r\n\r\n";
  const RawRead read = send_one(request_head("POST", "/api/v1/jobs",
                                             {host_line(), "Content-Type: application/json",
                                              "Content-Length: " + std::to_string(chunked.size()),
                                              "Transfer-Encoding: chunked"}) +
                                chunked);
  EXPECT_TRUE(is_raw_error(read, 400, std::nullopt)) << "Content-Length with Transfer-Encoding";
  EXPECT_TRUE(last_closed_);
  EXPECT_EQ(job_count(), 0);
  expect_still_healthy("Content-Length with Transfer-Encoding");
}

TEST_F(HttpFraming, ChunkedBodyIsAccepted) {
  start_server();
  const std::string job = kQuickScenario;
  const std::size_t half = job.size() / 2;
  auto chunk = [](const std::string& data) {
    char size[32];
    std::snprintf(size, sizeof size, "%zx", data.size());
    return std::string(size) + "\r\n" + data + "\r\n";
  };
  RawConnection connection;
  ASSERT_TRUE(connection.connect(port()));
  ASSERT_TRUE(connection.send(request_head("POST", "/api/v1/jobs",
                                           {host_line(), "Content-Type: application/json",
                                            "Transfer-Encoding: chunked"}) +
                              chunk(job.substr(0, half))));
  ASSERT_TRUE(connection.send(chunk(job.substr(half)) + "0\r\n\r\n"));
  const RawRead read = connection.read_response(5000ms);
  ASSERT_TRUE(read.response) << read.describe();
  EXPECT_EQ(read.response->status, 202) << read.describe();
  // The connection stays usable after a chunked body.
  ASSERT_TRUE(connection.send(get_request("/api/v1/jobs")));
  const RawRead list = connection.read_response(5000ms);
  ASSERT_TRUE(list.response) << "a request after the chunked one: " << list.describe();
  EXPECT_EQ(list.response->status, 200);
  EXPECT_EQ(list.response->reply().json().value("total", -1), 1) << list.response->body;
}

TEST_F(HttpFraming, PostWithoutLengthIs411AtOnce) {
  start_server();
  const auto start = Clock::now();
  const RawRead read = send_one(
      request_head("POST", "/api/v1/jobs", {host_line(), "Content-Type: application/json"}), 3000ms);
  const double seconds = seconds_since(start);
  EXPECT_TRUE(is_raw_error(read, 411, std::nullopt)) << "a POST with neither Content-Length nor "
                                                        "Transfer-Encoding";
  EXPECT_LT(seconds, 1.0) << "the 411 must not wait for a body";
  EXPECT_EQ(job_count(), 0);
  expect_still_healthy("a POST without a length");
}

TEST_F(HttpFraming, RequestLineOver8KiBIs414) {
  start_server();
  const std::string target = "/api/v1/" + std::string(9000, 'a');
  const RawRead read = send_one(get_request(target));
  EXPECT_TRUE(is_raw_error(read, 414, std::nullopt)) << "a 9 kB request target";
  expect_still_healthy("a 9 kB request line");
}

TEST_F(HttpFraming, HeadOver16KiBIs431) {
  start_server();
  // 200 headers of about 100 bytes: every line is short, the head is 20 kB.
  std::vector<std::string> lines = {host_line()};
  for (int i = 0; i < 200; ++i) lines.push_back("X-Filler-" + std::to_string(i) + ": " + std::string(88, 'f'));
  const RawRead read = send_one(request_head("GET", "/api/v1/health", lines));
  EXPECT_TRUE(is_raw_error(read, 431, std::nullopt)) << "a 20 kB head of 200 headers";
  expect_still_healthy("a 20 kB head");

  // Under the limits (about 12 kB in 50 headers) a head is served.
  std::vector<std::string> fewer = {host_line()};
  for (int i = 0; i < 49; ++i) fewer.push_back("X-Filler-" + std::to_string(i) + ": " + std::string(230, 'f'));
  const RawRead fits = send_one(request_head("GET", "/api/v1/health", fewer));
  ASSERT_TRUE(fits.response) << fits.describe();
  EXPECT_EQ(fits.response->status, 200) << "a 12 kB head of 50 headers: " << fits.describe();

  // docs/api.md: more than 100 headers is a 431 too, however short.
  std::vector<std::string> many = {host_line()};
  for (int i = 0; i < 120; ++i) many.push_back("X-" + std::to_string(i) + ": 1");
  EXPECT_TRUE(is_raw_error(send_one(request_head("GET", "/api/v1/health", many)), 431, std::nullopt))
      << "121 short headers";
  expect_still_healthy("121 headers");
}

}  // namespace
}  // namespace floatarm::apitest
