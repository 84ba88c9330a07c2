// POST /api/v1/heuristics against the formulas of docs/update-schedule.md
// (eqs 43-50) and its worked values, computed here, not taken from the server.

#include <algorithm>
#include <cmath>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

struct Coefficients {
  double a0 = 55, a1 = 35, a2 = 15, k0 = 1.2, k1 = 0.002, c0 = 25, c1 = 60, divisor = 20,
         t_last = 96;
};

double t_u_base(const Coefficients& c, double mass_ratio) {  // eq 43
  return c.a0 + c.a1 * (1.0 - std::exp2(-mass_ratio / c.a2));
}
double k_t(const Coefficients& c, double delta_e) { return c.k0 - c.k1 * delta_e; }  // eq 44

class Heuristics : public ApiTest {};

Json points_body(const std::vector<std::pair<double, double>>& points) {
  Json body;
  body["points"] = Json::array();
  for (const auto& [r, e] : points) body["points"].push_back({{"mass_ratio", r}, {"delta_e_percent", e}});
  return body;
}

TEST_F(Heuristics, UpdateStartFollowsEq43AndDistanceFactorEq44) {
  start_server();
  Api http = api();
  Coefficients c;
  c.a0 = 50;
  c.a1 = 30;
  c.a2 = 10;
  c.k0 = 1.1;
  c.k1 = 0.001;
  const std::vector<double> ratios = {0, 0.5, 1, 3, 10, 25, 100, 1000, 1e6};
  const std::vector<double> deltas = {0, 50, 100, 150, 200};
  std::vector<std::pair<double, double>> grid;
  for (double r : ratios) {
    for (double e : deltas) grid.emplace_back(r, e);
  }
  Json body = points_body(grid);
  body["coefficients"] = {{"a0", c.a0}, {"a1", c.a1}, {"a2", c.a2}, {"k0", c.k0}, {"k1", c.k1}};
  const Reply reply = http.post("/api/v1/heuristics", body);
  ASSERT_EQ(reply.status, 200) << reply.describe();
  Json out = reply.json();
  ASSERT_EQ(out["points"].size(), grid.size()) << reply.body.substr(0, 400);

  double previous_base = -1;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    Json& p = out["points"][i];
    const auto [r, e] = grid[i];
    EXPECT_EQ(p["mass_ratio"].get<double>(), r);
    EXPECT_EQ(p["delta_e_percent"].get<double>(), e);
    const double base = p["t_u_base_percent"].get<double>();
    // eq 43: a0 at R_M = 0, a0 + a1 in the limit, rising in between.
    if (r == 0) {
      EXPECT_EQ(base, c.a0);
    }
    if (r >= 1000) {
      EXPECT_NEAR(base, c.a0 + c.a1, 1e-12) << "R_M " << r;
    }
    EXPECT_NEAR(base, t_u_base(c, r), 1e-12) << "R_M " << r;
    EXPECT_GE(base, c.a0);
    EXPECT_LE(base, c.a0 + c.a1);
    if (e == 0 && r > 0) {  // rising, until it reaches a0 + a1 in doubles
      if (previous_base < c.a0 + c.a1) {
        EXPECT_GT(base, previous_base) << "T_u rises with R_M, at " << r;
      } else {
        EXPECT_EQ(base, previous_base) << "T_u stays at a0 + a1, at " << r;
      }
    }
    if (e == 0) previous_base = base;
    // eq 44, and eq 45 with its clamp to T_last.
    const double kt = p["k_t"].get<double>();
    EXPECT_NEAR(kt, k_t(c, e), 1e-14) << "delta_e " << e;
    const double t_u = p["t_u_percent"].get<double>();
    EXPECT_NEAR(t_u, std::min(kt * base, c.t_last), 1e-12) << r << " " << e;
    // eqs 47-49.
    EXPECT_NEAR(p["c_f_percent"].get<double>(), c.c0 + (t_u - c.c1), 1e-12);
    const double dk = p["delta_k_percent"].get<double>();
    EXPECT_NEAR(dk, t_u / c.divisor, 1e-12);
    const double ratio = (c.t_last - t_u) / dk;
    const double nearest = std::round(ratio);
    const int n_k = std::abs(ratio - nearest) < 1e-9 ? static_cast<int>(nearest)
                                                     : static_cast<int>(std::ceil(ratio));
    EXPECT_EQ(p["n_k"].get<int>(), n_k) << r << " " << e;
    // The sequence: increasing, within [0, 100], ending at T_last.
    Json& times = p["times_percent"];
    ASSERT_TRUE(times.is_array() && !times.empty()) << p.dump();
    EXPECT_NEAR(times.back().get<double>(), c.t_last, 1e-9) << p.dump();
    EXPECT_LE(times.size(), static_cast<std::size_t>(n_k) + 1);
    for (std::size_t k = 1; k < times.size(); ++k) {
      EXPECT_LT(times[k - 1].get<double>(), times[k].get<double>()) << p.dump();
    }
    EXPECT_GE(times.front().get<double>(), 0.0);
  }
  // k_T from 1.1 at delta_e = 0 to 0.9 at 200.
  EXPECT_NEAR(out["points"][0]["k_t"].get<double>(), 1.1, 1e-15);
  EXPECT_NEAR(out["points"][4]["k_t"].get<double>(), 0.9, 1e-15);
}

