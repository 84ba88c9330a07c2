// The refit report's written reading: a numbered list of findings, one
// function each below, in the order reading() gives them. Each returns its
// paragraph, or nothing when there is nothing to say.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "refit_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

// Below this relative gain (0.5 %) on training the fit gained nothing real.
constexpr double kRealGain = 0.005;

// Appends `entry` to a list written as "a, b, c".
void append(std::string& list, const std::string& entry, const char* separator = ", ") {
  list += (list.empty() ? "" : separator) + entry;
}

// The fitted mean first-movement error is worse than the paper's by more than 1 %.
bool mean_worse(const MassRatioRow& row) {
  return row.fitted->first_error_m.mean > row.paper->first_error_m.mean * 1.01;
}

std::string mean_change(const MassRatioRow& row) {
  return change(row.paper->first_error_m.mean, row.fitted->first_error_m.mean);
}

// ---- training and validation ------------------------------------------------

std::string training(const RefitGrid& t, double gain_t) {
  std::ostringstream md;
  md << "**Training.** The objective falls from " << fmt(t.paper_objective.value, "%.5f") << " to "
     << fmt(t.fitted_objective.value, "%.5f") << " ("
     << change(t.paper_objective.value, t.fitted_objective.value)
     << "): the mean first-movement error from " << cm(t.paper.overall.first_error_m.mean) << " to "
     << cm(t.fitted.overall.first_error_m.mean) << " cm, the worst from "
     << cm(t.paper.overall.first_error_m.max, "%.1f") << " to "
     << cm(t.fitted.overall.first_error_m.max, "%.1f") << " cm.";
  if (!(gain_t > kRealGain)) {
    md << " That is no real gain: the paper's coefficients are already at a local optimum of "
          "this objective.";
  }
  md << "\n";
  return md.str();
}

// Whether the training gain carries over to validation, and how far.
std::string generalisation(double gain_t, double gain_v, const RefitGrid& t, const StudyResult& r) {
  std::ostringstream md;
  if (!(gain_t > kRealGain)) {
    md << "With no gain on training there is nothing to generalise.";
  } else if (!(gain_v > 0.0)) {
    md << "**The refit does not generalise**: it is no better than the paper's coefficients on "
          "validation, so its training gain is fitted to the training points (overfitting).";
  } else if (gain_v < 0.5 * gain_t) {
    md << "**It generalises only in part**: " << fmt(100 * gain_v, "%.1f")
       << " % on validation against " << fmt(100 * gain_t, "%.1f")
       << " % on training, so part of the training gain is specific to the training points.";
  } else {
    md << "**It generalises**: " << fmt(100 * gain_v, "%.1f") << " % on validation against "
       << fmt(100 * gain_t, "%.1f")
       << " % on training, so the gain is not an artefact of the training points";
    if (t.points >= 10 * r.names.size()) {
      md << " (" << r.names.size() << " coefficients against " << t.points
         << " scenarios leave little room to overfit)";
    }
    md << ".";
  }
  return md.str();
}

// The validation mass ratios whose mean got worse, "3 (+4.0 %), 5 (+1.2 %)".
std::string validation_mass_ratios_worse(const RefitEvaluation& grids) {
  std::string list;
  for (const MassRatioRow& row : mass_ratio_rows(grids)) {
    if (std::string(row.grid) == "validation" && mean_worse(row)) {
      append(list, fmt(row.mass_ratio, "%g") + " (" + mean_change(row) + ")");
    }
  }
  return list;
}

