// The `floatarm` executable run as a subprocess: exit codes, the one-line
// error on stderr, and outputs whose numbers agree with the core run here.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/server/codec/json_dynamics.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("floatarm_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Runs `floatarm args...`; each argument is passed to the shell quoted.
  CliRun run(std::initializer_list<std::string> args) {
    std::string command = quoted(FLOATARM_CLI_PATH);
    for (const std::string& arg : args) command.append(" ").append(quoted(arg));
    command +=
        " > " + quoted((dir_ / "stdout").string()) + " 2> " + quoted((dir_ / "stderr").string());
    const int status = std::system(command.c_str());
    CliRun result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = slurp(dir_ / "stdout");
    result.err = slurp(dir_ / "stderr");
    return result;
  }

  fs::path dir_;
};

constexpr const char* kPaperDynamics = R"({
  "model": {"paper": {"mass_ratio": 3}},
  "states": [
    {},
    {"q": [0.1, -0.9, 0.2, 0.5, -1.2], "v": [0.01, -0.02, 0.03, 0.4, -0.5],
     "joint_torque": [30, -12]}
  ]
})";

TEST_F(Cli, HelpAndVersion) {
  const CliRun help = run({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("dynamics"), std::string::npos);
  EXPECT_NE(help.out.find("simulate"), std::string::npos);
  EXPECT_TRUE(help.err.empty());
  const CliRun version = run({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(version.out.starts_with("floatarm ")) << version.out;
  for (const char* command : {"dynamics", "simulate"}) {
    const CliRun sub = run({command, "--help"});
    EXPECT_EQ(sub.exit_code, 0) << command;
    EXPECT_NE(sub.out.find(std::string("usage: floatarm ") + command), std::string::npos);
    EXPECT_NE(sub.out.find("--output"), std::string::npos);
  }
}

// The study's help lists the coefficients and algorithms of the study tables.
TEST_F(Cli, StudyHelpListsTheCoefficientsAndAlgorithms) {
  const CliRun help = run({"study", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* row : {"  a0            55  [20, 65] %", "  k1         0.002  [-0.002, 0.002] 1/%",
                          "  t_last        96  [80, 100] %", "  divisor       20  [5, 60] "}) {
    EXPECT_NE(help.out.find(row), std::string::npos) << row << "\n" << help.out;
  }
  for (const char* row : {"  BOBYQA      local, 2+ coefficients", "  COBYLA      local ",
                          "  DIRECT_L    global ", "  MLSL        global, stochastic"}) {
    EXPECT_NE(help.out.find(row), std::string::npos) << row << "\n" << help.out;
  }
  for (const char* name : {"a1", "a2", "k0", "c0", "c1", "SBPLX", "NEWUOA", "NELDERMEAD", "PRAXIS",
                           "CRS2_LM", "ISRES", "ESCH"}) {
    EXPECT_NE(help.out.find(std::string("\n  ") + name + " "), std::string::npos) << name;
  }
}

// `bound`: the example's cost without running it, a tiny bound run whose
// output holds every mass ratio, and a bad document refused naming its field.
TEST_F(Cli, BoundShowsItsCostRunsAndNamesABadField) {
  const CliRun cost = run({"bound", "--cost", std::string(FLOATARM_EXAMPLES_DIR) + "/studies/schedule-bound.json"});
  EXPECT_EQ(cost.exit_code, 0) << cost.err;
  EXPECT_NE(cost.out.find("scenario runs: at most "), std::string::npos) << cost.out;

  const fs::path spec = write("bound.json", R"({
    "grid": {"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
             "axes": {"mass_ratios": [3, 25], "targets": [[0, 1.5], [1, 1]]}},
    "num_updates": [2], "fit_family": false, "maxeval": 8, "threads": 2})");
  const CliRun ran = run({"bound", "--output-json", (dir_ / "bound-out.json").string(), spec.string()});
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  EXPECT_NE(ran.out.find("R_M = 3 (2 scenarios"), std::string::npos) << ran.out;
  EXPECT_NE(ran.out.find("R_M = 25 (2 scenarios"), std::string::npos) << ran.out;
  const Json out = parse_json(slurp(dir_ / "bound-out.json"));
  ASSERT_EQ(out.at("scenarios").size(), 4u);
  for (const Json& scenario : out.at("scenarios")) {
    EXPECT_GE(scenario.at("compared").at(0).at("regret_m").get<double>(), 0.0);
    EXPECT_FALSE(scenario.contains("family"));
  }
  EXPECT_EQ(out.at("spec").at("num_updates"), Json::array({2}));

  const fs::path bad = write("bad.json", R"({"grid": {}, "num_updates": [2, 0]})");
  const CliRun refused = run({"bound", bad.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("num_updates[1]"), std::string::npos) << refused.err;
  const fs::path unknown = write("unknown.json", R"({"grid": {"axes": {"mass_ratio": [3]}}})");
  const CliRun typo = run({"bound", unknown.string()});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("grid.axes.mass_ratio"), std::string::npos) << typo.err;
}

// `study --report` on a study with pareto writes the retune report and the
// front's drawing beside it; on a single-objective study the refit report;
// the retune report's budget options without pareto are refused.
TEST_F(Cli, StudyReportIsTheRetuneReportForAParetoStudy) {
  const std::string grids = R"(
    "training": {"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
                 "axes": {"mass_ratios": [3, 25], "targets": [[0, 1], [-1, -1]]}},
    "validation": {"base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
                   "axes": {"targets": [[0.5, 0.5]]}},
    "coefficients": {"a0": {}, "k0": {}}, "threads": 2,)";
  const fs::path retune = write("tiny-retune.json", "{" + grids + R"(
    "optimizer": {"algorithm": "COBYLA", "maxeval": 4},
    "constraints": [{"metric": "min_c_f_percent", "at_least": 1}],
    "pareto": {"objectives": ["first_error_mean_m", "mean_energy_J"], "divisions": 2}})");
  const fs::path report = dir_ / "tiny-report.md";
  const CliRun ran = run({"study", "--report", report.string(), "--report-compare", "COBYLA,SBPLX",
                          "--report-morris", "2", "--report-bound-targets", "1", "--report-bound-maxeval", "2",
                          retune.string()});
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  const std::string md = slurp(report);
  EXPECT_TRUE(md.starts_with("# The heuristic retuned\n")) << md;
  for (const char* section : {"\n## 1. Optimisers compared\n", "\n## 5. Sensitivity\n", "\n## 7. Recommendation\n"}) {
    EXPECT_NE(md.find(section), std::string::npos) << section;
  }
  EXPECT_NE(md.find("Generated by `floatarm study --report " + report.string() + " " + retune.string() + "`"),
            std::string::npos);
  EXPECT_NE(md.find("](tiny-front.svg)"), std::string::npos);
  EXPECT_NE(md.find("\n| COBYLA | "), std::string::npos);
  EXPECT_NE(md.find("\n| SBPLX | "), std::string::npos);
  EXPECT_EQ(md.find("\n| BOBYQA | "), std::string::npos);  // --report-compare replaced the default list
  EXPECT_NE(md.find("r = 2 trajectories"), std::string::npos);
  const std::string svg = slurp(dir_ / "tiny-front.svg");
  EXPECT_TRUE(svg.starts_with("<svg ")) << svg;
  EXPECT_NE(svg.find("class=\"paper\""), std::string::npos);

  const fs::path single = write("tiny-single.json", "{" + grids + R"(
    "optimizer": {"algorithm": "BOBYQA", "maxeval": 5}})");
  const fs::path refit = dir_ / "single-report.md";
  const CliRun refitted = run({"study", "--report", refit.string(), single.string()});
  ASSERT_EQ(refitted.exit_code, 0) << refitted.err;
  EXPECT_TRUE(slurp(refit).starts_with("# The heuristic refitted\n"));
  EXPECT_FALSE(fs::exists(dir_ / "single-front.svg"));

  const CliRun refused = run({"study", "--report", refit.string(), "--report-morris", "2", single.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--report-morris"), std::string::npos) << refused.err;
  const CliRun bad = run({"study", "--report", report.string(), "--report-morris", "x", retune.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--report-morris: must be an integer"), std::string::npos) << bad.err;
}

TEST_F(Cli, UsageErrorsExitTwoWithUsageOnStderr) {
  for (const CliRun& r :
       {run({}), run({"frobnicate"}), run({"--bogus"}), run({"dynamics", "--bogus", "x.json"}),
        run({"dynamics"}), run({"dynamics", "a.json", "b.json"}), run({"simulate", "--output"}),
        run({"simulate", "--csv", "--json", "x.json"})}) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(r.err.starts_with("error: ")) << r.err;
    EXPECT_NE(r.err.find("usage: floatarm"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST_F(Cli, UnreadableFile) {
  const CliRun r = run({"dynamics", (dir_ / "missing.json").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.err.starts_with("error: cannot read ")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(Cli, MalformedJsonNamesTheBytePosition) {
  const fs::path input = write("bad.json", "{\"model\": {\"paper\": {}},\n \"states\": [}");
  const CliRun r = run({"dynamics", input.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("malformed JSON at byte 38 (line 2, column 13)"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(Cli, SpecErrorIsOneLineWithThePath) {
  const fs::path input = write("mass.json", R"({"model": {"links": [{"body": {"mass_kg": 0}}]},
                                                "states": [{}]})");
  for (const char* command : {"dynamics", "simulate"}) {
    const CliRun r = run({command, input.string()});
    EXPECT_EQ(r.exit_code, 2);
    // The model is decoded first, so simulate reports it before the unknown "states".
    EXPECT_EQ(r.err, "error: model.links[0].body.mass_kg: must be > 0\n");
    EXPECT_TRUE(r.out.empty());
  }
}

TEST_F(Cli, DocumentErrors) {
  const CliRun array = run({"dynamics", write("a.json", "[]").string()});
  EXPECT_EQ(array.exit_code, 2);
  EXPECT_EQ(array.err, "error: input: must be an object, not an array\n");
  const CliRun typo =
      run({"simulate", write("t.json", R"({"model": {"paper": {}}, "duraton_s": 1})").string()});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.err, "error: duraton_s: unknown field\n");
}

TEST_F(Cli, DynamicsAgreesWithTheCore) {
  const fs::path input = write("states.json", kPaperDynamics);
  const CliRun r = run({"dynamics", "--mass-matrix", input.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  const Json out = parse_json(r.out);

  const DynamicsInput in = dynamics_input_from_json(parse_json(kPaperDynamics));
  const core::RobotModel& model = in.model.model;
  core::Workspace ws(model);
  EXPECT_EQ(out["nq"], model.nq());
  EXPECT_EQ(out["nv"], model.nv());
  ASSERT_EQ(out["states"].size(), in.states.size());
  for (std::size_t i = 0; i < in.states.size(); ++i) {
    const State& s = in.states[i];
    const Json& o = out["states"][i];
    const core::VecX vdot = core::forward_dynamics(model, ws, s.q, s.v, s.joint_torque);
    ASSERT_EQ(o["acceleration"].size(), static_cast<std::size_t>(model.nv()));
    for (int k = 0; k < model.nv(); ++k) {
      EXPECT_EQ(o["acceleration"][k].get<double>(), vdot(k)) << "state " << i << " k " << k;
    }
    const core::MatX M = core::mass_matrix(model, ws, s.q);
    ASSERT_EQ(o["mass_matrix"].size(), static_cast<std::size_t>(model.nv()));
    for (int r2 = 0; r2 < model.nv(); ++r2) {
      for (int c = 0; c < model.nv(); ++c)
        EXPECT_EQ(o["mass_matrix"][r2][c].get<double>(), M(r2, c));
    }
    const core::VecX N = core::bias_forces(model, ws, s.q, s.v);
    for (int k = 0; k < model.nv(); ++k) EXPECT_EQ(o["bias"][k].get<double>(), N(k));
    EXPECT_EQ(o["kinetic_energy_J"].get<double>(), core::kinetic_energy(model, ws, s.q, s.v));
    const core::Momentum p = core::momentum(model, ws, s.q, s.v);
    EXPECT_EQ(o["momentum"]["angular_kgm2_s"][2].get<double>(), p.angular.z());
    EXPECT_EQ(o["momentum"]["linear_kgm_s"][0].get<double>(), p.linear.x());
    const core::Vec3 ee = core::end_effector_position(model, s.q);
    const core::Vec3 com = core::center_of_mass(model, s.q);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(o["end_effector_m"][k].get<double>(), ee(k));
      EXPECT_EQ(o["center_of_mass_m"][k].get<double>(), com(k));
    }
  }
  // Without --mass-matrix the matrix is left out.
  const Json plain = parse_json(run({"dynamics", input.string()}).out);
  EXPECT_FALSE(plain["states"][0].contains("mass_matrix"));
  // The state at rest with zero torque does not accelerate.
  for (const Json& a : plain["states"][0]["acceleration"]) EXPECT_EQ(a.get<double>(), 0.0);
}

constexpr const char* kSimulation = R"({
  "model": {"paper": {}},
  "torque_profile": [{"time_s": 0, "torque": [40, -20]}, {"time_s": 0.3, "torque": [0, 0]}],
  "duration_s": 0.5, "control_period_s": 0.01, "sample_every": 10
})";

TEST_F(Cli, SimulateJson) {
  const CliRun r = run({"simulate", write("sim.json", kSimulation).string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json out = parse_json(r.out);
  EXPECT_EQ(out["status"], "completed");
  const Json& samples = out["samples"];
  ASSERT_EQ(samples.size(), 6u);  // t = 0, 0.1, ..., 0.5
  EXPECT_EQ(samples.back()["time_s"].get<double>(), 0.5);
  EXPECT_EQ(samples[0]["q"].size(), 5u);
  EXPECT_EQ(samples[2]["torque"], Json::array({40.0, -20.0}));
  EXPECT_EQ(samples[4]["torque"], Json::array({0.0, 0.0}));
  // Consistency of the output with itself: energy from rest equals the joint work.
  const double energy = samples.back()["kinetic_energy_J"].get<double>();
  EXPECT_GT(energy, 0.0);
  EXPECT_NEAR(energy, samples.back()["joint_work_J"].get<double>(), 1e-6 * energy);
}

TEST_F(Cli, SimulateCsvToFile) {
  const fs::path csv = dir_ / "out.csv";
  const CliRun r =
      run({"simulate", "--csv", "--output", csv.string(), write("sim.json", kSimulation).string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::istringstream in(slurp(csv));
  std::string header;
  std::getline(in, header);
  EXPECT_TRUE(header.starts_with("time_s,base_x_m,base_y_m,base_phi_rad,joint0_q_rad")) << header;
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 6);
  // --json gives the same as the default.
  const CliRun json = run({"simulate", "--json", (dir_ / "sim.json").string()});
  EXPECT_EQ(json.out, run({"simulate", (dir_ / "sim.json").string()}).out);
}

TEST_F(Cli, HelpCommand) {
  const CliRun help = run({"help", "simulate"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out, run({"simulate", "--help"}).out);
  const CliRun unknown = run({"help", "frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(unknown.err.starts_with("error: unknown command 'frobnicate'")) << unknown.err;
}

TEST_F(Cli, NumericalFailureExitsOne) {
  // Velocities this large overflow: the output is still written, the exit code is 1.
  const fs::path states = write("huge.json", R"({"model": {"paper": {}},
      "states": [{}, {"v": [1e300, 1e300, 1e300, 1e300, 1e300]}]})");
  const CliRun dynamics = run({"dynamics", states.string()});
  EXPECT_EQ(dynamics.exit_code, 1);
  EXPECT_TRUE(dynamics.err.starts_with("error: numerical failure: states[1]")) << dynamics.err;
  EXPECT_EQ(parse_json(dynamics.out)["states"].size(), 2u);
  const fs::path sim = write("huge-sim.json", R"({"model": {"paper": {}},
      "v0": [1e300, 1e300, 1e300, 1e300, 1e300], "duration_s": 0.1})");
  const CliRun simulate = run({"simulate", sim.string()});
  EXPECT_EQ(simulate.exit_code, 1);
  EXPECT_TRUE(simulate.err.starts_with("error: numerical failure")) << simulate.err;
  EXPECT_EQ(parse_json(simulate.out)["status"], "numerical_failure");
}

TEST_F(Cli, ReadsStandardInput) {
  const fs::path input = write("states.json", kPaperDynamics);
  const std::string command = quoted(FLOATARM_CLI_PATH) + " dynamics - < " +
                              quoted(input.string()) + " > " + quoted((dir_ / "o").string());
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(parse_json(slurp(dir_ / "o"))["states"].size(), 2u);
}

TEST_F(Cli, Examples) {
  const fs::path examples = FLOATARM_EXAMPLES_DIR;
  const CliRun dynamics = run({"dynamics", (examples / "dynamics-states.json").string()});
  EXPECT_EQ(dynamics.exit_code, 0) << dynamics.err;
  const CliRun simulate = run({"simulate", "--csv", (examples / "open-loop.json").string()});
  EXPECT_EQ(simulate.exit_code, 0) << simulate.err;
}

}  // namespace
}  // namespace floatarm::server::codec
