// Submissions under an Idempotency-Key, through the service over a real SQLite
// file: a retry returns the first submission's resource and creates nothing,
// a key used for another request is refused naming the header, a malformed
// key is refused, a full queue still answers a retry, and concurrent retries
// create one unit.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "floatarm/server/service/service.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "floatarm/server/store/sqlite_store.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::service {
namespace {

constexpr const char* kJob = R"({"movement_time_s": 4, "target_m": [0, 1.5]})";
constexpr const char* kOtherJob = R"({"movement_time_s": 5, "target_m": [0, 1.5]})";
constexpr const char* kSweep =
    R"({"base": {"movement_time_s": 4}, "axes": {"targets": [[0, 1.5], [0.5, 1.5], [1, 1.5]]}})";
constexpr const char* kStudy =
    R"({"training": {"base": {"movement_time_s": 4, "servoing": {"max_servos": 0}},
                     "axes": {"targets": [[1, 1], [-1, 2]]}},
        "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
        "optimizer": {"algorithm": "BOBYQA", "maxeval": 5}})";

// The refusal a call throws, with its field; fails the test when it is accepted.
ServiceError refusal(const std::function<void()>& submit) {
  try {
    submit();
  } catch (const ServiceError& e) {
    return e;
  }
  ADD_FAILURE() << "the submission was accepted";
  return ServiceError(ErrorKind::Unavailable, "accepted");
}

class IdempotencyTest : public ::testing::Test {
 protected:
  std::uint64_t jobs() { return store.jobs(std::nullopt, {}).total; }
  std::uint64_t sweeps() { return store.sweeps(std::nullopt, {}).total; }
  std::uint64_t studies() { return store.studies(std::nullopt, {}).total; }

  floatarm::testing::TempFolder folder{"floatarm-service-test"};
  store::SqliteStore store{folder.file("floatarm.db")};
};

TEST_F(IdempotencyTest, ARetryReturnsTheFirstSubmissionAndCreatesNothing) {
  Service service(store, ServiceLimits{});  // not started: everything stays queued
  const codec::Submitted job = service.submit_job(kJob, "job-1");
  EXPECT_FALSE(job.replayed);
  const codec::Submitted again = service.submit_job(kJob, "job-1");
  EXPECT_TRUE(again.replayed);
  EXPECT_EQ(again.id, job.id);
  EXPECT_EQ(again.location(), job.location());
  EXPECT_EQ(jobs(), 1u);

  const codec::Submitted sweep = service.submit_sweep(kSweep, "sweep-1");
  const codec::Submitted sweep_again = service.submit_sweep(kSweep, "sweep-1");
  EXPECT_TRUE(sweep_again.replayed);
  EXPECT_EQ(sweep_again.id, sweep.id);
  EXPECT_EQ(sweep_again.total_points, std::optional<std::uint64_t>(3));
  EXPECT_EQ(sweeps(), 1u);

  const codec::Submitted study = service.submit_study(kStudy, "study-1");
  const codec::Submitted study_again = service.submit_study(kStudy, "study-1");
  EXPECT_TRUE(study_again.replayed);
  EXPECT_EQ(study_again.id, study.id);
  EXPECT_EQ(studies(), 1u);
  EXPECT_EQ(store.queued_units(), 1u + 3u + 1u);

  // Without a key, the same body is a new submission each time.
  EXPECT_NE(service.submit_job(kJob).id, service.submit_job(kJob).id);
  EXPECT_EQ(jobs(), 3u);
}

