// The sweep codec: round trips, a catalogue of bad specs each with its exact
// field path, and a tiny end-to-end run through the codec.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::server::codec {
namespace {

std::string error_field(const std::string& text) {
  try {
    sweep_document_from_json(parse_json(text));
  } catch (const core::SpecError& e) {
    return e.field();
  }
  return "<no error>";
}

TEST(JsonSweep, EmptyDocumentTakesTheDefaults) {
  const SweepDocument d = sweep_document_from_json(parse_json("{}"));
  EXPECT_EQ(d.threads, 0u);
  EXPECT_EQ(d.sweep.max_points, study::kDefaultMaxPoints);
  EXPECT_EQ(d.sweep.combination, study::Combination::Product);
  EXPECT_FALSE(d.sweep.axes.mass_ratios.has_value());
  EXPECT_EQ(study::point_count(d.sweep), 1u);
}

TEST(JsonSweep, RoundTripOfARepresentativeSpec) {
  const std::string text = R"({
    "base": {"movement_time_s": 5},
    "axes": {
      "mass_ratios": [3, 25],
      "targets": {"x_m": {"from": -1, "to": 1, "step": 1}, "y_m": {"from": 0.5, "to": 1.5, "count": 2}, "z_m": 0},
      "schedules": [{"type": "heuristic"}, {"type": "fixed", "start_percent": 80}],
      "fields": [{"path": "controller.omega_n", "values": {"from": 1, "to": 4, "count": 3, "log": true}}]
    },
    "combination": "product", "max_points": 1000, "threads": 2})";
  const SweepDocument d = sweep_document_from_json(parse_json(text));
  EXPECT_EQ(d.threads, 2u);
  EXPECT_EQ(study::point_count(d.sweep), 2u * 3 * 2 * 2 * 3);
  const Json encoded = sweep_document_to_json(d);
  const SweepDocument again = sweep_document_from_json(encoded);
  EXPECT_EQ(format_json(sweep_document_to_json(again)), format_json(encoded));
}

TEST(JsonSweep, TargetListAndZip) {
  const SweepDocument d = sweep_document_from_json(parse_json(
      R"({"axes": {"mass_ratios": [3, 5], "targets": [[1, 2], [0.5, -1, 0]]}, "combination": "zip"})"));
  const auto& list = std::get<study::TargetList>(*d.sweep.axes.targets);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].x(), 0.5);
  EXPECT_EQ(study::point_count(d.sweep), 2u);
  const SweepDocument again = sweep_document_from_json(sweep_document_to_json(d));
  EXPECT_EQ(format_json(sweep_document_to_json(again)), format_json(sweep_document_to_json(d)));
}

TEST(JsonSweep, BadSpecsNameTheirField) {
  EXPECT_EQ(error_field(R"({"bogus": 1})"), "bogus");
  EXPECT_EQ(error_field(R"({"axes": {"bogus": 1}})"), "axes.bogus");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": {"from": 1, "to": 2, "step": 1, "bogus": 0}}})"),
            "axes.mass_ratios.bogus");
  EXPECT_EQ(error_field(R"({"axes": {"fields": [{"path": "controller.omega_n", "values": [1], "x": 1}]}})"),
            "axes.fields[0].x");
  EXPECT_EQ(error_field(R"({"base": {"controller": {"bogus": 1}}})"), "base.controller.bogus");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": {"from": 1, "to": 2, "step": 0}}})"), "axes.mass_ratios.step");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": {"from": 1, "to": 2, "step": -1}}})"), "axes.mass_ratios.step");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": "3"}})"), "axes.mass_ratios");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": [3, "x"]}})"), "axes.mass_ratios[1]");
  EXPECT_EQ(error_field(R"({"axes": {"targets": {"x_m": [0], "z_m": "0"}}})"), "axes.targets.z_m");
  EXPECT_EQ(error_field(R"({"axes": {"targets": [[1, 2, 3, 4]]}})"), "axes.targets[0]");
  EXPECT_EQ(error_field(R"({"axes": {"targets": 3}})"), "axes.targets");
  EXPECT_EQ(error_field(R"({"axes": {"schedules": [{"type": "heuristic"}, {"type": "nope"}]}})"),
            "axes.schedules[1].type");
  EXPECT_EQ(error_field(R"({"axes": {"fields": [{"path": "controller.bogus", "values": [1]}]}})"),
            "axes.fields[0].path");
  EXPECT_EQ(error_field(R"({"axes": {"fields": [{"values": [1]}]}})"), "axes.fields[0].path");
  EXPECT_EQ(error_field(R"({"combination": "cross"})"), "combination");
  EXPECT_EQ(error_field(R"({"max_points": 2.5})"), "max_points");
  EXPECT_EQ(error_field(R"({"threads": -1})"), "threads");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": {"from": 1, "to": 1e9, "step": 1}}, "max_points": 1000})"),
            "axes");
  EXPECT_EQ(error_field(R"({"axes": {"mass_ratios": {"from": 1, "to": 2}}})"), "axes.mass_ratios");
}

