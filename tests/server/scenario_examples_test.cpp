// Every scenario in examples/scenarios/ decodes and runs, and the ones named
// after a paper case behave as that case does in the paper.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {
namespace {

namespace fs = std::filesystem;

core::ScenarioSpec read_scenario(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return scenario_from_json(parse_json(text.str()));
}

fs::path scenarios_dir() { return fs::path(FLOATARM_EXAMPLES_DIR) / "scenarios"; }

TEST(ScenarioExamples, EveryExampleDecodes) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scenarios_dir())) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_NO_THROW(read_scenario(entry.path())) << entry.path().filename();
    ++count;
  }
  EXPECT_GE(count, 10);
}

TEST(ScenarioExamples, TheUnreachableCellStopsAsUnreachable) {
  const core::ScenarioResult r = core::run_scenario(read_scenario(scenarios_dir() / "table-2-rm3-unreachable.json"));
  EXPECT_EQ(r.termination, core::Termination::Unreachable);
}

TEST(ScenarioExamples, UpdatingBeatsNoUpdateAndEarlyBeatsLate) {
  auto first_error = [](const char* name) {
    return core::run_scenario(read_scenario(scenarios_dir() / name)).movements.at(0).error_m;
  };
  const double none = first_error("section-8-2-none.json");
  const double single = first_error("section-8-2-single-80.json");
  const double from_80 = first_error("section-8-2-every-2.5-from-80.json");
  const double from_60 = first_error("section-8-2-every-2.5-from-60.json");
  EXPECT_GT(none, 1.0);          // the paper: about 190 cm without updates
  EXPECT_LT(single, none);
  EXPECT_LT(from_80, single);
  EXPECT_LT(from_60, from_80);   // §8.2: earlier multiple updating gives less error
  EXPECT_LT(from_60, 0.2 * none);
}

}  // namespace
}  // namespace floatarm::server::codec
