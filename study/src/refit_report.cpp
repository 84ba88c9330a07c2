#include "floatarm/study/refit_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <variant>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

CoefficientValues values_of(const std::vector<Coefficient>& names, const std::vector<double>& values) {
  CoefficientValues out;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) out.push_back({names[i], values[i]});
  return out;
}

std::vector<double> paper_values(const std::vector<Coefficient>& names) {
  std::vector<double> out;
  for (Coefficient c : names) out.push_back(paper_value(c));
  return out;
}

struct GridRun {
  SweepAggregates aggregates;
  ObjectiveValue objective;
  double min_delta_e = kNaN;
  double max_delta_e = kNaN;
  SequenceRegimes sequences;
  std::vector<std::pair<double, SequenceRegimes>> by_mass_ratio;  // ascending
};

core::NegativeShift negative_shift_of(const SweepSpec& sweep);
core::HeuristicCoefficients base_coefficients(const SweepSpec& sweep);

// The sequence the base schedule gives one first movement, and its edge cases.
void count_regime(SequenceRegimes& regimes, const core::HeuristicSequence& s) {
  ++regimes.first_movements;
  if (s.linear_fallback) ++regimes.linear_fallback;
  if (s.t_u_clamped) ++regimes.t_u_clamped;
  const std::vector<double>& t = s.times_percent;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] - t[i - 1] < 0.1) {
      ++regimes.bunched;
      break;
    }
  }
  if (!t.empty() && t.front() < s.t_u_percent - 1e-9) ++regimes.before_start;
}

