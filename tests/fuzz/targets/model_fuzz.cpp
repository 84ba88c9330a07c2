// codec::load_model (the "model" of `floatarm dynamics` and `floatarm
// simulate`, and of every scenario): the structure, then the core's physics
// checks (RobotModel). Property: refusals are ParseError or SpecError only,
// and model_spec_to_json of the validated model decodes to the same model.
// The model normalises joint axes and rotations pass through a quaternion, so
// those may differ by rounding.
#include <string>
#include <string_view>

#include "floatarm/server/codec/json_model.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "fuzz_support.hpp"

namespace codec = floatarm::server::codec;

namespace {

floatarm::core::ModelSpec decode(std::string_view text) {
  return codec::load_model(codec::parse_json(text)).model.spec();
}

std::string encode(const floatarm::core::ModelSpec& spec) {
  return codec::model_spec_to_json(spec).dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floatarm::fuzz::check_round_trip(floatarm::fuzz::as_text(data, size), decode, encode, decode,
                                   {"rotation", "axis"});
  return 0;
}