std::string validation(const RefitGrid& v, double gain_t, const RefitEvaluation& grids,
                       const StudyResult& r) {
  const double gain_v = relative_gain(v.paper_objective.value, v.fitted_objective.value);
  std::ostringstream md;
  md << "**Validation** (targets and mass ratios the fit never saw). The objective goes from "
     << fmt(v.paper_objective.value, "%.5f") << " to " << fmt(v.fitted_objective.value, "%.5f")
     << " (" << change(v.paper_objective.value, v.fitted_objective.value)
     << "), the mean first-movement error from " << cm(v.paper.overall.first_error_m.mean) << " to "
     << cm(v.fitted.overall.first_error_m.mean) << " cm, the worst from "
     << cm(v.paper.overall.first_error_m.max, "%.1f") << " to "
     << cm(v.fitted.overall.first_error_m.max, "%.1f") << " cm. ";
  md << generalisation(gain_t, gain_v, grids.training, r);
  const std::string uneven = validation_mass_ratios_worse(grids);
  if (!uneven.empty() && gain_v > 0.0) {
    md << " Not uniformly, though: on validation the mean first-movement error gets worse at "
          "R_M = "
       << uneven << ".";
  }
  md << "\n";
  return md.str();
}

// ---- where the gain is, and the worst case -----------------------------------

// The row whose mean first-movement error fell most (the first of equals); nullptr for none.
const MassRatioRow* largest_gain(const std::vector<MassRatioRow>& rows) {
  const auto gain = [](const MassRatioRow& row) {
    return row.paper->first_error_m.mean - row.fitted->first_error_m.mean;
  };
  const MassRatioRow* best = nullptr;
  for (const MassRatioRow& row : rows) {
    if (best == nullptr || gain(row) > gain(*best)) best = &row;
  }
  return best;
}

// "3 (training, +4.0 %)": the mass ratios whose mean got worse by more than 1 %.
std::string mass_ratios_worse(const std::vector<MassRatioRow>& rows) {
  std::string list;
  for (const MassRatioRow& row : rows) {
    if (mean_worse(row)) {
      append(list, fmt(row.mass_ratio, "%g") + " (" + row.grid + ", " + mean_change(row) + ")");
    }
  }
  return list;
}

// "training 40.1 → 45.0 cm": the grids whose worst first-movement error grew (by > 0.1 %).
std::string grids_worst_grew(const RefitEvaluation& grids) {
  std::string list;
  const auto check = [&list](const RefitGrid& g, const char* label) {
    const double paper = g.paper.overall.first_error_m.max;
    const double fitted = g.fitted.overall.first_error_m.max;
    if (fitted > paper * 1.001) {
      append(list,
             std::string(label) + " " + cm(paper, "%.1f") + " → " + cm(fitted, "%.1f") + " cm",
             "; ");
    }
  };
  check(grids.training, "training");
  if (grids.validation) check(*grids.validation, "validation");
  return list;
}

// The mass ratios whose worst first-movement error grew by more than 10 % and 0.5 cm.
std::string mass_ratios_worst_grew(const std::vector<MassRatioRow>& rows) {
  std::string list;
  for (const MassRatioRow& row : rows) {
    const double pm = row.paper->first_error_m.max, fm = row.fitted->first_error_m.max;
    if (fm > 1.1 * pm && fm - pm > 0.005) {
      append(list, fmt(row.mass_ratio, "%g") + " (" + row.grid + ", " + cm(pm, "%.1f") + " → " +
                       cm(fm, "%.1f") + " cm)");
    }
  }
  return list;
}

// The mass ratios whose mean EN_j more than doubled.
std::string mass_ratios_energy_doubled(const std::vector<MassRatioRow>& rows) {
  std::string list;
  for (const MassRatioRow& row : rows) {
    const double pe = row.paper->mean_energy_J, fe = row.fitted->mean_energy_J;
    if (fe > 2.0 * pe) {
      append(list, fmt(row.mass_ratio, "%g") + " (" + row.grid + ", " + fmt(pe, "%.0f") + " → " +
                       fmt(fe, "%.0f") + " J)");
    }
  }
  return list;
}

