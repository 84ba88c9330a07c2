// Issue 12, item 9: a query string means exactly what it says or is refused.
// A value with a second '=' ("mass_ratio=abc=3") is not the number after it,
// and a parameter the route does not take ("limt") is not silently ignored:
// each is a 400 naming the parameter. A schedule index below -1 (the base's
// own schedule) is out of range: 422 naming it. The documented parameters of
// every route stay accepted, schedule=-1 among them.

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class QueryValues : public ApiTest {
 protected:
  void SetUp() override {
    start_server();
    Api http = api();
    Json spec;
    spec["base"] = Json::parse(kQuickScenario);
    spec["axes"]["mass_ratios"] = {3, 5};
    spec["axes"]["targets"] = Json::array({Json::array({1, 1}), Json::array({1.5, 0.5})});
    const Json sweep = submit(http, "/api/v1/sweeps", spec.dump());
    ASSERT_TRUE(sweep.contains("id"));
    sweep_url_ = url_of("sweeps", sweep["id"]);
    const Json job = submit(http, "/api/v1/jobs", kQuickScenario);
    ASSERT_TRUE(job.contains("id"));
    job_url_ = url_of("jobs", job["id"]);
    auto [done, final] = wait_for_state(http, job_url_, 60s);
    ASSERT_TRUE(final && done["state"] == "succeeded") << done.dump();
  }

  void expect_400(const std::string& target, const std::string& field) {
    Api http = api();
    const Reply r = http.get(target);
    EXPECT_TRUE(is_error(r, 400, field)) << "GET " << target;
    if (r.status == 400 && r.is_json()) {
      const Json body = r.json();
      const std::string message = body.value("error", "");
      EXPECT_NE(message.find(field), std::string::npos) << "the message names " << field << ": " << r.body;
    }
    expect_healthy(http);
  }
  void expect_200(const std::string& target) {
    Api http = api();
    const Reply r = http.get(target);
    EXPECT_EQ(r.status, 200) << "GET " << target << ": " << r.describe();
  }

  std::string sweep_url_;
  std::string job_url_;
};

TEST_F(QueryValues, ValueWithASecondEqualsSignIs400) {
  expect_400(sweep_url_ + "/results?mass_ratio=abc=3", "mass_ratio");
  expect_400(sweep_url_ + "/results?mass_ratio=3=3", "mass_ratio");
  expect_400("/api/v1/jobs?limit=abc=2", "limit");
  expect_400("/api/v1/jobs?offset=0=1", "offset");
}

// A number out of range is a 422 (docs/api.md's convention: limit=0 is one too).
TEST_F(QueryValues, ScheduleIndexBelowMinusOneIs422) {
  for (const char* value : {"-2", "-100"}) {
    Api http = api();
    const Reply r = http.get(sweep_url_ + "/results?schedule=" + value);
    EXPECT_TRUE(is_error(r, 422, std::string("schedule"))) << "schedule=" << value;
  }
  // -1 is the base's own schedule (docs/sweep-format.md: the points of a sweep
  // without axes.schedules have schedule_index -1), 0 the first of axes.schedules.
  Api http = api();
  const Reply base = http.get(sweep_url_ + "/results?schedule=-1");
  ASSERT_EQ(base.status, 200) << "schedule=-1: " << base.describe();
  EXPECT_EQ(base.json().value("total", -1), 4) << "every point of this sweep has schedule_index -1";
  expect_200(sweep_url_ + "/results?schedule=0");
}

TEST_F(QueryValues, UnknownParameterIs400NamingIt) {
  expect_400("/api/v1/jobs?limt=5", "limt");
  expect_400("/api/v1/jobs?limit=5&ofset=1", "ofset");
  expect_400("/api/v1/sweeps?stat=queued", "stat");
  expect_400("/api/v1/studies?page=2", "page");
  expect_400(sweep_url_ + "/results?mass=3", "mass");
  expect_400(sweep_url_ + "/results?target_z=0", "target_z");
  expect_400(job_url_ + "/trajectory?fromat=csv", "fromat");
  expect_400("/api/v1/health?verbose=1", "verbose");
}

TEST_F(QueryValues, AStudyFilterMustBeAStudysId) {
  expect_400("/api/v1/sweeps?study=first", "study");
  Api http = api();
  for (const char* target : {"/api/v1/sweeps?study=0", "/api/v1/sweeps?study=-3"}) {
    const Reply r = http.get(target);
    EXPECT_TRUE(is_error(r, 422, "study")) << "GET " << target << ": " << r.describe();
  }
  // A study that does not exist has no grids: an empty page, not an error.
  const Reply none = http.get("/api/v1/sweeps?study=424242");
  ASSERT_EQ(none.status, 200) << none.describe();
  EXPECT_EQ(none.json()["total"], 0);
  // The users' list holds this fixture's sweep; no study's list does.
  EXPECT_GE(http.get("/api/v1/sweeps").json()["total"].get<int>(), 1);
}

TEST_F(QueryValues, DocumentedParametersAreAccepted) {
  expect_200("/api/v1/jobs?state=succeeded&limit=5&offset=0");
  expect_200("/api/v1/sweeps?state=queued&limit=5&offset=0");
  expect_200("/api/v1/sweeps?study=1&state=running&limit=5&offset=0");
  expect_200("/api/v1/studies?state=queued&limit=5&offset=0");
  expect_200(sweep_url_ + "/results?state=succeeded&mass_ratio=3&target_x=1&target_y=1&schedule=-1"
                          "&limit=10&offset=0&format=csv");
  expect_200(sweep_url_ + "/results?format=json");
  expect_200(job_url_ + "/trajectory?format=csv");
  expect_200(job_url_);
  expect_200(sweep_url_);
}

}  // namespace
}  // namespace floatarm::apitest
