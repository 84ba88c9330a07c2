// The states of the one lifecycle, and the store's clock.
#include <array>
#include <chrono>

#include "floatarm/server/store/rows.hpp"

namespace floatarm::server::store {
namespace {
constexpr std::array<std::string_view, 5> kStateNames = {"queued", "running", "succeeded",
                                                         "failed", "cancelled"};
}  // namespace

std::string_view to_string(State state) { return kStateNames.at(static_cast<std::size_t>(state)); }

std::optional<State> state_from_string(std::string_view text) {
  for (std::size_t i = 0; i < kStateNames.size(); ++i) {
    if (kStateNames[i] == text) return static_cast<State>(i);
  }
  return std::nullopt;
}

bool is_final(State state) {
  return state == State::Succeeded || state == State::Failed || state == State::Cancelled;
}

TimeMs now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

}  // namespace floatarm::server::store