GridRun run_grid(SweepSpec sweep, const CoefficientValues& values, const ObjectiveSpec& objective,
                 const SweepOptions& options) {
  apply_coefficients(sweep, values);
  const SweepGrid grid(std::move(sweep));
  SweepOptions o = options;
  o.indices.clear();
  o.keep_results = true;
  const SweepResult result = run_sweep(grid, o);
  GridRun run;
  run.aggregates = aggregate(grid, result.points);
  try {
    run.objective = grid_objective_value(objective, result.points);
  } catch (const std::exception&) {
    run.objective.value = kNaN;
  }
  const bool heuristic = std::holds_alternative<core::HeuristicUpdates>(grid.spec().base.schedule) &&
                         !grid.spec().axes.schedules;
  const core::HeuristicCoefficients coefficients = base_coefficients(grid.spec());
  const core::NegativeShift shift = negative_shift_of(grid.spec());
  for (const PointResult& p : result.points) {
    if (p.failed || p.result.movements.empty()) continue;
    const double d = p.result.movements.front().delta_e_percent;
    if (!std::isfinite(d)) continue;
    run.min_delta_e = std::isnan(run.min_delta_e) ? d : std::min(run.min_delta_e, d);
    run.max_delta_e = std::isnan(run.max_delta_e) ? d : std::max(run.max_delta_e, d);
    if (heuristic) {
      const double estimate = grid.spec().base.mass_ratio_estimate;
      const double rm = estimate > 0.0 ? estimate : p.point.mass_ratio;
      const core::HeuristicSequence seq = core::heuristic_sequence(rm, std::clamp(d, 0.0, 200.0), coefficients, shift);
      count_regime(run.sequences, seq);
      auto it = std::find_if(run.by_mass_ratio.begin(), run.by_mass_ratio.end(),
                             [&p](const auto& e) { return e.first == p.point.mass_ratio; });
      if (it == run.by_mass_ratio.end()) {
        run.by_mass_ratio.push_back({p.point.mass_ratio, {}});
        it = run.by_mass_ratio.end() - 1;
      }
      count_regime(it->second, seq);
    }
  }
  std::sort(run.by_mass_ratio.begin(), run.by_mass_ratio.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return run;
}

RefitGrid refit_grid(const SweepSpec& sweep, const StudySpec& spec, const StudyResult& result,
                     const SweepOptions& options) {
  GridRun paper = run_grid(sweep, values_of(result.names, paper_values(result.names)), spec.objective, options);
  GridRun fitted = run_grid(sweep, values_of(result.names, result.fitted), spec.objective, options);
  RefitGrid grid;
  grid.points = paper.aggregates.overall.points;
  grid.paper = std::move(paper.aggregates);
  grid.fitted = std::move(fitted.aggregates);
  grid.paper_objective = paper.objective;
  grid.fitted_objective = fitted.objective;
  grid.min_delta_e_percent = paper.min_delta_e;
  grid.max_delta_e_percent = paper.max_delta_e;
  grid.paper_sequences = paper.sequences;
  grid.fitted_sequences = fitted.sequences;
  for (std::size_t i = 0; i < paper.by_mass_ratio.size() && i < fitted.by_mass_ratio.size(); ++i) {
    grid.sequences_by_mass_ratio.push_back(
        {paper.by_mass_ratio[i].first, paper.by_mass_ratio[i].second, fitted.by_mass_ratio[i].second});
  }
  return grid;
}

// ---- formatting ------------------------------------------------------------

std::string fmt(double value, const char* pattern = "%.2f") {
  if (std::isnan(value)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string cm(double metres, const char* pattern = "%.2f") { return fmt(100.0 * metres, pattern); }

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

std::string describe_grid(const SweepSpec& sweep) {
  const SweepGrid grid(sweep);
  std::string text = std::to_string(grid.size()) + (grid.size() == 1 ? " scenario" : " scenarios") + ": mass ratios ";
  text += grid.mass_ratios().empty() ? "(the base model's)" : describe_values(*sweep.axes.mass_ratios);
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

core::NegativeShift negative_shift_of(const SweepSpec& sweep) {
  if (const auto* h = std::get_if<core::HeuristicUpdates>(&sweep.base.schedule)) return h->negative_shift;
  return core::NegativeShift::Stretch;
}

core::HeuristicCoefficients base_coefficients(const SweepSpec& sweep) {
  if (const auto* h = std::get_if<core::HeuristicUpdates>(&sweep.base.schedule)) return h->coefficients;
  return {};
}

std::vector<double> sorted_unique(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// ---- sections --------------------------------------------------------------

void header(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RefitEvaluation& grids,
            const ReportProvenance& p) {
  md << "# The heuristic refitted\n\n"
     << "Generated by `" << p.command << "` (do not edit by hand) on " << p.date_utc << " at commit "
     << p.commit << ". Every number below was simulated by that build.\n\n";
  md << "- Wall time of the command: " << fmt(p.wall_time_s, "%.1f") << " s (the study itself "
     << fmt(r.wall_time_s, "%.1f") << " s)";
  if (p.cpu_time_s >= 0.0) md << "; process CPU time " << fmt(p.cpu_time_s, "%.1f") << " s";
  md << "; " << p.threads << " sweep thread" << (p.threads == 1 ? "" : "s") << " per evaluation.\n";
  if (!p.machine.empty()) md << "- Machine: " << p.machine << ".\n";
  md << "- Scenarios: " << p.scenarios_requested << " asked for, " << p.scenarios_computed
     << " simulated (the rest were repeats answered by the evaluation cache)";
  if (p.wall_time_s > 0.0 && p.scenarios_computed > 0) {
    const double rate = static_cast<double>(p.scenarios_computed) / p.wall_time_s;
    md << ": " << fmt(rate, "%.1f") << " scenarios/s, " << fmt(rate / std::max(1u, p.threads), "%.1f")
       << " per thread";
    if (p.cpu_time_s > 0.0) {
      md << ", " << fmt(1000.0 * p.cpu_time_s / static_cast<double>(p.scenarios_computed), "%.1f")
         << " ms of CPU per scenario";
    }
  }
  md << ".\n\n";

  md << "## The study\n\n"
     << "| | |\n|---|---|\n"
     << "| training grid | " << describe_grid(spec.training) << " |\n";
  if (spec.validation) md << "| validation grid | " << describe_grid(*spec.validation) << " |\n";
  md << "| fitted | ";
  for (std::size_t i = 0; i < r.names.size(); ++i) md << (i ? ", " : "") << name(r.names[i]);
  md << " |\n| objective | " << to_string(spec.objective.statistic) << " of the "
     << (spec.objective.error == ErrorMeasure::FirstMovement ? "error after the first movement" : "final error");
  if (spec.objective.num_updates_weight_m > 0) md << " + " << fmt(spec.objective.num_updates_weight_m, "%g") << " m × NUM_u";
  if (spec.objective.energy_weight_m_per_J > 0) md << " + " << fmt(spec.objective.energy_weight_m_per_J, "%g") << " m/J × EN_j";
  if (spec.objective.servos_weight_m > 0) md << " + " << fmt(spec.objective.servos_weight_m, "%g") << " m × servos";
  md << " (m) |\n| optimizer | " << to_string(spec.optimizer.algorithm) << ", maxeval "
     << spec.optimizer.stopping.max_evaluations << ", xtol_rel " << fmt(spec.optimizer.stopping.xtol_rel, "%g");
  if (spec.optimizer.polish) md << ", polished by " << to_string(*spec.optimizer.polish);
  md << " |\n| result | `" << to_string(r.result) << "`";
  if (r.polish_result) md << ", polish `" << to_string(*r.polish_result) << "`";
  md << " after " << r.evaluations << " evaluations (" << r.failed_evaluations << " failed)";
  if (r.best) md << "; the best is evaluation " << r.best->index + 1;
  if (!r.message.empty()) md << "; " << r.message;
  md << " |\n";
  if (r.evaluations > 0) {
    md << "| time per evaluation | " << fmt(r.wall_time_s / static_cast<double>(r.evaluations), "%.2f")
       << " s (" << grids.training.points << " scenarios each, cached repeats included) |\n";
  }
  md << "\n";
}

void coefficient_table(std::ostringstream& md, const StudySpec& spec, const StudyResult& r) {
  const std::vector<CoefficientSpec> resolved = resolve_coefficients(spec.coefficients);
  md << "## Coefficients\n\n"
     << "| coefficient | paper | fitted | change | bounds | moved, % of the box | at a bound |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < r.names.size() && i < r.fitted.size(); ++i) {
    const double paper = paper_value(r.names[i]);
    const Bounds d = default_bounds(r.names[i]);
    double lo = d.lower, hi = d.upper;
    if (i < resolved.size()) {
      lo = resolved[i].lower.value_or(lo);
      hi = resolved[i].upper.value_or(hi);
    }
    const double f = r.fitted[i];
    const double tol = 1e-6 * (hi - lo);
    const char* bound = f <= lo + tol ? "lower" : f >= hi - tol ? "upper" : "";
    md << "| " << name(r.names[i]) << " | " << fmt(paper, "%g") << " | " << fmt(f, "%.4g") << " | "
       << change(paper, f) << " | [" << fmt(lo, "%g") << ", " << fmt(hi, "%g") << "] | "
       << fmt(100.0 * (f - paper) / (hi - lo), "%+.1f") << " | " << bound << " |\n";
  }
  md << "\n";
}

void figures_row(std::ostringstream& md, const char* grid, const char* set, const GroupAggregate& g,
                 const ObjectiveValue& j) {
  md << "| " << grid << " | " << set << " | " << fmt(j.value, "%.5f") << " | " << cm(g.first_error_m.mean)
     << " | " << cm(g.first_error_m.median) << " | " << cm(g.first_error_m.p90, "%.1f") << " | "
     << cm(g.first_error_m.max, "%.1f") << " | " << cm(g.final_error_m.mean, "%.3f") << " | "
     << cm(g.final_error_m.max, "%.2f") << " | " << fmt(g.mean_num_updates, "%.2f") << " | "
     << fmt(g.mean_energy_J, "%.0f") << " | " << fmt(g.mean_servos, "%.2f") << " | " << share(g) << " |\n";
}

void results_table(std::ostringstream& md, const RefitEvaluation& grids) {
  md << "## Paper against refit\n\n"
     << "Errors in cm. \"First\" is ACC_e after the first movement (over the points whose first movement "
        "completed), \"final\" after the last servo; NUM_u and EN_j are means over every point that ran, "
        "servos the mean number of servo movements, and \"reached\" the points that servoed to the 1 cm "
        "tolerance within the servo limit. J is the study's objective (it counts a first movement that "
        "ended early at the distance where it stopped).\n\n"
     << "| grid | coefficients | J | first, mean | first, median | first, p90 | first, worst | final, mean | "
        "final, worst | NUM_u | EN_j (J) | servos | reached 1 cm |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  figures_row(md, "training", "paper", grids.training.paper.overall, grids.training.paper_objective);
  figures_row(md, "training", "fitted", grids.training.fitted.overall, grids.training.fitted_objective);
  if (grids.validation) {
    figures_row(md, "validation", "paper", grids.validation->paper.overall, grids.validation->paper_objective);
    figures_row(md, "validation", "fitted", grids.validation->fitted.overall, grids.validation->fitted_objective);
  }
  const auto unfinished = [](const GroupAggregate& g) { return g.points - g.failed - g.first_error_m.count; };
  md << "\nFirst movements that ended early (target left the workspace): training "
     << unfinished(grids.training.paper.overall) << " (paper) and " << unfinished(grids.training.fitted.overall)
     << " (fitted) of " << grids.training.points;
  if (grids.validation) {
    md << "; validation " << unfinished(grids.validation->paper.overall) << " and "
       << unfinished(grids.validation->fitted.overall) << " of " << grids.validation->points;
  }
  md << ". Failed runs: training " << grids.training.paper.overall.failed << " and "
     << grids.training.fitted.overall.failed;
  if (grids.validation) {
    md << ", validation " << grids.validation->paper.overall.failed << " and " << grids.validation->fitted.overall.failed;
  }
  md << ".\n\n";
}

struct MassRatioRow {
  double mass_ratio;
  const char* grid;
  const GroupAggregate* paper;
  const GroupAggregate* fitted;
  const RefitGrid::PerMassRatio* sequences = nullptr;
};

std::vector<MassRatioRow> mass_ratio_rows(const RefitEvaluation& grids) {
  std::vector<MassRatioRow> rows;
  const auto add = [&rows](const RefitGrid& g, const char* label) {
    const AxisAggregate* p = mass_ratio_axis(g.paper);
    const AxisAggregate* f = mass_ratio_axis(g.fitted);
    if (p == nullptr || f == nullptr) return;
    for (std::size_t i = 0; i < p->values.size() && i < f->values.size(); ++i) {
      const RefitGrid::PerMassRatio* seq = nullptr;
      for (const RefitGrid::PerMassRatio& s : g.sequences_by_mass_ratio) {
        if (s.mass_ratio == p->values[i].value) seq = &s;
      }
      rows.push_back({p->values[i].value, label, &p->values[i].aggregate, &f->values[i].aggregate, seq});
    }
  };
  add(grids.training, "training");
  if (grids.validation) add(*grids.validation, "validation");
  std::stable_sort(rows.begin(), rows.end(),
                   [](const MassRatioRow& a, const MassRatioRow& b) { return a.mass_ratio < b.mass_ratio; });
  return rows;
}

void mass_ratio_table(std::ostringstream& md, const std::vector<MassRatioRow>& rows) {
  if (rows.empty()) return;
  md << "## Per mass ratio\n\n"
     << "First-movement error in cm, paper → fitted.\n\n"
     << "| R_M | grid | mean, paper | mean, fitted | change | worst, paper | worst, fitted | NUM_u | EN_j (J) | "
        "reached 1 cm | fitted sequences: c_f ≤ 0 / bunched |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MassRatioRow& row : rows) {
    const GroupAggregate& p = *row.paper;
    const GroupAggregate& f = *row.fitted;
    md << "| " << fmt(row.mass_ratio, "%g") << " | " << row.grid << " | " << cm(p.first_error_m.mean) << " | "
       << cm(f.first_error_m.mean) << " | " << change(p.first_error_m.mean, f.first_error_m.mean) << " | "
       << cm(p.first_error_m.max, "%.1f") << " | " << cm(f.first_error_m.max, "%.1f") << " | "
       << fmt(p.mean_num_updates, "%.1f") << " → " << fmt(f.mean_num_updates, "%.1f") << " | "
       << fmt(p.mean_energy_J, "%.0f") << " → " << fmt(f.mean_energy_J, "%.0f") << " | " << p.reached << " → "
       << f.reached << " of " << p.points << " | ";
    if (row.sequences != nullptr) {
      md << row.sequences->fitted.linear_fallback << " / " << row.sequences->fitted.bunched << " of "
         << row.sequences->fitted.first_movements;
    }
    md << " |\n";
  }
  md << "\n";
}

void history(std::ostringstream& md, const StudyResult& r, const std::vector<EvaluationRecord>& evaluations) {
  if (evaluations.empty()) return;
  md << "## The optimiser's history\n\n"
     << "| after evaluation | best J so far | its coefficients |\n|---|---|---|\n";
  std::vector<std::size_t> marks = {1, 2 * r.names.size() + 1, 10, 25, 50, 100, 150, 200, evaluations.size()};
  marks = [&] {
    std::vector<std::size_t> m;
    for (std::size_t k : marks) {
      if (k >= 1 && k <= evaluations.size()) m.push_back(k);
    }
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    return m;
  }();
  const EvaluationRecord* best = nullptr;
  std::size_t next = 0;
  for (std::size_t k = 0; k < evaluations.size() && next < marks.size(); ++k) {
    const EvaluationRecord& e = evaluations[k];
    if (!e.failed && (best == nullptr || e.objective < best->objective)) best = &e;
    if (k + 1 != marks[next]) continue;
    ++next;
    md << "| " << k + 1 << " | ";
    if (best == nullptr) {
      md << "– | – |\n";
      continue;
    }
    md << fmt(best->objective, "%.5f") << " | ";
    for (std::size_t i = 0; i < r.names.size() && i < best->coefficients.size(); ++i) {
      md << (i ? ", " : "") << name(r.names[i]) << " = " << fmt(best->coefficients[i], "%.4g");
    }
    md << " |\n";
  }
  md << "\n";

  // One coefficient moved from the start, the others at it: BOBYQA's (and
  // NEWUOA's) first 2n + 1 points are such probes, which makes them a free
  // one-at-a-time sensitivity at the paper's values.
  if (r.start.size() != r.names.size()) return;
  std::vector<std::vector<const EvaluationRecord*>> probes(r.names.size());
  const EvaluationRecord* at_start = nullptr;
  for (const EvaluationRecord& e : evaluations) {
    if (e.failed || e.phase != 0 || e.coefficients.size() != r.start.size()) continue;
    int moved = -1, count = 0;
    for (std::size_t i = 0; i < r.start.size(); ++i) {
      if (!same_bits(e.coefficients[i], r.start[i])) {
        moved = static_cast<int>(i);
        ++count;
      }
    }
    if (count == 0 && at_start == nullptr) at_start = &e;
    if (count == 1 && probes[static_cast<std::size_t>(moved)].size() < 4) {
      probes[static_cast<std::size_t>(moved)].push_back(&e);
    }
  }
  if (at_start == nullptr) return;
  bool any = false;
  for (const auto& p : probes) any = any || !p.empty();
  if (!any) return;
  md << "Sensitivity at the start (the optimiser's evaluations that moved one coefficient and left the others "
        "at the start, where J = "
     << fmt(at_start->objective, "%.5f") << "):\n\n"
     << "| coefficient | probes: value → J (change) |\n|---|---|\n";
  for (std::size_t i = 0; i < probes.size(); ++i) {
    if (probes[i].empty()) continue;
    md << "| " << name(r.names[i]) << " | ";
    for (std::size_t k = 0; k < probes[i].size(); ++k) {
      const EvaluationRecord& e = *probes[i][k];
      md << (k ? "; " : "") << fmt(e.coefficients[i], "%.4g") << " → " << fmt(e.objective, "%.5f") << " ("
         << change(at_start->objective, e.objective) << ")";
    }
    md << " |\n";
  }
  md << "\n";
}

std::string sequence_text(const core::HeuristicSequence& s) {
  std::string text;
  for (double t : s.times_percent) text += (text.empty() ? "" : ", ") + fmt(t, "%.1f");
  return text;
}

void formulas(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RefitEvaluation& grids) {
  const core::HeuristicCoefficients paper = base_coefficients(spec.training);
  core::HeuristicCoefficients fitted = paper;
  apply_coefficients(fitted, values_of(r.names, r.fitted));
  const core::NegativeShift shift = negative_shift_of(spec.training);

  std::vector<double> grid_ratios;
  for (const MassRatioRow& row : mass_ratio_rows(grids)) grid_ratios.push_back(row.mass_ratio);
  std::vector<double> ratios = grid_ratios;
  ratios.push_back(0.0);
  ratios.push_back(1.0);
  ratios = sorted_unique(ratios);

  md << "## Figs. 14–16: the formulas, paper and fitted\n\n"
     << "Fig. 14, the start of updating T_u (eq 43, % of the movement time) against the mass ratio:\n\n"
     << "| R_M | paper | fitted | fitted − paper |\n|---|---|---|---|\n";
  for (double rm : ratios) {
    const double p = core::update_start_percent(rm, paper);
    const double f = core::update_start_percent(rm, fitted);
    md << "| " << fmt(rm, "%g") << " | " << fmt(p) << " | " << fmt(f) << " | " << fmt(f - p, "%+.2f") << " |\n";
  }
  md << "\nFig. 15, the distance factor k_T (eq 44) against the required travel Δe (% of the arm length)";
  if (std::isfinite(grids.training.min_delta_e_percent)) {
    md << "; the training grid's first movements have Δe from " << fmt(grids.training.min_delta_e_percent, "%.0f")
       << " to " << fmt(grids.training.max_delta_e_percent, "%.0f") << " %";
  }
  md << ":\n\n| Δe, % | paper | fitted |\n|---|---|---|\n";
  for (int de = 0; de <= 200; de += 25) {
    md << "| " << de << " | " << fmt(core::distance_factor(de, paper), "%.3f") << " | "
       << fmt(core::distance_factor(de, fitted), "%.3f") << " |\n";
  }

  std::vector<double> shown;
  if (!grid_ratios.empty()) {
    const std::vector<double> g = sorted_unique(grid_ratios);
    shown = sorted_unique({g.front(), g[g.size() / 2], g.back()});
  } else {
    shown = {3.0, 25.0, 100.0};
  }
  md << "\nFig. 16, the update sequences (eqs 45–50), instants in % of the movement time:\n\n"
     << "| R_M | Δe, % | coefficients | T_u after k_T | c_f | updates | instants (%) |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (double rm : shown) {
    for (double de : {50.0, 100.0}) {
      for (int set = 0; set < 2; ++set) {
        const core::HeuristicSequence s = core::heuristic_sequence(rm, de, set == 0 ? paper : fitted, shift);
        std::string notes;
        if (s.t_u_clamped) notes += " (T_u clamped)";
        if (s.linear_fallback) notes += " (c_f ≤ 0: linear)";
        if (s.stretched) notes += " (stretched)";
        md << "| " << fmt(rm, "%g") << " | " << fmt(de, "%g") << " | " << (set == 0 ? "paper" : "fitted") << " | "
           << fmt(s.t_u_percent) << " | " << fmt(s.c_f_percent) << notes << " | " << s.times_percent.size()
           << " | " << sequence_text(s) << " |\n";
      }
    }
  }
  md << "\n";
}

void regimes_row(std::ostringstream& md, const char* grid, const char* set, const SequenceRegimes& r) {
  md << "| " << grid << " | " << set << " | " << r.first_movements << " | " << r.linear_fallback << " | " << r.bunched
     << " | " << r.before_start << " | " << r.t_u_clamped << " |\n";
}

void regimes_table(std::ostringstream& md, const RefitEvaluation& grids) {
  if (grids.training.paper_sequences.first_movements == 0) return;
  md << "## The sequences the grids' first movements get\n\n"
     << "Eqs 43–50 at each point's R_M and Δe, counted by the edge cases of docs/update-schedule.md: c_f ≤ 0 "
        "(eq 47), where eq 46 gives way to evenly spaced updates S_u(k) = k every T_u / divisor; \"bunched\", "
        "two instants less than 0.1 % of the movement apart (a small positive c_f saturates eq 46 near 2 T_u, "
        "and eq 50 piles the rest onto T_last); the first update moved before T_u by eq 50's shift; T_u clamped "
        "to T_last (eq 45).\n\n"
     << "| grid | coefficients | first movements | c_f ≤ 0 | bunched | first update before T_u | T_u clamped |\n"
     << "|---|---|---|---|---|---|---|\n";
  regimes_row(md, "training", "paper", grids.training.paper_sequences);
  regimes_row(md, "training", "fitted", grids.training.fitted_sequences);
  if (grids.validation) {
    regimes_row(md, "validation", "paper", grids.validation->paper_sequences);
    regimes_row(md, "validation", "fitted", grids.validation->fitted_sequences);
  }
  md << "\n";
}

// ---- the reading -------------------------------------------------------------

void reading(std::ostringstream& md, const StudySpec& spec, const StudyResult& r, const RefitEvaluation& grids) {
  md << "## Reading\n\n";
  const RefitGrid& t = grids.training;
  const double gain_t = relative_gain(t.paper_objective.value, t.fitted_objective.value);
  int item = 1;
  const auto point = [&md, &item]() -> std::ostringstream& {
    md << item++ << ". ";
    return md;
  };

  point() << "**Training.** The objective falls from " << fmt(t.paper_objective.value, "%.5f") << " to "
          << fmt(t.fitted_objective.value, "%.5f") << " (" << change(t.paper_objective.value, t.fitted_objective.value)
          << "): the mean first-movement error from " << cm(t.paper.overall.first_error_m.mean) << " to "
          << cm(t.fitted.overall.first_error_m.mean) << " cm, the worst from " << cm(t.paper.overall.first_error_m.max, "%.1f")
          << " to " << cm(t.fitted.overall.first_error_m.max, "%.1f") << " cm.";
  if (!(gain_t > 0.005)) md << " That is no real gain: the paper's coefficients are already at a local optimum of this objective.";
  md << "\n";

  if (grids.validation) {
    const RefitGrid& v = *grids.validation;
    const double gain_v = relative_gain(v.paper_objective.value, v.fitted_objective.value);
    point() << "**Validation** (targets and mass ratios the fit never saw). The objective goes from "
            << fmt(v.paper_objective.value, "%.5f") << " to " << fmt(v.fitted_objective.value, "%.5f") << " ("
            << change(v.paper_objective.value, v.fitted_objective.value) << "), the mean first-movement error from "
            << cm(v.paper.overall.first_error_m.mean) << " to " << cm(v.fitted.overall.first_error_m.mean)
            << " cm, the worst from " << cm(v.paper.overall.first_error_m.max, "%.1f") << " to "
            << cm(v.fitted.overall.first_error_m.max, "%.1f") << " cm. ";
    if (!(gain_t > 0.005)) {
      md << "With no gain on training there is nothing to generalise.";
    } else if (!(gain_v > 0.0)) {
      md << "**The refit does not generalise**: it is no better than the paper's coefficients on validation, so "
            "its training gain is fitted to the training points (overfitting).";
    } else if (gain_v < 0.5 * gain_t) {
      md << "**It generalises only in part**: " << fmt(100 * gain_v, "%.1f") << " % on validation against "
         << fmt(100 * gain_t, "%.1f") << " % on training, so part of the training gain is specific to the "
            "training points.";
    } else {
      md << "**It generalises**: " << fmt(100 * gain_v, "%.1f") << " % on validation against " << fmt(100 * gain_t, "%.1f")
         << " % on training, so the gain is not an artefact of the training points";
      if (t.points >= 10 * r.names.size()) {
        md << " (" << r.names.size() << " coefficients against " << t.points << " scenarios leave little room to overfit)";
      }
      md << ".";
    }
    std::string uneven;
    for (const MassRatioRow& row : mass_ratio_rows(grids)) {
      if (std::string(row.grid) == "validation" &&
          row.fitted->first_error_m.mean > row.paper->first_error_m.mean * 1.01) {
        uneven += (uneven.empty() ? "" : ", ") + fmt(row.mass_ratio, "%g") + " (" +
                  change(row.paper->first_error_m.mean, row.fitted->first_error_m.mean) + ")";
      }
    }
    if (!uneven.empty() && gain_v > 0.0) {
      md << " Not uniformly, though: on validation the mean first-movement error gets worse at R_M = " << uneven
         << ".";
    }
    md << "\n";
  }

  // The worst case and where the gain is.
  {
    std::string worse;
    const auto check = [&worse](const RefitGrid& g, const char* label) {
      if (g.fitted.overall.first_error_m.max > g.paper.overall.first_error_m.max * 1.001) {
        worse += std::string(worse.empty() ? "" : "; ") + label + " " + cm(g.paper.overall.first_error_m.max, "%.1f") +
                 " → " + cm(g.fitted.overall.first_error_m.max, "%.1f") + " cm";
      }
    };
    check(t, "training");
    if (grids.validation) check(*grids.validation, "validation");
    const std::vector<MassRatioRow> rows = mass_ratio_rows(grids);
    const MassRatioRow* best_row = nullptr;
    std::string worse_rm;
    for (const MassRatioRow& row : rows) {
      const double d = row.paper->first_error_m.mean - row.fitted->first_error_m.mean;
      if (best_row == nullptr || d > best_row->paper->first_error_m.mean - best_row->fitted->first_error_m.mean) {
        best_row = &row;
      }
      if (row.fitted->first_error_m.mean > row.paper->first_error_m.mean * 1.01) {
        worse_rm += (worse_rm.empty() ? "" : ", ") + fmt(row.mass_ratio, "%g") + " (" + row.grid + ", " +
                    change(row.paper->first_error_m.mean, row.fitted->first_error_m.mean) + ")";
      }
    }
    point() << "**Where.** ";
    if (best_row != nullptr) {
      md << "The largest gain in mean first-movement error is at R_M = " << fmt(best_row->mass_ratio, "%g") << " ("
         << best_row->grid << ": " << cm(best_row->paper->first_error_m.mean) << " → "
         << cm(best_row->fitted->first_error_m.mean) << " cm). The mean objective weighs every point alike, so the "
            "light bases, whose errors are tens of cm, dominate it and the heavy ones hardly count. ";
    }
    if (worse_rm.empty()) {
      md << "No mass ratio gets worse by more than 1 %. ";
    } else {
      md << "Worse by more than 1 % at R_M = " << worse_rm << ". ";
    }
    if (worse.empty()) {
      md << "The worst first-movement error over each whole grid does not grow";
    } else {
      md << "The worst first-movement error over a grid grows (" << worse << ")";
    }
    std::string worse_max, energy;
    for (const MassRatioRow& row : rows) {
      const double pm = row.paper->first_error_m.max, fm = row.fitted->first_error_m.max;
      if (fm > 1.1 * pm && fm - pm > 0.005) {
        worse_max += (worse_max.empty() ? "" : ", ") + fmt(row.mass_ratio, "%g") + " (" + row.grid + ", " +
                     cm(pm, "%.1f") + " → " + cm(fm, "%.1f") + " cm)";
      }
      const double pe = row.paper->mean_energy_J, fe = row.fitted->mean_energy_J;
      if (fe > 2.0 * pe) {
        energy += (energy.empty() ? "" : ", ") + fmt(row.mass_ratio, "%g") + " (" + row.grid + ", " +
                  fmt(pe, "%.0f") + " → " + fmt(fe, "%.0f") + " J)";
      }
    }
    if (worse_max.empty()) {
      md << ", nor does any mass ratio's worst by more than 10 %.";
    } else {
      md << ", but per mass ratio it does at R_M = " << worse_max
         << ": the mean objective trades those points for the average.";
    }
    if (!energy.empty()) {
      md << " The mean EN_j more than doubles at R_M = " << energy
         << "; a mean that moves this much comes from a few runs whose servo movements spend far more energy, "
            "so read EN_j per point (`--output-json` of `floatarm sweep`) before trusting the fit there.";
    }
    md << "\n";
  }

  // What it costs.
  {
    const GroupAggregate& p = t.paper.overall;
    const GroupAggregate& f = t.fitted.overall;
    point() << "**Cost.** On training NUM_u goes from " << fmt(p.mean_num_updates, "%.2f") << " to "
            << fmt(f.mean_num_updates, "%.2f") << " updates per scenario (" << change(p.mean_num_updates, f.mean_num_updates)
            << "), EN_j from " << fmt(p.mean_energy_J, "%.0f") << " to " << fmt(f.mean_energy_J, "%.0f") << " J ("
            << change(p.mean_energy_J, f.mean_energy_J) << "), servos from " << fmt(p.mean_servos, "%.2f") << " to "
            << fmt(f.mean_servos, "%.2f") << ", and " << p.reached << " → " << f.reached << " of " << p.points
            << " reach 1 cm.";
    if (spec.objective.num_updates_weight_m == 0.0 && f.mean_num_updates > p.mean_num_updates * 1.05) {
      md << " The objective puts no weight on NUM_u, so extra updates (IK solves) are free to the optimiser; "
            "with a weight on NUM_u the fit would stop earlier.";
    }
    md << "\n";
  }

  // The coefficients and their physics.
  {
    const core::HeuristicCoefficients paper = base_coefficients(spec.training);
    core::HeuristicCoefficients fitted = paper;
    apply_coefficients(fitted, values_of(r.names, r.fitted));
    const std::vector<CoefficientSpec> resolved = resolve_coefficients(spec.coefficients);
    std::string moved, still, at_bound;
    for (std::size_t i = 0; i < r.names.size() && i < r.fitted.size(); ++i) {
      const Bounds d = default_bounds(r.names[i]);
      const double lo = i < resolved.size() ? resolved[i].lower.value_or(d.lower) : d.lower;
      const double hi = i < resolved.size() ? resolved[i].upper.value_or(d.upper) : d.upper;
      const double p = paper_value(r.names[i]);
      const double fraction = std::fabs(r.fitted[i] - p) / (hi - lo);
      const std::string text = name(r.names[i]) + " " + fmt(p, "%g") + " → " + fmt(r.fitted[i], "%.4g");
      std::string& list = fraction > 0.02 ? moved : still;
      list += (list.empty() ? "" : ", ") + text;
      const double tol = 1e-6 * (hi - lo);
      if (r.fitted[i] <= lo + tol || r.fitted[i] >= hi - tol) at_bound += (at_bound.empty() ? "" : ", ") + name(r.names[i]);
    }
    point() << "**Coefficients.** ";
    if (!moved.empty()) md << "Moved by more than 2 % of their box: " << moved << ". ";
    if (!still.empty()) md << "Stayed near the paper's value: " << still << ". ";
    if (!at_bound.empty()) {
      md << "At a bound of the search box: " << at_bound
         << ", so the objective would go on falling outside the box (or the bound is a validity limit).";
    }
    md << "\n";

    const SequenceRegimes& pr = t.paper_sequences;
    const SequenceRegimes& fr = t.fitted_sequences;
    const bool left_eq46 = fr.first_movements > 0 && fr.linear_fallback > pr.linear_fallback &&
                           4 * fr.linear_fallback >= fr.first_movements;
    if (fr.first_movements > 0 && (fr.linear_fallback != pr.linear_fallback || fr.bunched != pr.bunched)) {
      point() << "**Regime.** On the training grid the fitted coefficients give c_f ≤ 0 (eq 46 replaced by "
                 "evenly spaced updates) for "
              << fr.linear_fallback << " of " << fr.first_movements << " first movements (the paper's: "
              << pr.linear_fallback << "), and bunched instants for " << fr.bunched << " (the paper's: " << pr.bunched
              << ").";
      if (left_eq46) {
        md << " So the fit does not so much tune eq 46 as leave it: for the light bases the sequence becomes a "
              "fixed-spacing one (every T_u / "
           << fmt(fitted.divisor, "%g")
           << " from an earlier start), like the fixed schedules that do best in this build's Fig. 13. ";
      } else {
        md << " ";
      }
      if (fr.bunched > pr.bunched) {
        md << "Where c_f is small but positive, eq 46 saturates and eq 50 piles updates within 0.1 % of each other "
              "near T_last: updates that cost IK solves (NUM_u) and gain nothing, and a sign that c0 sits at an edge "
              "of what eq 47 was meant for.";
      }
      md << "\n";
    }

    std::vector<double> ratios;
    for (const MassRatioRow& row : mass_ratio_rows(grids)) ratios.push_back(row.mass_ratio);
    ratios = sorted_unique(ratios);
    if (!ratios.empty()) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (double rm : ratios) {
        const double d = core::update_start_percent(rm, fitted) - core::update_start_percent(rm, paper);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      const double k_paper = core::distance_factor(100.0, paper), k_fitted = core::distance_factor(100.0, fitted);
      point() << "**Physics.** Over R_M = " << fmt(ratios.front(), "%g") << " to " << fmt(ratios.back(), "%g")
              << " the fitted T_u (eq 43) differs from the paper's by " << fmt(lo, "%+.1f") << " to "
              << fmt(hi, "%+.1f") << " points of the movement, and k_T at Δe = 100 % is " << fmt(k_fitted, "%.3f")
              << " against " << fmt(k_paper, "%.3f") << ". ";
      const double rise_p = core::update_start_percent(ratios.back(), paper) - core::update_start_percent(ratios.front(), paper);
      const double rise_f = core::update_start_percent(ratios.back(), fitted) - core::update_start_percent(ratios.front(), fitted);
      if (hi < 0.0) {
        md << "Updating starts earlier at every mass ratio. That part is physically sensible and matches this "
              "build's Fig. 13 (docs/paper-reproduction.md), where the first-movement error falls as updating "
              "starts earlier: each update re-solves the IK from the base's actual pose, so an earlier start "
              "corrects the base's drift before it has grown. ";
        const double de_min = std::isfinite(t.min_delta_e_percent) ? t.min_delta_e_percent : 0.0;
        if (core::distance_factor(de_min, fitted) < 1.0 && core::distance_factor(de_min, paper) > 1.0) {
          md << "The fitted k_T (eq 44) is below 1 at every Δe of the grid, so eq 45 moves every start earlier "
                "still, where the paper's k_T > 1 delayed the short movements. ";
        }
      } else if (lo > 0.0) {
        md << "Updating starts later at every mass ratio, against the trend of this build's Fig. 13 "
              "(docs/paper-reproduction.md), where earlier starts gave lower errors; the gain then comes from the "
              "sequence's spacing rather than its start. ";
      } else {
        md << "Updating starts earlier at some mass ratios and later at others. ";
      }
      if (rise_f > 0.0) {
        md << "T_u still rises with R_M (by " << fmt(rise_f, "%.1f") << " points from the lightest to the heaviest base, "
           << fmt(rise_p, "%.1f") << " for the paper's), as the paper's argument wants: a heavier base moves less, "
              "so updating can start later. ";
      } else {
        md << "T_u no longer rises with R_M (" << fmt(rise_f, "%+.1f") << " points from the lightest to the heaviest base), "
              "which the paper's physical argument (a heavier base moves less) does not support. ";
      }
      md << "\n";
    }
  }

  point() << "**Limits.** " << to_string(spec.optimizer.algorithm)
          << (is_global(spec.optimizer.algorithm) ? " is a global search" : " is a local method started from the paper's values")
          << ", so this is " << (is_global(spec.optimizer.algorithm) ? "the best it found" : "a local optimum")
          << " of one objective (" << to_string(spec.objective.statistic) << " first-movement error"
          << (spec.objective.num_updates_weight_m > 0 ? " with a NUM_u weight" : "")
          << ") for this build's geometry and controller, not the paper's unknown set-up. The run ended with `"
          << to_string(r.result) << "` after " << r.evaluations << " evaluations.\n\n";
}

}  // namespace

RefitEvaluation evaluate_refit(const StudySpec& spec, const StudyResult& result, const SweepOptions& options) {
  RefitEvaluation out;
  out.training = refit_grid(spec.training, spec, result, options);
  if (spec.validation) out.validation = refit_grid(*spec.validation, spec, result, options);
  return out;
}

std::string refit_report_markdown(const StudySpec& spec, const StudyResult& result,
                                  const std::vector<EvaluationRecord>& evaluations, const RefitEvaluation& grids,
                                  const ReportProvenance& provenance) {
  std::ostringstream md;
  header(md, spec, result, grids, provenance);
  coefficient_table(md, spec, result);
  results_table(md, grids);
  mass_ratio_table(md, mass_ratio_rows(grids));
  formulas(md, spec, result, grids);
  regimes_table(md, grids);
  history(md, result, evaluations);
  reading(md, spec, result, grids);
  return md.str();
}

}  // namespace floatarm::study
