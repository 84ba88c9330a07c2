// Issue 12, item 10: every refusal of a submission names the path the user
// wrote, whole (control characters escaped, never cut), with a message in the
// document's own words, through the decoders the service calls.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/heuristics_documents.hpp"
#include "floatarm/server/codec/json_dynamics.hpp"
#include "floatarm/server/codec/json_open_loop.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"
#include "floatarm/server/codec/study_documents.hpp"
#include "floatarm/server/codec/sweep_documents.hpp"

namespace floatarm::server::codec {
namespace {

using core::SpecError;

constexpr std::uint64_t kServerPoints = 100000;  // the service's default max_sweep_points

SpecError refusal(const std::function<void()>& decode) {
  try {
    decode();
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return SpecError("<accepted>", "");
}

SpecError job(const std::string& text) {
  return refusal([&] { decode_scenario(text); });
}
SpecError sweep(const std::string& text) {
  return refusal([&] { decode_sweep_submission(text, kServerPoints); });
}
SpecError study(const std::string& text) {
  return refusal([&] { decode_study_submission(text, kServerPoints); });
}

// A study around `optimizer` (and `coefficients`), otherwise valid.
std::string study_with(const std::string& optimizer,
                       const std::string& coefficients = R"({"a0": {}, "a1": {}})") {
  return R"({"training": {"base": {"movement_time_s": 5}, "axes": {"targets": [[1, 1], [-1, 2]]}},
             "coefficients": )" +
         coefficients + R"(, "optimizer": )" + optimizer + "}";
}

TEST(ErrorNaming, AnEmbeddedNulIsEscapedNotACut) {
  const SpecError e = job(R"({"movement_time_s\u0000x": 5})");
  EXPECT_EQ(e.field(), "movement_time_s\\u0000x");
  // what() is what the service sends: a C string, whole.
  EXPECT_STREQ(e.what(), "movement_time_s\\u0000x: unknown field");
  EXPECT_EQ(std::strlen(e.what()), std::string(e.what()).size());
  EXPECT_EQ(job(R"({"controller": {"\u001fzeta\n": 1}})").field(), "controller.\\u001fzeta\\u000a");
  EXPECT_EQ(sweep(R"({"axes": {"x\u007f": 1}})").field(), "axes.x\\u007f");
}

TEST(ErrorNaming, AStringTheUserWroteIsShownWholeInTheMessage) {
  const SpecError e = job(R"({"eoc": {"mode": "off\u0000x"}})");
  EXPECT_EQ(e.field(), "eoc.mode");
  EXPECT_NE(std::string(e.what()).find("(got \"off\\u0000x\")"), std::string::npos) << e.what();
  const SpecError a = study(study_with(R"({"algorithm": "BOB\u0000YQA"})"));
  EXPECT_NE(std::string(a.what()).find("BOB\\u0000YQA"), std::string::npos) << a.what();
  const SpecError f = sweep(R"({"axes": {"fields": [{"path": "controller.zeta\u0000", "values": [1]}]}})");
  EXPECT_EQ(f.field(), "axes.fields[0].path");
  EXPECT_NE(std::string(f.what()).find("controller.zeta\\u0000"), std::string::npos) << f.what();
}

TEST(ErrorNaming, StoppingCriteriaAreNamedAsWritten) {
  EXPECT_EQ(study(study_with(R"({"maxeval": -1})")).field(), "optimizer.maxeval");
  EXPECT_EQ(study(study_with(R"({"maxtime_s": -1})")).field(), "optimizer.maxtime_s");
  EXPECT_EQ(study(study_with(R"({"ftol_rel": -1})")).field(), "optimizer.ftol_rel");
  const SpecError none = study(study_with(R"({"algorithm": "DIRECT_L", "maxeval": 0})"));
  EXPECT_EQ(none.field(), "optimizer");
  EXPECT_NE(std::string(none.what()).find("maxeval or maxtime_s"), std::string::npos) << none.what();
  EXPECT_EQ(std::string(none.what()).find("max_evaluations"), std::string::npos) << none.what();
  EXPECT_EQ(study(study_with(R"({"polish": "COBYLA", "polish_stopping": {"maxeval": -2}})")).field(),
            "optimizer.polish_stopping.maxeval");
  EXPECT_EQ(study(study_with(R"({"polish": "COBYLA", "polish_stopping": {"maxeval": 0, "xtol_rel": 0}})"))
                .field(),
            "optimizer.polish_stopping");
  EXPECT_EQ(study(study_with(R"({"algorithm": "MLSL", "local_stopping": {"maxtime_s": -1}})")).field(),
            "optimizer.local_stopping.maxtime_s");
}

TEST(ErrorNaming, MaxevalHasAnUpperBound) {
  const SpecError e = study(study_with(R"({"maxeval": 1000000})"));
  EXPECT_EQ(e.field(), "optimizer.maxeval");
  EXPECT_NE(std::string(e.what()).find("at most 100000"), std::string::npos) << e.what();
  EXPECT_EQ(study(study_with(R"({"maxeval": 1e300})")).field(), "optimizer.maxeval");
  EXPECT_EQ(study(study_with(R"({"maxeval": 2.5})")).field(), "optimizer.maxeval");
}

TEST(ErrorNaming, AStudysEvaluationsTimesItsPointsStayWithinTheServersPoints) {
  // 2 training points: 50 000 evaluations are the server's 100 000 points.
  EXPECT_NO_THROW(decode_study_submission(study_with(R"({"maxeval": 50000})"), kServerPoints));
  const SpecError e = study(study_with(R"({"maxeval": 50001})"));
  EXPECT_EQ(e.field(), "optimizer.maxeval");
  EXPECT_EQ(e.kind(), SpecError::Kind::OverLimit);
  EXPECT_NE(std::string(e.what()).find("at most 50000 evaluations"), std::string::npos) << e.what();
  const SpecError polish =
      study(study_with(R"({"maxeval": 40000, "polish": "COBYLA", "polish_stopping": {"maxeval": 20000}})"));
  EXPECT_EQ(polish.field(), "optimizer.polish_stopping.maxeval");
  EXPECT_EQ(polish.kind(), SpecError::Kind::OverLimit);
  // A time budget alone is not counted.
  EXPECT_NO_THROW(decode_study_submission(study_with(R"({"maxeval": 0, "maxtime_s": 60})"), kServerPoints));
}

TEST(ErrorNaming, CoefficientsGivenByNameAreNamedByName) {
  EXPECT_EQ(study(study_with("{}", R"({"a0": {"lower": 60, "upper": 40}})")).field(), "coefficients.a0.upper");
  EXPECT_EQ(study(study_with("{}", R"({"a0": {}, "k0": {"start": 5}})")).field(), "coefficients.k0.start");
  // Given as a list, the index is what the user wrote.
  EXPECT_EQ(study(study_with("{}", R"([{"name": "a1"}, {"name": "a0", "lower": 60, "upper": 40}])")).field(),
            "coefficients[1].upper");
}

TEST(ErrorNaming, TooManyControlPeriodsNameTheFieldWritten) {
  const SpecError e = job(R"({"movement_time_s": 1e9})");
  EXPECT_EQ(e.field(), "movement_time_s");
  EXPECT_NE(std::string(e.what()).find("at most 1e+07 control periods"), std::string::npos) << e.what();
  EXPECT_EQ(job(R"({"control_period_s": 1e-12})").field(), "control_period_s");
  EXPECT_EQ(job(R"({"movement_time_s": 1e9, "control_period_s": 0.01})").field(), "movement_time_s");
  EXPECT_EQ(job(R"({"servoing": {"movement_time_s": 1e9}})").field(), "servoing.movement_time_s");
  EXPECT_EQ(job(R"({"movement_time_s": 0.001})").field(), "movement_time_s");
  EXPECT_NE(std::string(job(R"({"movement_time_s": 0.001})").what()).find("at least control_period_s"),
            std::string::npos);
  EXPECT_EQ(job(R"({"control_period_s": 100})").field(), "control_period_s");
  // In a sweep's base, prefixed.
  EXPECT_EQ(sweep(R"({"base": {"movement_time_s": 1e9}})").field(), "base.movement_time_s");
}

TEST(ErrorNaming, HugeLiteralsAreRefusedNamingTheirField) {
  const SpecError e = job(R"({"controller": {"omega_n": 1e400}})");
  EXPECT_EQ(e.field(), "controller.omega_n");
  EXPECT_NE(std::string(e.what()).find("1e400"), std::string::npos) << e.what();
  EXPECT_EQ(job(R"({"target_m": [0, -1e400]})").field(), "target_m[1]");
  EXPECT_EQ(sweep(R"({"axes": {"mass_ratios": [3, 1e999]}})").field(), "axes.mass_ratios[1]");
  EXPECT_EQ(study(study_with(R"({"maxtime_s": 1e400})")).field(), "optimizer.maxtime_s");
  EXPECT_EQ(refusal([] { decode_heuristics_request(R"({"points": [{"mass_ratio": 1e400, "delta_e_percent": 1}]})", 10); })
                .field(),
            "points[0].mass_ratio");
}

TEST(ErrorNaming, IntegersThatAreNotIntegersNameTheirField) {
  for (const char* value : {"1.5", "1e300", "2.0", "-1e300"}) {
    const std::string v(value);
    EXPECT_EQ(job(R"({"servoing": {"max_servos": )" + v + "}}").field(), "servoing.max_servos") << v;
    EXPECT_EQ(job(R"({"ik": {"max_iterations": )" + v + "}}").field(), "ik.max_iterations") << v;
    EXPECT_EQ(job(R"({"integrator": {"substeps": )" + v + "}}").field(), "integrator.substeps") << v;
    EXPECT_EQ(sweep(R"({"max_points": )" + v + "}").field(), "max_points") << v;
    EXPECT_EQ(sweep(R"({"axes": {"mass_ratios": {"from": 1, "to": 2, "count": )" + v + "}}}").field(),
              "axes.mass_ratios.count")
        << v;
    EXPECT_EQ(study(study_with(R"({"seed": )" + v + "}")).field(), "optimizer.seed") << v;
  }
  EXPECT_NE(std::string(job(R"({"servoing": {"max_servos": 1e300}})").what()).find("not 1e+300"),
            std::string::npos);
  EXPECT_NE(std::string(job(R"({"servoing": {"max_servos": 2.0}})").what()).find("exponent (2)"),
            std::string::npos);
}

TEST(ErrorNaming, NegativeCountsNameTheirField) {
  EXPECT_EQ(job(R"({"servoing": {"max_servos": -1}})").field(), "servoing.max_servos");
  EXPECT_EQ(job(R"({"ik": {"max_iterations": -1}})").field(), "ik.max_iterations");
  EXPECT_EQ(job(R"({"integrator": {"substeps": -1}})").field(), "integrator.substeps");
  EXPECT_EQ(sweep(R"({"max_points": -1})").field(), "max_points");
  EXPECT_EQ(sweep(R"({"axes": {"mass_ratios": {"from": 1, "to": 2, "count": -3}}})").field(),
            "axes.mass_ratios.count");
  EXPECT_EQ(study(study_with(R"({"population": -1})")).field(), "optimizer.population");
}

TEST(ErrorNaming, UnknownFieldsInEveryNestedObject) {
  EXPECT_EQ(job(R"({"model": {"bogus": 1}})").field(), "model.bogus");
  EXPECT_EQ(job(R"({"model": {"base": {"bogus": 1}}})").field(), "model.base.bogus");
  EXPECT_EQ(job(R"({"model": {"base": {"body": {"bogus": 1}}}})").field(), "model.base.body.bogus");
  EXPECT_EQ(job(R"({"model": {"links": [{"bogus": 1}, {}]}})").field(), "model.links[0].bogus");
  EXPECT_EQ(job(R"({"model": {"links": [{"body": {"bogus": 1}}, {}]}})").field(), "model.links[0].body.bogus");
  EXPECT_EQ(job(R"({"initial_state": {"bogus": 1}})").field(), "initial_state.bogus");
  EXPECT_EQ(job(R"({"servoing": {"bogus": 1}})").field(), "servoing.bogus");
  EXPECT_EQ(job(R"({"servoing": {"schedule": {"type": "none", "bogus": 1}}})").field(),
            "servoing.schedule.bogus");
  EXPECT_EQ(job(R"({"trajectory": {"bogus": 1}})").field(), "trajectory.bogus");
  EXPECT_EQ(job(R"({"schedule": {"type": "heuristic", "coefficients": {"bogus": 1}}})").field(),
            "schedule.coefficients.bogus");
  EXPECT_EQ(job(R"({"eoc": {"bogus": 1}})").field(), "eoc.bogus");
  EXPECT_EQ(job(R"({"ik": {"bogus": 1}})").field(), "ik.bogus");
  EXPECT_EQ(job(R"({"integrator": {"bogus": 1}})").field(), "integrator.bogus");
  EXPECT_EQ(job(R"({"record": {"bogus": 1}})").field(), "record.bogus");
  EXPECT_EQ(sweep(R"({"axes": {"targets": {"x_m": [1], "bogus": 1}}})").field(), "axes.targets.bogus");
  EXPECT_EQ(sweep(R"({"axes": {"schedules": [{"type": "none", "bogus": 1}]}})").field(),
            "axes.schedules[0].bogus");
  EXPECT_EQ(study(study_with(R"({"local_stopping": {"bogus": 1}})")).field(),
            "optimizer.local_stopping.bogus");
  EXPECT_EQ(study(study_with("{}", R"({"a0": {"bogus": 1}})")).field(), "coefficients.a0.bogus");
  EXPECT_EQ(study(R"({"training": {}, "objective": {"bogus": 1}})").field(), "objective.bogus");
  EXPECT_EQ(refusal([] { decode_heuristics_request(R"({"points": [], "coefficients": {"bogus": 1}})", 10); })
                .field(),
            "coefficients.bogus");
  EXPECT_EQ(refusal([] {
              decode_heuristics_request(R"({"points": [{"mass_ratio": 1, "delta_e_percent": 1, "x": 1}]})", 10);
            }).field(),
            "points[0].x");
}

TEST(ErrorNaming, WrongTypesNameTheirField) {
  EXPECT_EQ(job(R"({"movement_time_s": "5"})").field(), "movement_time_s");
  EXPECT_EQ(job(R"({"controller": []})").field(), "controller");
  EXPECT_EQ(job(R"({"record": {"trajectory": 1}})").field(), "record.trajectory");
  EXPECT_EQ(job(R"({"target_m": {"x": 1}})").field(), "target_m");
  EXPECT_EQ(job(R"({"model": {"links": {}}})").field(), "model.links");
  EXPECT_EQ(sweep(R"({"axes": {"schedules": {}}})").field(), "axes.schedules");
  EXPECT_EQ(sweep(R"({"axes": {"targets": [[1, "2"]]}})").field(), "axes.targets[0][1]");
  EXPECT_EQ(study(study_with(R"({"algorithm": 3})")).field(), "optimizer.algorithm");
  EXPECT_EQ(study(study_with(R"([])")).field(), "optimizer");
  EXPECT_EQ(refusal([] { decode_heuristics_request(R"({"points": {}})", 10); }).field(), "points");
}

// The CLI's inputs (floatarm dynamics, floatarm simulate): the same readers.
TEST(ErrorNaming, DynamicsAndOpenLoopInputsNameTheirFields) {
  const auto open_loop = [](const std::string& text) {
    return refusal([&] { open_loop_input_from_json(parse_json(text)); });
  };
  const auto dynamics = [](const std::string& text) {
    return refusal([&] { dynamics_input_from_json(parse_json(text)); });
  };
  EXPECT_EQ(open_loop(R"({"model": {}, "duration_s": 1e400})").field(), "duration_s");
  EXPECT_EQ(open_loop(R"({"model": {}, "sample_every": 1.5})").field(), "sample_every");
  EXPECT_EQ(open_loop(R"({"model": {}, "sample_every": 1e300})").field(), "sample_every");
  EXPECT_EQ(open_loop(R"({"model": {}, "torque_profile": [{"time_s": 0, "torque\u0000": [0, 0]}]})").field(),
            "torque_profile[0].torque\\u0000");
  EXPECT_EQ(open_loop(R"({"model": {}, "integrator": {"substeps": 2.5}})").field(), "integrator.substeps");
  EXPECT_EQ(open_loop(R"({"model": {"bogus": 1}})").field(), "model.bogus");
  EXPECT_EQ(dynamics(R"({"model": {}, "states": [{"bogus": 1}]})").field(), "states[0].bogus");
  EXPECT_EQ(dynamics(R"({"model": {}, "states": [{"q": [0, 1e999]}]})").field(), "states[0].q[1]");
  EXPECT_EQ(dynamics(R"({"model": {}, "states": {}})").field(), "states");
}

}  // namespace
}  // namespace floatarm::server::codec
