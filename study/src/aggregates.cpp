#include "floatarm/study/aggregates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "floatarm/study/field_registry.hpp"
#include "floatarm/study/statistics.hpp"

namespace floatarm::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

// Mean summed in sorted order (independent of the order points arrive in).
std::string value_label(const SweepGrid& grid, std::size_t axis, std::uint64_t c) {
  const AxisInfo& info = grid.axes()[axis];
  switch (info.kind) {
    case AxisKind::MassRatio:
      return number(grid.mass_ratios()[c]);
    case AxisKind::Target: {
      const core::Vec3& t = grid.targets()[c];
      std::ostringstream out;  // not string concatenation: GCC 12 warns falsely (-Wrestrict)
      out.precision(12);
      out << '(' << t.x() << ", " << t.y();
      if (t.z() != 0.0) out << ", " << t.z();
      out << ") m";
      return out.str();
    }
    case AxisKind::Random:
      return "random point " + std::to_string(c);
    case AxisKind::Schedule:
      return "schedules[" + std::to_string(c) + "] (" +
             schedule_kind_name(static_cast<int>((*grid.spec().axes.schedules)[c].index())) + ")";
    case AxisKind::Field: {
      const int first = grid.axis_position(AxisKind::Field);
      return number(grid.field_values()[axis - static_cast<std::size_t>(first)][c]);
    }
  }
  return "?";
}

double axis_value(const SweepGrid& grid, std::size_t axis, std::uint64_t c) {
  const AxisInfo& info = grid.axes()[axis];
  if (info.kind == AxisKind::MassRatio) return grid.mass_ratios()[c];
  if (info.kind == AxisKind::Field) {
    const int first = grid.axis_position(AxisKind::Field);
    return grid.field_values()[axis - static_cast<std::size_t>(first)][c];
  }
  return kNaN;
}

TargetTable make_table(const SweepGrid& grid, const std::vector<const PointResult*>& points,
                       int target_axis) {
  TargetTable table;
  const SweepPoint& first = points.front()->point;
  for (std::size_t k = 0; k < grid.axes().size(); ++k) {
    if (static_cast<int>(k) == target_axis) continue;
    table.slice.push_back(first.coordinates[k]);
    table.label += (table.label.empty() ? "" : ", ") + grid.axes()[k].name + " = " +
                   value_label(grid, k, first.coordinates[k]);
  }
  table.mass_ratio = first.mass_ratio;
  for (const PointResult* p : points) {
    table.x_m.push_back(p->point.target_m.x());
    table.y_m.push_back(p->point.target_m.y());
  }
  for (std::vector<double>* axis : {&table.x_m, &table.y_m}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  table.cells.resize(table.x_m.size() * table.y_m.size());
  for (const PointResult* p : points) {
    const auto ix = std::lower_bound(table.x_m.begin(), table.x_m.end(), p->point.target_m.x()) -
                    table.x_m.begin();
    const auto iy = std::lower_bound(table.y_m.begin(), table.y_m.end(), p->point.target_m.y()) -
                    table.y_m.begin();
    TableCell& cell =
        table.cells[static_cast<std::size_t>(iy) * table.x_m.size() + static_cast<std::size_t>(ix)];
    if (cell.present && cell.point_index < p->point.index) continue;  // keep the first (z differs)
    cell.present = true;
    cell.point_index = p->point.index;
    cell.failed = p->failed;
    cell.error = p->error;
    cell.errors_cm = p->failed ? std::vector<double>{} : p->result.errors_cm();
    cell.termination = p->result.termination;
  }
  return table;
}

}  // namespace

GroupAggregate aggregate_group(const std::vector<const PointResult*>& points) {
  GroupAggregate g;
  std::vector<double> first, final, servos, updates, energy;
  for (const PointResult* p : points) {
    ++g.points;
    if (p->failed) {
      ++g.failed;
      continue;
    }
    const core::ScenarioResult& r = p->result;
    if (r.termination == core::Termination::Reached) ++g.reached;
    if (!r.movements.empty() && std::isfinite(r.movements.front().error_m)) {
      first.push_back(r.movements.front().error_m);
    }
    if (std::isfinite(r.final_error_m)) final.push_back(r.final_error_m);
    servos.push_back(r.servos());
    updates.push_back(r.num_updates);
    energy.push_back(r.energy_J);
  }
  g.share_reached =
      g.points > 0 ? static_cast<double>(g.reached) / static_cast<double>(g.points) : kNaN;
  g.first_error_m = summarize(std::move(first));
  g.final_error_m = summarize(std::move(final));
  g.mean_servos = mean(std::move(servos));
  g.mean_num_updates = mean(std::move(updates));
  g.mean_energy_J = mean(std::move(energy));
  return g;
}

SweepAggregates aggregate(const SweepGrid& grid, const std::vector<PointResult>& points) {
  SweepAggregates out;
  std::vector<const PointResult*> all;
  all.reserve(points.size());
  for (const PointResult& p : points) all.push_back(&p);
  std::sort(all.begin(), all.end(), [](const PointResult* a, const PointResult* b) {
    return a->point.index < b->point.index;
  });
  out.overall = aggregate_group(all);

  for (std::size_t k = 0; k < grid.axes().size(); ++k) {
    // A random axis' every value is one point: its groups would only repeat the points.
    if (grid.axes()[k].kind == AxisKind::Random) continue;
    AxisAggregate axis;
    axis.kind = grid.axes()[k].kind;
    axis.axis = grid.axes()[k].name;
    std::map<std::uint64_t, std::vector<const PointResult*>> groups;
    for (const PointResult* p : all) groups[p->point.coordinates[k]].push_back(p);
    for (const auto& [c, members] : groups) {
      axis.values.push_back(
          {c, value_label(grid, k, c), axis_value(grid, k, c), aggregate_group(members)});
    }
    out.axes.push_back(std::move(axis));
  }

  // Tables: one per slice of the non-target axes, in order of first appearance. Random
  // targets sit on no grid, so a sweep with a random axis has none.
  if (grid.axis_position(AxisKind::Random) >= 0) return out;
  const int target_axis = grid.axis_position(AxisKind::Target);
  std::vector<std::vector<std::uint64_t>> slice_order;
  std::map<std::vector<std::uint64_t>, std::vector<const PointResult*>> slices;
  for (const PointResult* p : all) {
    std::vector<std::uint64_t> slice;
    for (std::size_t k = 0; k < p->point.coordinates.size(); ++k) {
      if (static_cast<int>(k) != target_axis) slice.push_back(p->point.coordinates[k]);
    }
    auto [it, inserted] = slices.try_emplace(slice);
    if (inserted) slice_order.push_back(slice);
    it->second.push_back(p);
  }
  for (const auto& slice : slice_order)
    out.tables.push_back(make_table(grid, slices[slice], target_axis));
  return out;
}

}  // namespace floatarm::study