TEST(JsonSweep, TinyEndToEndRun) {
  const SweepDocument d = sweep_document_from_json(parse_json(R"({
    "base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
    "axes": {"targets": [[1, 1], [-1, 2]]}, "threads": 2})"));
  const study::SweepGrid grid(d.sweep);
  study::SweepOptions options;
  options.threads = d.threads;
  const study::SweepResult result = study::run_sweep(grid, options);
  ASSERT_EQ(result.points.size(), 2u);
  for (const study::PointResult& p : result.points) {
    EXPECT_FALSE(p.failed) << p.error;
    EXPECT_EQ(p.result.servos(), 0);
  }
}

// `floatarm sweep` and `floatarm study` as subprocesses.
namespace fs = std::filesystem;

std::string slurp_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int run_cli(const std::string& arguments, const fs::path& dir) {
  const std::string command = std::string("'") + FLOATARM_CLI_PATH + "' " + arguments + " > '" +
                              (dir / "stdout").string() + "' 2> '" + (dir / "stderr").string() + "'";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("floatarm_json_sweep_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(dir);
  return dir;
}

TEST(JsonSweepCli, OversizedSweepIsRefusedWithExitTwo) {
  const fs::path dir = scratch_dir("oversized");
  std::ofstream(dir / "big.json") << R"({"axes": {"mass_ratios": {"from": 1, "to": 1e9, "step": 1}}})";
  EXPECT_EQ(run_cli("sweep '" + (dir / "big.json").string() + "'", dir), 2);
  EXPECT_NE(slurp_file(dir / "stderr").find("axes: "), std::string::npos) << slurp_file(dir / "stderr");
  fs::remove_all(dir);
}

TEST(JsonSweepCli, TinySweepWritesCsvAndJson) {
  const fs::path dir = scratch_dir("tiny");
  std::ofstream(dir / "sweep.json") << R"({"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[1, 1], [-1, 2]]}})";
  ASSERT_EQ(run_cli("sweep --threads 2 --output-csv '" + (dir / "p.csv").string() + "' --output-json '" +
                        (dir / "p.json").string() + "' '" + (dir / "sweep.json").string() + "'",
                    dir),
            0)
      << slurp_file(dir / "stderr");
  const std::string csv = slurp_file(dir / "p.csv");
  EXPECT_EQ(csv.rfind("index,mass_ratio,target_x_m", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const Json out = parse_json(slurp_file(dir / "p.json"));
  EXPECT_EQ(out["points"].size(), 2u);
  EXPECT_EQ(out["aggregates"]["overall"]["points"], 2);
  EXPECT_NE(slurp_file(dir / "stdout").find("points: 2 of 2 done"), std::string::npos);
  fs::remove_all(dir);
}

TEST(JsonSweepCli, TinyStudyRuns) {
  const fs::path dir = scratch_dir("study");
  ASSERT_EQ(run_cli("study --output-csv '" + (dir / "e.csv").string() + "' --output-json '" +
                        (dir / "r.json").string() + "' '" + FLOATARM_EXAMPLES_DIR + "/studies/tiny-study.json'",
                    dir),
            0)
      << slurp_file(dir / "stderr");
  const Json out = parse_json(slurp_file(dir / "r.json"));
  EXPECT_TRUE(out["result"].is_string());
  EXPECT_TRUE(out["best"].is_object());
  EXPECT_EQ(out["coefficients"].size(), 2u);
  EXPECT_EQ(slurp_file(dir / "e.csv").rfind("index,phase,a0,a1,objective", 0), 0u);
  fs::remove_all(dir);
}

TEST(JsonSweepCli, TinyStudyWritesTheRefitReport) {
  const fs::path dir = scratch_dir("report");
  const std::string report = (dir / "refit.md").string();
  ASSERT_EQ(run_cli("study --report '" + report + "' '" + FLOATARM_EXAMPLES_DIR + "/studies/tiny-study.json'", dir), 0)
      << slurp_file(dir / "stderr");
  const std::string md = slurp_file(report);
  EXPECT_EQ(md.rfind("# The heuristic refitted\n", 0), 0u);
  EXPECT_NE(md.find("Generated by `floatarm study --report " + report + " "), std::string::npos);
  EXPECT_NE(md.find("| training | fitted | "), std::string::npos);
  EXPECT_NE(md.find("| validation | fitted | "), std::string::npos);
  EXPECT_NE(md.find("## Reading\n"), std::string::npos);
  EXPECT_NE(slurp_file(dir / "stderr").find("wrote " + report), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace floatarm::server::codec
