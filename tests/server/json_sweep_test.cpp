// The sweep codec: round trips, a catalogue of bad specs each with its exact
// field path, and a tiny end-to-end run through the codec.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace floatarm::server::codec
