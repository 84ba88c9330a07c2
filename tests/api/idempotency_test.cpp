// Idempotency-Key on the three submissions, against a real `floatarm serve`:
// a retry after a lost reply gets the same id, 202 and Idempotent-Replayed,
// and nothing new is listed; the key with another body or on another
// collection is refused naming the header; a malformed key is a 400; and
// clients racing with one key create one job.

#include <atomic>
#include <set>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class Idempotency : public ApiTest {};

constexpr const char* kKey = "Idempotency-Key";

Reply post_keyed(Api& http, const std::string& path, const std::string& body,
                 const std::string& key) {
  return http.post_with_headers(path, body, {{kKey, key}});
}

std::uint64_t listed(Api& http, const std::string& collection) {
  const Reply list = http.get("/api/v1/" + collection);
  EXPECT_EQ(list.status, 200) << list.describe();
  return list.json()["total"].get<std::uint64_t>();
}

TEST_F(Idempotency, ARetryReturnsTheSameJobAndCreatesNothing) {
  start_server();
  Api http = api();
  const Reply first = post_keyed(http, "/api/v1/jobs", kQuickScenario, "retry-1");
  ASSERT_EQ(first.status, 202) << first.describe();
  EXPECT_EQ(first.header("Idempotent-Replayed"), "") << "the first reply is no replay";
  const Reply retry = post_keyed(http, "/api/v1/jobs", kQuickScenario, "retry-1");
  ASSERT_EQ(retry.status, 202) << retry.describe();
  EXPECT_EQ(retry.header("Idempotent-Replayed"), "true");
  EXPECT_EQ(retry.json()["id"], first.json()["id"]);
  EXPECT_EQ(retry.json()["url"], first.json()["url"]);
  EXPECT_EQ(retry.header("Location"), first.header("Location"));
  EXPECT_EQ(listed(http, "jobs"), 1u);

  // Without the header, nothing changes: the same body is a second job.
  const Reply unkeyed = http.post("/api/v1/jobs", kQuickScenario);
  ASSERT_EQ(unkeyed.status, 202) << unkeyed.describe();
  EXPECT_NE(unkeyed.json()["id"], first.json()["id"]);
  EXPECT_EQ(unkeyed.header("Idempotent-Replayed"), "");
  EXPECT_EQ(listed(http, "jobs"), 2u);
}

TEST_F(Idempotency, SweepsAndStudiesAreReplayedToo) {
  start_server();
  Api http = api();
  const std::string sweep =
      R"({"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
          "axes": {"targets": [[0, 1.5], [0.5, 1.5]]}})";
  const Reply first = post_keyed(http, "/api/v1/sweeps", sweep, "sweep-key");
  ASSERT_EQ(first.status, 202) << first.describe();
  const Reply retry = post_keyed(http, "/api/v1/sweeps", sweep, "sweep-key");
  ASSERT_EQ(retry.status, 202) << retry.describe();
  EXPECT_EQ(retry.header("Idempotent-Replayed"), "true");
  EXPECT_EQ(retry.json()["id"], first.json()["id"]);
  EXPECT_EQ(retry.json()["total_points"], 2);
  EXPECT_EQ(listed(http, "sweeps"), 1u);

  const std::string study =
      R"({"training": {"base": {"movement_time_s": 4, "servoing": {"max_servos": 0}},
                       "axes": {"targets": [[1, 1]]}},
          "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
          "optimizer": {"algorithm": "BOBYQA", "maxeval": 3}})";
  const Reply study_first = post_keyed(http, "/api/v1/studies", study, "study-key");
  ASSERT_EQ(study_first.status, 202) << study_first.describe();
  const Reply study_retry = post_keyed(http, "/api/v1/studies", study, "study-key");
  ASSERT_EQ(study_retry.status, 202) << study_retry.describe();
  EXPECT_EQ(study_retry.header("Idempotent-Replayed"), "true");
  EXPECT_EQ(study_retry.json()["id"], study_first.json()["id"]);
  EXPECT_EQ(listed(http, "studies"), 1u);
}

TEST_F(Idempotency, TheKeyWithAnotherBodyOrCollectionIsRefused) {
  start_server();
  Api http = api();
  ASSERT_EQ(post_keyed(http, "/api/v1/jobs", kQuickScenario, "once").status, 202);
  const Reply other_body = post_keyed(http, "/api/v1/jobs", kSlowScenario, "once");
  EXPECT_TRUE(is_error(other_body, 422, std::string(kKey)));
  EXPECT_NE(other_body.body.find("another"), std::string::npos) << other_body.body;
  const Reply other_collection = post_keyed(http, "/api/v1/sweeps", kQuickScenario, "once");
  EXPECT_TRUE(is_error(other_collection, 422, std::string(kKey)));
  EXPECT_EQ(other_collection.header("Idempotent-Replayed"), "");
  EXPECT_EQ(listed(http, "jobs"), 1u);
  EXPECT_EQ(listed(http, "sweeps"), 0u);
}

TEST_F(Idempotency, AMalformedKeyIsABadRequestNamingTheHeader) {
  start_server();
  Api http = api();
  EXPECT_TRUE(is_error(post_keyed(http, "/api/v1/jobs", kQuickScenario, std::string(256, 'k')), 400,
                       std::string(kKey)));
  EXPECT_TRUE(is_error(post_keyed(http, "/api/v1/jobs", kQuickScenario, "two words"), 400,
                       std::string(kKey)));
  const Reply twice =
      http.post_with_headers("/api/v1/jobs", kQuickScenario, {{kKey, "a"}, {kKey, "b"}});
  EXPECT_TRUE(is_error(twice, 400, std::string(kKey)));
  EXPECT_EQ(listed(http, "jobs"), 0u);
}

// Clients that each lost their reply and retry at the same moment.
TEST_F(Idempotency, ClientsRacingWithOneKeyCreateOneJob) {
  start_server();
  constexpr int kClients = 16;
  std::vector<Reply> replies(kClients);
  std::atomic<int> ready{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      Api http = api();
      ready.fetch_add(1);
      while (ready.load() < kClients) std::this_thread::yield();  // start together
      replies[static_cast<std::size_t>(c)] =
          post_keyed(http, "/api/v1/jobs", kQuickScenario, "one-for-all");
    });
  }
  for (std::thread& t : clients) t.join();
  std::set<long long> ids;
  int replayed = 0;
  for (const Reply& r : replies) {
    ASSERT_EQ(r.status, 202) << r.describe();
    ids.insert(r.json()["id"].get<long long>());
    if (r.header("Idempotent-Replayed") == "true") ++replayed;
  }
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_EQ(replayed, kClients - 1);
  Api http = api();
  EXPECT_EQ(listed(http, "jobs"), 1u);
}

}  // namespace
}  // namespace floatarm::apitest
