// The random axis in the sweep codec (docs/sweep-format.md, Random points):
// the forms it reads, the round trip, every refusal naming its full path (in a
// sweep and in a study's validation), the encoded spec telling two random
// sweeps apart (a server's grid key), and the example study through the CLI.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/codec/sweep_documents.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::server::codec {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRandom = R"({
  "base": {"movement_time_s": 5},
  "axes": {
    "random": {"count": 20, "seed": 7, "mass_ratios": {"from": 1, "to": 100, "log": true},
               "targets": "workspace", "joint_offsets": {"from": -0.3, "to": 0.3}},
    "schedules": [{"type": "heuristic"}, {"type": "none"}]
  }})";

std::string error_field(const std::string& text) {
  try {
    sweep_document_from_json(parse_json(text));
  } catch (const core::SpecError& e) {
    return e.field();
  }
  return "<no error>";
}

std::string study_error_field(const std::string& validation) {
  try {
    study_document_from_json(parse_json(R"({"training": {}, "validation": )" + validation + "}"));
  } catch (const core::SpecError& e) {
    return e.field();
  }
  return "<no error>";
}

std::string with_random(const std::string& random) { return R"({"axes": {"random": )" + random + "}}"; }

TEST(JsonRandomSweep, ReadsEveryMember) {
  const SweepDocument d = sweep_document_from_json(parse_json(kRandom));
  ASSERT_TRUE(d.sweep.axes.random.has_value());
  const study::RandomSampler& r = *d.sweep.axes.random;
  EXPECT_EQ(r.count, 20u);
  EXPECT_EQ(r.seed, 7u);
  ASSERT_TRUE(r.mass_ratios.has_value());
  EXPECT_EQ(r.mass_ratios->from, 1.0);
  EXPECT_EQ(r.mass_ratios->to, 100.0);
  EXPECT_TRUE(r.mass_ratios->log);
  ASSERT_TRUE(r.targets.has_value());
  EXPECT_EQ(std::get<study::WorkspaceTargets>(*r.targets).margin_fraction, study::WorkspaceTargets{}.margin_fraction);
  ASSERT_TRUE(r.joint_offsets.has_value());
  EXPECT_EQ(r.joint_offsets->from, -0.3);
  EXPECT_FALSE(r.joint_offsets->log);
  EXPECT_EQ(study::point_count(d.sweep), 40u);

  const SweepDocument minimal = sweep_document_from_json(parse_json(with_random(R"({"count": 3})")));
  EXPECT_EQ(minimal.sweep.axes.random->seed, 1u);  // the default
  EXPECT_FALSE(minimal.sweep.axes.random->targets.has_value());
  const SweepDocument shell =
      sweep_document_from_json(parse_json(with_random(R"({"count": 3, "targets": {"r_min_m": 0.5, "r_max_m": 3}})")));
  EXPECT_EQ(std::get<study::ShellTargets>(*shell.sweep.axes.random->targets).r_max_m, 3.0);
  const SweepDocument margin =
      sweep_document_from_json(parse_json(with_random(R"({"count": 3, "targets": {"margin_fraction": 0.2}})")));
  EXPECT_EQ(std::get<study::WorkspaceTargets>(*margin.sweep.axes.random->targets).margin_fraction, 0.2);
}

TEST(JsonRandomSweep, RoundTripsAndGivesTheSamePoints) {
  for (const std::string& text :
       {std::string(kRandom), with_random(R"({"count": 4, "seed": 9007199254740992, "targets": {"r_min_m": 0, "r_max_m": 2}})"),
        with_random(R"({"count": 2, "targets": {"margin_fraction": 0}})")}) {
    SCOPED_TRACE(text);
    const SweepDocument d = sweep_document_from_json(parse_json(text));
    const Json encoded = sweep_document_to_json(d);
    const SweepDocument again = sweep_document_from_json(encoded);
    EXPECT_EQ(format_json(sweep_document_to_json(again)), format_json(encoded));
    const study::SweepGrid a(d.sweep);
    const study::SweepGrid b(again.sweep);
    ASSERT_EQ(a.size(), b.size());
    for (std::uint64_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a.point(i).target_m, b.point(i).target_m);
      EXPECT_EQ(a.point(i).mass_ratio, b.point(i).mass_ratio);
      EXPECT_EQ(a.point(i).joint_offsets, b.point(i).joint_offsets);
    }
  }
}

TEST(JsonRandomSweep, TwoDifferentRandomSweepsEncodeDifferently) {
  // A server keys a study's grid by its encoded spec (store_grid_runner.cpp).
  const auto encoded = [](const std::string& random) {
    return encode_sweep(sweep_document_from_json(parse_json(with_random(random))).sweep);
  };
  const std::string base = encoded(R"({"count": 5, "seed": 1, "targets": "workspace"})");
  EXPECT_EQ(base, encoded(R"({"count": 5, "seed": 1, "targets": {"margin_fraction": 0.05}})"));
  for (const char* other : {R"({"count": 5, "seed": 2, "targets": "workspace"})",
                            R"({"count": 6, "seed": 1, "targets": "workspace"})",
                            R"({"count": 5, "seed": 1, "targets": {"margin_fraction": 0.1}})",
                            R"({"count": 5, "seed": 1, "targets": {"r_min_m": 0.2, "r_max_m": 3.8}})",
                            R"({"count": 5, "seed": 1, "targets": "workspace", "joint_offsets": {"from": 0, "to": 0.1}})",
                            R"({"count": 5, "seed": 1, "targets": "workspace", "mass_ratios": {"from": 2, "to": 3}})",
                            R"({"count": 5, "seed": 1})"}) {
    EXPECT_NE(encoded(other), base) << other;
  }
}

