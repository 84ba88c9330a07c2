#pragma once
// What every fuzz target shares (docs/fuzzing.md). A target decodes the
// fuzzer's bytes; the codec's documented refusals (ParseError for text that is
// not JSON, core::SpecError naming a field) are fine, anything else thrown is a
// finding. What decodes is encoded, decoded again and encoded again, and the
// two encodings must be the same document: decode(encode(s)) == s, checked on
// the text, as nlohmann/json's own fuzzers check parse(dump(j)) == j.
// A finding prints what went wrong and aborts, which libFuzzer reports as a
// crash and saves the input.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/parse_error.hpp"

namespace floatarm::fuzz {

// The fuzzer's bytes as the text a decoder reads.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Prints "finding: <what>: <detail>" to stderr and aborts.
[[noreturn]] void finding(std::string_view what, std::string_view detail);

// The decoded value, or nullopt when the decoder refused the input the way it
// documents (ParseError, core::SpecError); any other exception is a finding.
template <class Decode>
auto accepted(Decode&& decode) -> std::optional<decltype(decode())> {
  try {
    return decode();
  } catch (const server::codec::ParseError&) {
    return std::nullopt;
  } catch (const core::SpecError&) {
    return std::nullopt;
  } catch (const std::exception& e) {
    finding("the decoder threw an undocumented exception", e.what());
  } catch (...) {
    finding("the decoder threw an undocumented exception", "(not a std::exception)");
  }
}

// The value; here every exception is a finding (`what` says what was being
// done), as when the decoder refuses what its own encoder wrote.
template <class Run>
auto must_succeed(std::string_view what, Run&& run) -> decltype(run()) {
  try {
    return run();
  } catch (const std::exception& e) {
    finding(what, e.what());
  } catch (...) {
    finding(what, "(not a std::exception)");
  }
}

// The members whose numbers may differ by rounding between two encodings: a
// rotation passes through a matrix and back to a quaternion, a spatial base's
// quaternion is normalised again (within 1e-15 of each other). Every other
// number must be bit-equal.
inline constexpr std::initializer_list<std::string_view> kExactExceptRotations = {"rotation"};

// `first` and `second` (JSON texts) must be the same document: the same
// members in the same order, the same strings, the same numbers of the same
// JSON type (within 1e-15 under the members named in `approximate`). A
// difference is a finding naming its path.
void require_same_document(std::string_view first, std::string_view second,
                           std::initializer_list<std::string_view> approximate =
                               kExactExceptRotations);

// The round-trip property of one decoder: `decode(text)`; if it accepts,
// first = encode(s), second = encode(redecode(first)), and first and second
// must be the same document. `redecode` reads the encoded (stored) form, which
// is `decode` itself for most documents.
template <class Decode, class Encode, class Redecode>
void check_round_trip(std::string_view text, Decode&& decode, Encode&& encode,
                      Redecode&& redecode,
                      std::initializer_list<std::string_view> approximate = kExactExceptRotations) {
  const auto spec = accepted([&] { return decode(text); });
  if (!spec) return;
  const std::string first = must_succeed("encoding what was decoded", [&] { return encode(*spec); });
  const auto again =
      must_succeed("decoding what was encoded", [&] { return redecode(std::string_view(first)); });
  const std::string second = must_succeed("encoding it again", [&] { return encode(again); });
  require_same_document(first, second, approximate);
}

}  // namespace floatarm::fuzz