std::string where(const RefitEvaluation& grids) {
  const std::vector<MassRatioRow> rows = mass_ratio_rows(grids);
  std::ostringstream md;
  md << "**Where.** ";
  if (const MassRatioRow* best = largest_gain(rows)) {
    md << "The largest gain in mean first-movement error is at R_M = "
       << fmt(best->mass_ratio, "%g") << " (" << best->grid << ": "
       << cm(best->paper->first_error_m.mean) << " → " << cm(best->fitted->first_error_m.mean)
       << " cm). The mean objective weighs every point alike, so the light bases, whose errors "
          "are tens of cm, dominate it and the heavy ones hardly count. ";
  }
  const std::string worse_rm = mass_ratios_worse(rows);
  if (worse_rm.empty()) {
    md << "No mass ratio gets worse by more than 1 %. ";
  } else {
    md << "Worse by more than 1 % at R_M = " << worse_rm << ". ";
  }
  const std::string worse = grids_worst_grew(grids);
  if (worse.empty()) {
    md << "The worst first-movement error over each whole grid does not grow";
  } else {
    md << "The worst first-movement error over a grid grows (" << worse << ")";
  }
  const std::string worse_max = mass_ratios_worst_grew(rows);
  if (worse_max.empty()) {
    md << ", nor does any mass ratio's worst by more than 10 %.";
  } else {
    md << ", but per mass ratio it does at R_M = " << worse_max
       << ": the mean objective trades those points for the average.";
  }
  const std::string energy = mass_ratios_energy_doubled(rows);
  if (!energy.empty()) {
    md << " The mean EN_j more than doubles at R_M = " << energy
       << "; a mean that moves this much comes from a few runs whose servo movements spend far "
          "more energy, so read EN_j per point (`--output-json` of `floatarm sweep`) before "
          "trusting the fit there.";
  }
  md << "\n";
  return md.str();
}

// ---- what it costs -----------------------------------------------------------

std::string cost(const StudySpec& spec, const RefitGrid& t) {
  const GroupAggregate& p = t.paper.overall;
  const GroupAggregate& f = t.fitted.overall;
  std::ostringstream md;
  md << "**Cost.** On training NUM_u goes from " << fmt(p.mean_num_updates, "%.2f") << " to "
     << fmt(f.mean_num_updates, "%.2f") << " updates per scenario ("
     << change(p.mean_num_updates, f.mean_num_updates) << "), EN_j from "
     << fmt(p.mean_energy_J, "%.0f") << " to " << fmt(f.mean_energy_J, "%.0f") << " J ("
     << change(p.mean_energy_J, f.mean_energy_J) << "), servos from " << fmt(p.mean_servos, "%.2f")
     << " to " << fmt(f.mean_servos, "%.2f") << ", and " << p.reached << " → " << f.reached
     << " of " << p.points << " reach 1 cm.";
  if (spec.objective.num_updates_weight_m == 0.0 &&
      f.mean_num_updates > p.mean_num_updates * 1.05) {
    md << " The objective puts no weight on NUM_u, so extra updates (IK solves) are free to the "
          "optimiser; with a weight on NUM_u the fit would stop earlier.";
  }
  md << "\n";
  return md.str();
}

// ---- the coefficients and their physics ---------------------------------------

// Which coefficients moved (by more than 2 % of their search box), which stayed,
// and which ended at a bound of the box.
std::string coefficients(const StudySpec& spec, const StudyResult& r) {
  const std::vector<CoefficientSpec> resolved = resolve_coefficients(spec.coefficients);
  std::string moved, still, at_bound;
  for (std::size_t i = 0; i < r.names.size() && i < r.fitted.size(); ++i) {
    const Bounds d = default_bounds(r.names[i]);
    const double lo = i < resolved.size() ? resolved[i].lower.value_or(d.lower) : d.lower;
    const double hi = i < resolved.size() ? resolved[i].upper.value_or(d.upper) : d.upper;
    const double p = paper_value(r.names[i]);
    const double fraction = std::fabs(r.fitted[i] - p) / (hi - lo);
    append(fraction > 0.02 ? moved : still,
           name(r.names[i]) + " " + fmt(p, "%g") + " → " + fmt(r.fitted[i], "%.4g"));
    const double tol = 1e-6 * (hi - lo);
    if (r.fitted[i] <= lo + tol || r.fitted[i] >= hi - tol) append(at_bound, name(r.names[i]));
  }
  std::ostringstream md;
  md << "**Coefficients.** ";
  if (!moved.empty()) md << "Moved by more than 2 % of their box: " << moved << ". ";
  if (!still.empty()) md << "Stayed near the paper's value: " << still << ". ";
  if (!at_bound.empty()) {
    md << "At a bound of the search box: " << at_bound
       << ", so the objective would go on falling outside the box (or the bound is a validity "
          "limit).";
  }
  md << "\n";
  return md.str();
}

