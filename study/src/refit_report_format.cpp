#include <algorithm>
#include <cmath>
#include <cstring>
#include <variant>

#include "floatarm/study/sweep_grid.hpp"
#include "refit_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

std::string describe_values(const Values& values) {
  if (const auto* list = std::get_if<ValueList>(&values)) {
    std::string text;
    for (double v : *list) text += (text.empty() ? "" : ", ") + fmt(v, "%g");
    return "{" + text + "}";
  }
  if (const auto* r = std::get_if<StepRange>(&values)) {
    return fmt(r->from, "%g") + " to " + fmt(r->to, "%g") + " step " + fmt(r->step, "%g");
  }
  if (const auto* r = std::get_if<CountRange>(&values)) {
    return fmt(r->from, "%g") + " to " + fmt(r->to, "%g") + ", " + std::to_string(r->count) +
           (r->log ? " values, geometric" : " values");
  }
  return "?";
}

}  // namespace

// ---- formatting ------------------------------------------------------------

std::string cm(double metres, const char* pattern) { return fmt(100.0 * metres, pattern); }

// "−12.3 %" (a typographic minus, as the other reports print it).
std::string change(double from, double to) {
  if (!std::isfinite(from) || !std::isfinite(to) || from == 0.0) return "–";
  const double percent = 100.0 * (to - from) / std::fabs(from);
  std::string text = fmt(std::fabs(percent), "%.1f") + " %";
  if (percent < -0.05) return "−" + text;
  if (percent > 0.05) return "+" + text;
  return "±0 %";
}

double relative_gain(double paper, double fitted) {
  if (!std::isfinite(paper) || !std::isfinite(fitted) || paper == 0.0) return kNaN;
  return (paper - fitted) / std::fabs(paper);
}

std::string share(const GroupAggregate& g) {
  return std::to_string(g.reached) + " / " + std::to_string(g.points) + " (" + fmt(100.0 * g.share_reached, "%.0f") +
         " %)";
}

std::string name(Coefficient c) { return std::string(to_string(c)); }

std::string describe_grid(const SweepSpec& sweep) {
  const SweepGrid grid(sweep);
  std::string text = std::to_string(grid.size()) + (grid.size() == 1 ? " scenario" : " scenarios") + ": mass ratios ";
  const RandomSampler* random = sweep.axes.random ? &*sweep.axes.random : nullptr;
  if (random != nullptr && random->mass_ratios) {
    text += "random in [" + fmt(random->mass_ratios->from, "%g") + ", " + fmt(random->mass_ratios->to, "%g") +
            (random->mass_ratios->log ? "] (log-uniform)" : "]");
  } else {
    text += grid.mass_ratios().empty() ? "(the base model's)" : describe_values(*sweep.axes.mass_ratios);
  }
  if (random != nullptr) {
    text += " × " + std::to_string(random->count) + " random points (seed " + std::to_string(random->seed) + ")";
    if (random->targets) text += ", targets at " + fmt(grid.random()->r_min_m(), "%.3g") + " m <= r <= " +
                                 fmt(grid.random()->r_max_m(), "%.3g") + " m from the first joint";
    if (random->joint_offsets) text += ", joint offsets in [" + fmt(random->joint_offsets->from, "%g") + ", " +
                                       fmt(random->joint_offsets->to, "%g") + "]";
  }
  if (sweep.axes.targets) {
    if (const auto* g = std::get_if<TargetGrid>(&*sweep.axes.targets)) {
      text += " × targets x " + describe_values(g->x_m) + " m, y " + describe_values(g->y_m) + " m";
    } else {
      text += " × " + std::to_string(grid.targets().size()) + " listed targets";
    }
  }
  if (sweep.axes.schedules) text += " × " + std::to_string(sweep.axes.schedules->size()) + " schedules";
  for (const FieldAxis& f : sweep.axes.fields) text += " × " + f.path + " " + describe_values(f.values);
  return text;
}

const AxisAggregate* mass_ratio_axis(const SweepAggregates& a) {
  for (const AxisAggregate& axis : a.axes) {
    if (axis.kind == AxisKind::MassRatio) return &axis;
  }
  return nullptr;
}

std::vector<double> sorted_unique(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace floatarm::study::detail
