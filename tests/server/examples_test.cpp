// The examples in examples/ decode, and the paper model written out in full
// is exactly the paper's system.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/server/codec/json_dynamics.hpp"
#include "floatarm/server/codec/json_model.hpp"
#include "floatarm/server/codec/json_open_loop.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "spec_compare.hpp"

namespace floatarm::server::codec {
namespace {

Json read_example(const std::string& name) {
  std::ifstream in(std::filesystem::path(FLOATARM_EXAMPLES_DIR) / name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  std::ostringstream text;
  text << in.rdbuf();
  return parse_json(text.str());
}

TEST(Examples, PaperModelIsThePaperSystem) {
  server::testing::expect_spec_eq(model_spec_from_json(read_example("paper-model.json")),
                                  core::paper_model_spec(core::kPaperMassRatio), 0.0);
}

TEST(Examples, DynamicsStatesDecode) {
  const DynamicsInput input = dynamics_input_from_json(read_example("dynamics-states.json"));
  EXPECT_GE(input.states.size(), 2u);
}

TEST(Examples, OpenLoopDecodes) {
  const OpenLoopInput input = open_loop_input_from_json(read_example("open-loop.json"));
  EXPECT_EQ(input.spec.duration_s, 30.0);
  EXPECT_GE(input.spec.torque_profile.size(), 2u);
  EXPECT_EQ(input.spec.q0, core::paper_initial_configuration(input.model.model));
}

}  // namespace
}  // namespace floatarm::server::codec