// How the fitted sequences' regimes (docs/update-schedule.md) differ from the
// paper's on training: nothing when they do not.
std::string regime(const RefitGrid& t, const core::HeuristicCoefficients& fitted) {
  const SequenceRegimes& pr = t.paper_sequences;
  const SequenceRegimes& fr = t.fitted_sequences;
  if (!(fr.first_movements > 0 &&
        (fr.linear_fallback != pr.linear_fallback || fr.bunched != pr.bunched))) {
    return "";
  }
  // At least a quarter of the first movements fell back to evenly spaced updates.
  const bool left_eq46 =
      fr.linear_fallback > pr.linear_fallback && 4 * fr.linear_fallback >= fr.first_movements;
  std::ostringstream md;
  md << "**Regime.** On the training grid the fitted coefficients give c_f ≤ 0 (eq 46 replaced by "
        "evenly spaced updates) for "
     << fr.linear_fallback << " of " << fr.first_movements
     << " first movements (the paper's: " << pr.linear_fallback << "), and bunched instants for "
     << fr.bunched << " (the paper's: " << pr.bunched << ").";
  if (left_eq46) {
    md << " So the fit does not so much tune eq 46 as leave it: for the light bases the sequence "
          "becomes a fixed-spacing one (every T_u / "
       << fmt(fitted.divisor, "%g")
       << " from an earlier start), like the fixed schedules that do best in this build's Fig. "
          "13. ";
  } else {
    md << " ";
  }
  if (fr.bunched > pr.bunched) {
    md << "Where c_f is small but positive, eq 46 saturates and eq 50 piles updates within 0.1 % "
          "of each other near T_last: updates that cost IK solves (NUM_u) and gain nothing, and a "
          "sign that c0 sits at an edge of what eq 47 was meant for.";
  }
  md << "\n";
  return md.str();
}

// Whether updating starts earlier or later (eq 43, shifted from the paper's by
// lo to hi points over the grids' mass ratios), and what Fig. 13 says of it.
std::string update_start_shift(double lo, double hi, const RefitGrid& t,
                               const core::HeuristicCoefficients& paper,
                               const core::HeuristicCoefficients& fitted) {
  std::ostringstream md;
  if (hi < 0.0) {
    md << "Updating starts earlier at every mass ratio. That part is physically sensible and "
          "matches this build's Fig. 13 (docs/paper-reproduction.md), where the first-movement "
          "error falls as updating starts earlier: each update re-solves the IK from the base's "
          "actual pose, so an earlier start corrects the base's drift before it has grown. ";
    const double de_min = std::isfinite(t.min_delta_e_percent) ? t.min_delta_e_percent : 0.0;
    if (core::distance_factor(de_min, fitted) < 1.0 && core::distance_factor(de_min, paper) > 1.0) {
      md << "The fitted k_T (eq 44) is below 1 at every Δe of the grid, so eq 45 moves every "
            "start earlier still, where the paper's k_T > 1 delayed the short movements. ";
    }
  } else if (lo > 0.0) {
    md << "Updating starts later at every mass ratio, against the trend of this build's Fig. 13 "
          "(docs/paper-reproduction.md), where earlier starts gave lower errors; the gain then "
          "comes from the sequence's spacing rather than its start. ";
  } else {
    md << "Updating starts earlier at some mass ratios and later at others. ";
  }
  return md.str();
}

