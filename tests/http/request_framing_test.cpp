// Request framing (RFC 9112 §2-§7): where a request ends, and which heads are
// refused because two parsers could frame them two ways.

#include "floatarm/server/http/request_framing.hpp"

#include <gtest/gtest.h>

#include <string>

namespace floatarm::server::http {
namespace {

using Status = Framing::Status;

Framing frame(const std::string& bytes, std::size_t max_body = 1000) {
  FramingLimits limits;
  limits.max_body_bytes = max_body;
  return frame_request(bytes, limits);
}

TEST(RequestFraming, AGetWithoutBodyEndsAtTheEmptyLine) {
  const std::string request = "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n";
  const Framing framing = frame(request + "GET /next HTTP/1.1\r\n");
  ASSERT_EQ(framing.status, Status::Complete);
  EXPECT_EQ(framing.request_bytes, request.size());
}

TEST(RequestFraming, EveryPrefixOfAWholeRequestIsIncomplete) {
  const std::string request = "POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello";
  for (std::size_t n = 0; n < request.size(); ++n) {
    EXPECT_EQ(frame(request.substr(0, n)).status, Status::Incomplete) << n;
  }
  const Framing framing = frame(request);
  ASSERT_EQ(framing.status, Status::Complete);
  EXPECT_EQ(framing.request_bytes, request.size());
}

TEST(RequestFraming, AKnownLengthIsReportedBeforeTheBodyArrives) {
  const std::string head = "POST /x HTTP/1.1\r\nHost: x\r\nContent-Length: 10\r\nExpect: 100-continue\r\n\r\n";
  const Framing framing = frame(head + "abc");
  ASSERT_EQ(framing.status, Status::Incomplete);
  EXPECT_EQ(framing.complete_at_bytes, head.size() + 10);
  EXPECT_TRUE(framing.expects_continue);
}

TEST(RequestFraming, PipelinedRequestsAreFramedOneAtATime) {
  const std::string first = "POST /a HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n\r\n{}";
  const std::string second = "GET /b HTTP/1.1\r\nHost: x\r\n\r\n";
  const Framing framing = frame(first + second);
  ASSERT_EQ(framing.status, Status::Complete);
  EXPECT_EQ(framing.request_bytes, first.size());
  EXPECT_EQ(frame(second).request_bytes, second.size());
}

TEST(RequestFraming, AChunkedBodyEndsAfterItsLastChunk) {
  const std::string request =
      "POST /x HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n3\r\nabc\r\nA\r\n0123456789\r\n0\r\n\r\n";
  for (std::size_t n = 0; n < request.size(); ++n) {
    EXPECT_EQ(frame(request.substr(0, n)).status, Status::Incomplete) << n;
  }
  const Framing framing = frame(request + "GET");
  ASSERT_EQ(framing.status, Status::Complete);
  EXPECT_EQ(framing.request_bytes, request.size());
}

struct RefusedHead {
  const char* name;
  std::string bytes;
  int status;
};

class RequestFramingRefuses : public ::testing::TestWithParam<RefusedHead> {};

TEST_P(RequestFramingRefuses, WithItsStatus) {
  const Framing framing = frame(GetParam().bytes);
  ASSERT_EQ(framing.status, Status::Refused) << GetParam().name;
  EXPECT_EQ(framing.refusal_status, GetParam().status) << framing.refusal;
  EXPECT_FALSE(framing.refusal.empty());
}

const std::string kPost = "POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\n";

INSTANTIATE_TEST_SUITE_P(
    Smuggling, RequestFramingRefuses,
    ::testing::Values(
        RefusedHead{"two different lengths", kPost + "Content-Length: 5\r\nContent-Length: 6\r\n\r\nhello!", 400},
        RefusedHead{"two equal lengths", kPost + "Content-Length: 5\r\ncontent-length: 5\r\n\r\nhello", 400},
        RefusedHead{"a length list", kPost + "Content-Length: 5, 6\r\n\r\nhello!", 400},
        RefusedHead{"a signed length", kPost + "Content-Length: +5\r\n\r\nhello", 400},
        RefusedHead{"length and chunked", kPost + "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n", 400},
        RefusedHead{"an unknown coding", kPost + "Transfer-Encoding: gzip\r\n\r\n", 501},
        RefusedHead{"chunked twice", kPost + "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n", 400},
        RefusedHead{"space before the colon", kPost + "Content-Length : 5\r\n\r\nhello", 400},
        RefusedHead{"a folded line", kPost + "X-A: 1\r\n  2\r\n\r\n", 400},
        RefusedHead{"a bare LF", "GET / HTTP/1.1\r\nHost: x\nX: y\r\n\r\n", 400},
        RefusedHead{"a bare LF request line", "GET / HTTP/1.1\nHost: x\r\n\r\n", 400},
        RefusedHead{"no Host", "GET / HTTP/1.1\r\n\r\n", 400},
        RefusedHead{"two Hosts", "GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 400},
        RefusedHead{"a NUL in a value", std::string("GET / HTTP/1.1\r\nHost: x\r\nX: a\0b\r\n\r\n", 35), 400},
        RefusedHead{"a space in the target", "GET /a b HTTP/1.1\r\nHost: x\r\n\r\n", 400},
        RefusedHead{"HTTP/2 text", "GET / HTTP/2.0\r\nHost: x\r\n\r\n", 505},
        RefusedHead{"a chunk extension", kPost + "Transfer-Encoding: chunked\r\n\r\n3;x=y\r\nabc\r\n0\r\n\r\n", 400},
        RefusedHead{"a trailer", kPost + "Transfer-Encoding: chunked\r\n\r\n0\r\nX: y\r\n\r\n", 400},
        RefusedHead{"a chunk without CRLF", kPost + "Transfer-Encoding: chunked\r\n\r\n3\r\nabcd\r\n0\r\n\r\n", 400}));

INSTANTIATE_TEST_SUITE_P(
    Limits, RequestFramingRefuses,
    ::testing::Values(
        RefusedHead{"a POST without length", kPost + "\r\n", 411},
        RefusedHead{"a body over the limit", kPost + "Content-Length: 1001\r\n\r\n", 413},
        RefusedHead{"a huge length", kPost + "Content-Length: 1000000000000000000000000\r\n\r\n", 413},
        RefusedHead{"chunks over the limit", kPost + "Transfer-Encoding: chunked\r\n\r\n3E9\r\n", 413},
        RefusedHead{"a long request line", "GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n", 414},
        RefusedHead{"a long head", "GET / HTTP/1.1\r\nHost: x\r\nX: " + std::string(17000, 'a'), 431},
        RefusedHead{"many headers", [] {
                      std::string head = "GET / HTTP/1.1\r\nHost: x\r\n";
                      for (int i = 0; i < 101; ++i) head += "X-" + std::to_string(i) + ": 1\r\n";
                      return head + "\r\n";
                    }(), 431}));

TEST(RequestFraming, ABodyAtTheLimitIsAccepted) {
  const std::string request = kPost + "Content-Length: 1000\r\n\r\n" + std::string(1000, 'x');
  EXPECT_EQ(frame(request).status, Status::Complete);
}

TEST(RequestFraming, HttpOneZeroNeedsNoHost) {
  EXPECT_EQ(frame("GET / HTTP/1.0\r\n\r\n").status, Status::Complete);
}

}  // namespace
}  // namespace floatarm::server::http