TEST_F(Heuristics, WorkedValuesWithThePaperCoefficients) {
  start_server();
  Api http = api();
  // docs/update-schedule.md, "Worked values", and edge case 1 (R_M = 100, Δe = 0).
  const Reply reply = http.post("/api/v1/heuristics", points_body({{3, 100}, {25, 100}, {100, 0}}));
  ASSERT_EQ(reply.status, 200) << reply.describe();
  Json out = reply.json();
  ASSERT_EQ(out["points"].size(), 3u);
  Json& rm3 = out["points"][0];
  EXPECT_NEAR(rm3["t_u_percent"].get<double>(), 59.53, 0.005);
  ASSERT_EQ(rm3["times_percent"].size(), 14u) << rm3.dump();
  EXPECT_NEAR(rm3["times_percent"][0].get<double>(), 56.42, 0.005);
  EXPECT_NEAR(rm3["times_percent"][13].get<double>(), 96.0, 1e-9);
  Json& rm25 = out["points"][1];
  EXPECT_NEAR(rm25["t_u_percent"].get<double>(), 78.98, 0.005);
  ASSERT_EQ(rm25["times_percent"].size(), 6u) << rm25.dump();
  EXPECT_NEAR(rm25["times_percent"][0].get<double>(), 74.88, 0.005);
  Json& clamped = out["points"][2];
  EXPECT_NEAR(clamped["t_u_base_percent"].get<double>(), 55 + 35 * (1 - std::exp2(-100.0 / 15)),
              1e-12);
  EXPECT_EQ(clamped["t_u_percent"].get<double>(), 96.0);
  EXPECT_EQ(clamped["n_k"], 0);
  EXPECT_EQ(clamped["times_percent"], Json({96.0}));

  // The negative shift: R_M = 3, Δe = 200; stretch keeps T_u first, shift_later
  // moves the whole sequence later (51.43 % per the doc).
  Json stretch = http.post("/api/v1/heuristics", points_body({{3, 200}})).json();
  Json body = points_body({{3, 200}});
  body["negative_shift"] = "shift_later";
  const Reply later_reply = http.post("/api/v1/heuristics", body);
  ASSERT_EQ(later_reply.status, 200) << later_reply.describe();
  Json later = later_reply.json();
  EXPECT_NEAR(stretch["points"][0]["times_percent"][0].get<double>(), 47.62, 0.005);
  EXPECT_NEAR(later["points"][0]["times_percent"][0].get<double>(), 51.43, 0.005);
}

TEST_F(Heuristics, InvalidInputsNameTheirField) {
  start_server();
  Api http = api();
  const auto field_mentions = [](const Reply& r, const std::string& part) {
    if (!r.is_json()) return false;
    Json body = r.json();
    return body["field"].is_string() &&
           body["field"].get<std::string>().find(part) != std::string::npos;
  };
  const Reply negative = http.post("/api/v1/heuristics", points_body({{-1, 10}}));
  EXPECT_TRUE(is_error(negative, 422, std::nullopt));
  EXPECT_TRUE(field_mentions(negative, "mass_ratio")) << negative.body;
  const Reply far = http.post("/api/v1/heuristics", points_body({{3, 250}}));
  EXPECT_TRUE(is_error(far, 422, std::nullopt));
  EXPECT_TRUE(field_mentions(far, "delta_e_percent")) << far.body;
  Json unknown = points_body({{3, 10}});
  unknown["coefficients"] = {{"a9", 1}};
  const Reply typo = http.post("/api/v1/heuristics", unknown);
  EXPECT_TRUE(is_error(typo, 422, std::nullopt));
  EXPECT_TRUE(field_mentions(typo, "a9")) << typo.body;
  Json bad_divisor = points_body({{3, 10}});
  bad_divisor["coefficients"] = {{"divisor", 0}};
  const Reply divisor = http.post("/api/v1/heuristics", bad_divisor);
  EXPECT_TRUE(is_error(divisor, 422, std::nullopt));
  EXPECT_TRUE(field_mentions(divisor, "divisor")) << divisor.body;

  // At most 10 000 points (docs/api.md gives no status: too large or invalid).
  std::vector<std::pair<double, double>> many(10001, {3.0, 50.0});
  const Reply too_many = http.post("/api/v1/heuristics", points_body(many));
  EXPECT_TRUE(too_many.status == 413 || too_many.status == 422) << too_many.describe();
  EXPECT_TRUE(field_mentions(too_many, "points")) << too_many.body;
  std::vector<std::pair<double, double>> limit(10000, {3.0, 50.0});
  const Reply at_limit = http.post("/api/v1/heuristics", points_body(limit));
  EXPECT_EQ(at_limit.status, 200) << at_limit.describe();
  expect_healthy(http);
}

}  // namespace
}  // namespace floatarm::apitest
