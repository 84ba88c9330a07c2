// codec::dynamics_input_from_json: the input of `floatarm dynamics`, a model
// and states. Property: refusals are ParseError or SpecError only, and the
// input written back ({"model": model_spec_to_json, "states": [state_to_json]})
// decodes to the same input. Joint axes and a spatial base's quaternion are
// normalised, rotations pass through a quaternion: those may differ by
// rounding.
#include <string>
#include <string_view>

#include "floatarm/server/codec/json_dynamics.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

namespace {

codec::DynamicsInput decode(std::string_view text) {
  return codec::dynamics_input_from_json(codec::parse_json(text));
}

std::string encode(const codec::DynamicsInput& input) {
  codec::Json states = codec::Json::array();
  for (const codec::State& state : input.states) states.push_back(codec::state_to_json(state));
  return codec::Json({{"model", codec::model_spec_to_json(input.model.model.spec())},
                      {"states", std::move(states)}})
      .dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(floatarm::fuzz::as_text(data, size), decode, encode, decode,
                                   {"rotation", "axis", "q"});
  return 0;
}
