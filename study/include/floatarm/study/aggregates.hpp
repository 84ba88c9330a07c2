#pragma once
// Aggregates of a sweep's results (issue 4 §1): overall and per value of each
// axis, the error after the first movement and the final error (mean, median,
// p90, max), the share of points that reached the tolerance, mean servos, NUM_u
// and EN_j; and the paper's table form (Tables I–III): per slice of the
// non-target axes (e.g. per mass ratio) a target grid whose cells hold the
// error after each movement in cm and the termination.
//
// Failed points (the run threw) count in `points` and `failed`, never as
// reached, and are left out of every other statistic. The first-movement error
// is over points whose first movement completed (error_m finite); the final error
// over points with a finite final error; servos, NUM_u and EN_j over every
// point that ran.

#include <cstdint>
#include <string>
#include <vector>

#include "floatarm/study/statistics.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::study {

struct GroupAggregate {
  std::uint64_t points = 0;
  std::uint64_t failed = 0;
  std::uint64_t reached = 0;
  double share_reached = 0.0;  // reached / points (NaN for an empty group)
  Summary first_error_m;       // ACC_e after movement 1
  Summary final_error_m;
  double mean_servos = 0.0;
  double mean_num_updates = 0.0;  // NUM_u
  double mean_energy_J = 0.0;     // EN_j
};

struct AxisValueAggregate {
  std::uint64_t coordinate = 0;  // index of the value on its axis
  std::string label;             // "3", "(-2, 1) m", "schedules[1] (fixed)", "0.5"
  double value = 0.0;            // the mass ratio or field value; NaN for targets and schedules
  GroupAggregate aggregate;
};

struct AxisAggregate {
  AxisKind kind = AxisKind::Field;
  std::string axis;  // AxisInfo::name
  std::vector<AxisValueAggregate> values;
};

struct TableCell {
  bool present = false;  // a point of this slice has this target
  std::uint64_t point_index = 0;
  bool failed = false;
  std::string error;
  std::vector<double> errors_cm;  // after each completed movement (ScenarioResult::errors_cm)
  core::Termination termination = core::Termination::Reached;
};

// One target grid: x and y are the distinct target coordinates of the slice, ascending.
struct TargetTable {
  std::vector<std::uint64_t> slice;  // coordinates of the non-target axes, grid axis order
  std::string label;                 // "mass_ratios = 3, schedules[0] (heuristic)"
  double mass_ratio = 0.0;
  std::vector<double> x_m;
  std::vector<double> y_m;
  std::vector<TableCell> cells;  // row-major: cells[iy * x_m.size() + ix]

  const TableCell& cell(std::size_t ix, std::size_t iy) const {
    return cells[iy * x_m.size() + ix];
  }
};

struct SweepAggregates {
  GroupAggregate overall;
  std::vector<AxisAggregate> axes;  // one per grid axis but a random one (one point per value)
  std::vector<TargetTable> tables;  // in order of first appearance of the slice; none with a random axis
};

// Any subset of the grid's points, in any order (a cancelled sweep aggregates what it has).
GroupAggregate aggregate_group(const std::vector<const PointResult*>& points);
SweepAggregates aggregate(const SweepGrid& grid, const std::vector<PointResult>& points);

}  // namespace floatarm::study