// Whether T_u still rises from the lightest to the heaviest base (ratios ascending).
std::string update_start_rise(const std::vector<double>& ratios,
                              const core::HeuristicCoefficients& paper,
                              const core::HeuristicCoefficients& fitted) {
  const auto rise = [&ratios](const core::HeuristicCoefficients& c) {
    return core::update_start_percent(ratios.back(), c) -
           core::update_start_percent(ratios.front(), c);
  };
  const double rise_p = rise(paper), rise_f = rise(fitted);
  std::ostringstream md;
  if (rise_f > 0.0) {
    md << "T_u still rises with R_M (by " << fmt(rise_f, "%.1f")
       << " points from the lightest to the heaviest base, " << fmt(rise_p, "%.1f")
       << " for the paper's), as the paper's argument wants: a heavier base moves less, so "
          "updating can start later. ";
  } else {
    md << "T_u no longer rises with R_M (" << fmt(rise_f, "%+.1f")
       << " points from the lightest to the heaviest base), which the paper's physical argument "
          "(a heavier base moves less) does not support. ";
  }
  return md.str();
}

// The fitted formulas against the paper's over the grids' mass ratios: nothing without any.
std::string physics(const RefitEvaluation& grids, const core::HeuristicCoefficients& paper,
                    const core::HeuristicCoefficients& fitted) {
  std::vector<double> ratios;
  for (const MassRatioRow& row : mass_ratio_rows(grids)) ratios.push_back(row.mass_ratio);
  ratios = sorted_unique(ratios);
  if (ratios.empty()) return "";
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double rm : ratios) {
    const double d = core::update_start_percent(rm, fitted) - core::update_start_percent(rm, paper);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double k_paper = core::distance_factor(100.0, paper);
  const double k_fitted = core::distance_factor(100.0, fitted);
  std::ostringstream md;
  md << "**Physics.** Over R_M = " << fmt(ratios.front(), "%g") << " to "
     << fmt(ratios.back(), "%g") << " the fitted T_u (eq 43) differs from the paper's by "
     << fmt(lo, "%+.1f") << " to " << fmt(hi, "%+.1f")
     << " points of the movement, and k_T at Δe = 100 % is " << fmt(k_fitted, "%.3f") << " against "
     << fmt(k_paper, "%.3f") << ". ";
  md << update_start_shift(lo, hi, grids.training, paper, fitted);
  md << update_start_rise(ratios, paper, fitted);
  md << "\n";
  return md.str();
}

// ---- the limits of the result ------------------------------------------------

std::string limits(const StudySpec& spec, const StudyResult& r) {
  const bool global = is_global(spec.optimizer.algorithm);
  std::ostringstream md;
  md << "**Limits.** " << to_string(spec.optimizer.algorithm)
     << (global ? " is a global search" : " is a local method started from the paper's values")
     << ", so this is " << (global ? "the best it found" : "a local optimum")
     << " of one objective (" << to_string(spec.objective.statistic) << " first-movement error"
     << (spec.objective.num_updates_weight_m > 0 ? " with a NUM_u weight" : "")
     << ") for this build's geometry and controller, not the paper's unknown set-up. The run "
        "ended with `"
     << to_string(r.result) << "` after " << r.evaluations << " evaluations.\n\n";
  return md.str();
}

}  // namespace

void reading(std::ostringstream& md, const StudySpec& spec, const StudyResult& r,
             const RefitEvaluation& grids) {
  const RefitGrid& t = grids.training;
  const double gain_t = relative_gain(t.paper_objective.value, t.fitted_objective.value);
  const core::HeuristicCoefficients paper = base_coefficients(spec.training);
  core::HeuristicCoefficients fitted = paper;
  apply_coefficients(fitted, values_of(r.names, r.fitted));

  const std::string findings[] = {
      training(t, gain_t),
      grids.validation ? validation(*grids.validation, gain_t, grids, r) : "",
      where(grids),
      cost(spec, t),
      coefficients(spec, r),
      regime(t, fitted),
      physics(grids, paper, fitted),
      limits(spec, r),
  };
  md << "## Reading\n\n";
  int item = 1;
  for (const std::string& finding : findings) {
    if (!finding.empty()) md << item++ << ". " << finding;
  }
}

}  // namespace floatarm::study::detail