TEST(JsonRandomSweep, BadMembersNameTheirField) {
  EXPECT_EQ(error_field(with_random(R"({"seed": 1})")), "axes.random.count");
  EXPECT_EQ(error_field(with_random(R"({"count": 0})")), "axes.random.count");
  EXPECT_EQ(error_field(with_random(R"({"count": 2.5})")), "axes.random.count");
  EXPECT_EQ(error_field(with_random(R"({"count": -1})")), "axes.random.count");
  EXPECT_EQ(error_field(with_random(R"({"count": "3"})")), "axes.random.count");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "sead": 1})")), "axes.random.sead");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "seed": -2})")), "axes.random.seed");
  EXPECT_EQ(error_field(with_random("[3]")), "axes.random");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": [1, 2]})")), "axes.random.mass_ratios");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": {"from": 5, "to": 1}})")),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": {"from": 0, "to": 1, "log": true}})")),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": {"from": 1}})")), "axes.random.mass_ratios.to");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": {"from": "NaN", "to": 2}})")),
            "axes.random.mass_ratios.from");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": {"from": 1, "to": 2, "log": 1}})")),
            "axes.random.mass_ratios.log");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "mass_ratios": {"from": 1, "to": 2, "step": 1}})")),
            "axes.random.mass_ratios.step");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": "grid"})")), "axes.random.targets");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": 3})")), "axes.random.targets");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": {"r_min_m": 1}})")), "axes.random.targets.r_max_m");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": {"r_min_m": 2, "r_max_m": 1}})")),
            "axes.random.targets.r_min_m");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": {"margin_fraction": 0.1, "r_max_m": 1}})")),
            "axes.random.targets.r_max_m");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": {"margin_fraction": 0.6}})")),
            "axes.random.targets.margin_fraction");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "targets": {"r_min_m": 0, "r_max_m": 1, "z": 0}})")),
            "axes.random.targets.z");
  EXPECT_EQ(error_field(with_random(R"({"count": 3, "joint_offsets": {"from": 0, "to": 1, "log": true}})")),
            "axes.random.joint_offsets.log");
  EXPECT_EQ(error_field(R"({"axes": {"random": {"count": 3, "mass_ratios": {"from": 1, "to": 2}}, "mass_ratios": [3]}})"),
            "axes.random.mass_ratios");
  EXPECT_EQ(error_field(R"({"axes": {"random": {"count": 3, "targets": "workspace"}, "targets": [[1, 1]]}})"),
            "axes.random.targets");
  EXPECT_EQ(error_field(with_random(R"({"count": 200})").insert(1, R"("max_points": 100, )")), "axes");
}

TEST(JsonRandomSweep, AStudysValidationNamesTheFullPath) {
  EXPECT_EQ(study_error_field(R"({"axes": {"random": {"count": 3, "mass_ratios": {"from": 0, "to": 9, "log": true}}}})"),
            "validation.axes.random.mass_ratios.from");
  EXPECT_EQ(study_error_field(R"({"axes": {"random": {"count": 0}}})"), "validation.axes.random.count");
  EXPECT_EQ(study_error_field(R"({"axes": {"random": {"count": 3, "bogus": 1}}})"), "validation.axes.random.bogus");
  EXPECT_EQ(study_error_field(R"({"axes": {"random": {"count": 3, "targets": "workspace"}}})"), "<no error>");
}

TEST(JsonRandomSweep, TheExampleStudyDecodes) {
  std::ifstream in(fs::path(FLOATARM_EXAMPLES_DIR) / "studies/random-validation.json", std::ios::binary);
  ASSERT_TRUE(in);
  std::ostringstream text;
  text << in.rdbuf();
  const StudyDocument d = study_document_from_json(parse_json(text.str()));
  ASSERT_TRUE(d.study.validation.has_value());
  ASSERT_TRUE(d.study.validation->axes.random.has_value());
  EXPECT_EQ(study::point_count(*d.study.validation), d.study.validation->axes.random->count);
}

TEST(JsonRandomSweepCli, TheExampleStudyRuns) {
  const fs::path dir = fs::temp_directory_path() / ("floatarm_random_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string command = std::string("'") + FLOATARM_CLI_PATH + "' study --output-json '" +
                              (dir / "r.json").string() + "' '" + FLOATARM_EXAMPLES_DIR +
                              "/studies/random-validation.json' > '" + (dir / "stdout").string() + "' 2> '" +
                              (dir / "stderr").string() + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream in(dir / "r.json", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  ASSERT_EQ(WEXITSTATUS(status), 0) << text.str();
  const Json out = parse_json(text.str());
  ASSERT_TRUE(out["validation"].is_object());
  EXPECT_TRUE(out["validation"]["paper"].is_object());
  EXPECT_TRUE(out["validation"]["fitted"].is_object());
  EXPECT_EQ(out["validation"]["paper"]["objective"]["components"]["points"], 12);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace floatarm::server::codec
