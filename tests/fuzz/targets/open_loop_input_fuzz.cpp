// codec::open_loop_input_from_json: the input of `floatarm simulate`, a model
// and the open-loop members (q0, v0, torque profile, durations, integrator).
// Property: refusals are ParseError or SpecError only, and the input written
// back ({"model": model_spec_to_json, <open_loop_spec_to_json's members>})
// decodes to the same input. Joint axes are normalised and rotations pass
// through a quaternion: those may differ by rounding.
#include <string>
#include <string_view>

#include "floatarm/server/codec/json_open_loop.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

namespace {

codec::OpenLoopInput decode(std::string_view text) {
  return codec::open_loop_input_from_json(codec::parse_json(text));
}

std::string encode(const codec::OpenLoopInput& input) {
  codec::Json document = {{"model", codec::model_spec_to_json(input.model.model.spec())}};
  const codec::Json members = codec::open_loop_spec_to_json(input.spec);
  for (const auto& [key, value] : members.items()) document[key] = value;
  return document.dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(floatarm::fuzz::as_text(data, size), decode, encode, decode,
                                   {"rotation", "axis"});
  return 0;
}
