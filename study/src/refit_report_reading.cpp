#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "refit_report_internal.hpp"

namespace floatarm::study::detail {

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

}  // namespace floatarm::study::detail