TEST_F(IdempotencyTest, AKeyUsedForAnotherRequestIsRefusedNamingTheHeader) {
  Service service(store, ServiceLimits{});
  service.submit_job(kJob, "used");
  const ServiceError other_body = refusal([&] { service.submit_job(kOtherJob, "used"); });
  EXPECT_EQ(other_body.kind(), ErrorKind::Invalid);
  EXPECT_EQ(other_body.field(), "Idempotency-Key");
  EXPECT_NE(std::string(other_body.what()).find("another body"), std::string::npos)
      << other_body.what();
  // Another kind under the key: the same refusal, before the body is read.
  const ServiceError other_kind = refusal([&] { service.submit_sweep(kSweep, "used"); });
  EXPECT_EQ(other_kind.kind(), ErrorKind::Invalid);
  EXPECT_EQ(other_kind.field(), "Idempotency-Key");
  EXPECT_NE(std::string(other_kind.what()).find("/jobs"), std::string::npos) << other_kind.what();
  EXPECT_EQ(refusal([&] { service.submit_study("not json", "used"); }).field(), "Idempotency-Key");
  EXPECT_EQ(jobs(), 1u);
  EXPECT_EQ(sweeps(), 0u);
}

TEST_F(IdempotencyTest, AMalformedKeyIsRefusedNamingTheHeader) {
  Service service(store, ServiceLimits{});
  for (const std::string& key : {std::string(), std::string(256, 'k'), std::string("with space"),
                                 std::string("tab\there"), std::string("caf\xc3\xa9")}) {
    const ServiceError e = refusal([&] { service.submit_job(kJob, key); });
    EXPECT_EQ(e.kind(), ErrorKind::Malformed) << key;
    EXPECT_EQ(e.field(), "Idempotency-Key") << key;
  }
  EXPECT_EQ(jobs(), 0u);
  // The widest key accepted: 255 visible characters, every one of them.
  std::string widest;
  for (char c = '!'; c <= '~'; ++c) widest += c;
  widest.resize(255, 'x');
  EXPECT_FALSE(service.submit_job(kJob, widest).replayed);
  EXPECT_TRUE(service.submit_job(kJob, widest).replayed);
}

TEST_F(IdempotencyTest, ARetryIsAnsweredWhenTheQueueIsFull) {
  ServiceLimits limits;
  limits.queue_limit = 4;
  Service service(store, limits);
  const codec::Submitted job = service.submit_job(kJob, "job");
  const codec::Submitted sweep = service.submit_sweep(kSweep, "sweep");
  ASSERT_EQ(store.queued_units(), 4u);
  EXPECT_EQ(refusal([&] { service.submit_job(kJob, "new"); }).kind(), ErrorKind::QueueFull);
  EXPECT_EQ(refusal([&] { service.submit_study(kStudy, "new-study"); }).kind(),
            ErrorKind::QueueFull);
  EXPECT_EQ(service.submit_job(kJob, "job").id, job.id);
  EXPECT_EQ(service.submit_sweep(kSweep, "sweep").id, sweep.id);
  // A refused submission stored no key: once there is room, it is new.
  EXPECT_FALSE(store.key_use("new", limits.idempotency_key_ttl_ms));
}

TEST_F(IdempotencyTest, AnExpiredKeyIsNew) {
  ServiceLimits limits;
  limits.idempotency_key_ttl_ms = 20;
  Service service(store, limits);
  const codec::Submitted first = service.submit_job(kJob, "short-lived");
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  const codec::Submitted second = service.submit_job(kOtherJob, "short-lived");
  EXPECT_FALSE(second.replayed);
  EXPECT_NE(second.id, first.id);
}

TEST_F(IdempotencyTest, ConcurrentRetriesCreateOneUnit) {
  Service service(store, ServiceLimits{});
  constexpr int kClients = 16;
  std::vector<std::int64_t> ids(kClients);
  std::atomic<int> replayed{0};
  std::atomic<int> ready{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      ready.fetch_add(1);
      while (ready.load() < kClients) std::this_thread::yield();  // start together
      const codec::Submitted s = service.submit_sweep(kSweep, "together");
      ids[static_cast<std::size_t>(c)] = s.id;
      if (s.replayed) replayed.fetch_add(1);
    });
  }
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()).size(), 1u);
  EXPECT_EQ(replayed.load(), kClients - 1);
  EXPECT_EQ(sweeps(), 1u);
  EXPECT_EQ(store.queued_units(), 3u);
}

}  // namespace
}  // namespace floatarm::server::service
