#include "floatarm/server/codec/json_schedule.hpp"

#include <type_traits>

#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/study/coefficients.hpp"

namespace floatarm::server::codec {

core::NegativeShift negative_shift_from_json(const Json& value, const std::string& path) {
  return read_enum<core::NegativeShift>(
      value, path, {{"stretch", core::NegativeShift::Stretch}, {"shift_later", core::NegativeShift::ShiftLater}});
}

// Every coefficient by its name in the table, in the table's order (which is
// the order of the members the documents write and of the errors they report).
core::HeuristicCoefficients coefficients_from_json(const Json& value) {
  core::HeuristicCoefficients c;
  ObjectReader reader(value, "");
  for (const study::CoefficientInfo& info : study::kCoefficientTable) {
    reader.read_number(info.name, c.*info.member);
  }
  reader.finish();
  core::validate(c, "");
  return c;
}

Json coefficients_to_json(const core::HeuristicCoefficients& c) {
  Json out = Json::object();
  for (const study::CoefficientInfo& info : study::kCoefficientTable) {
    out[std::string(info.name)] = c.*info.member;
  }
  return out;
}

core::UpdateSchedule schedule_from_json(const Json& value) {
  ObjectReader reader(value, "");
  const core::UpdateSchedule type = read_enum<core::UpdateSchedule>(
      reader.require("type"), "type",
      {{"none", core::NoUpdates{}}, {"single", core::SingleUpdate{}}, {"fixed", core::FixedUpdates{}},
       {"heuristic", core::HeuristicUpdates{}}, {"explicit", core::ExplicitUpdates{}}});
  core::UpdateSchedule schedule = type;
  std::visit(
      [&](auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, core::SingleUpdate>) {
          reader.read_number("at_percent", s.at_percent);
        } else if constexpr (std::is_same_v<S, core::FixedUpdates>) {
          reader.read_number("start_percent", s.start_percent);
          reader.read_number("every_percent", s.every_percent);
          reader.read_number("until_percent", s.until_percent);
        } else if constexpr (std::is_same_v<S, core::HeuristicUpdates>) {
          if (const Json* c = reader.get("coefficients")) {
            s.coefficients = with_prefix("coefficients", [&] { return coefficients_from_json(*c); });
          }
          if (const Json* shift = reader.get("negative_shift")) {
            s.negative_shift = negative_shift_from_json(*shift, "negative_shift");
          }
        } else if constexpr (std::is_same_v<S, core::ExplicitUpdates>) {
          const core::VecX at = read_vector(reader.require("at_percent"), reader.path_of("at_percent"));
          s.at_percent.assign(at.data(), at.data() + at.size());
        }
      },
      schedule);
  reader.finish();
  core::validate(schedule, "");
  return schedule;
}

Json schedule_to_json(const core::UpdateSchedule& schedule) {
  return std::visit(
      [](const auto& s) -> Json {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, core::NoUpdates>) {
          return Json{{"type", "none"}};
        } else if constexpr (std::is_same_v<S, core::SingleUpdate>) {
          return Json{{"type", "single"}, {"at_percent", s.at_percent}};
        } else if constexpr (std::is_same_v<S, core::FixedUpdates>) {
          return Json{{"type", "fixed"},
                      {"start_percent", s.start_percent},
                      {"every_percent", s.every_percent},
                      {"until_percent", s.until_percent}};
        } else if constexpr (std::is_same_v<S, core::ExplicitUpdates>) {
          return Json{{"type", "explicit"}, {"at_percent", s.at_percent}};
        } else {
          return Json{{"type", "heuristic"},
                      {"coefficients", coefficients_to_json(s.coefficients)},
                      {"negative_shift",
                       s.negative_shift == core::NegativeShift::Stretch ? "stretch" : "shift_later"}};
        }
      },
      schedule);
}

}  // namespace floatarm::server::codec
