// §6 of the retune report: how good can a schedule be (schedule_bound.hpp) on
// the subset of the training grid bound_study() keeps, the paper's
// coefficients against the recommended ones, with a reading per mass ratio
// computed from the numbers: could a better formula exist (a large regret
// the family fitted to each scenario recovers), or is the family's shape the
// limit (a large shape gap)?

#include <algorithm>
#include <cmath>

#include "floatarm/study/sweep_grid.hpp"
#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

// A gap is large when it is at least this share of the paper's error there, and at least kFloorM.
constexpr double kLarge = 0.1;
constexpr double kFloorM = 5e-4;

bool large(double gap_m, double paper_error_m) { return gap_m >= std::max(kLarge * paper_error_m, kFloorM); }

std::string targets_text(const ScheduleBoundSpec& b) {
  if (b.grid.axes.random) return std::to_string(b.grid.axes.random->count) + " random points";
  if (!b.grid.axes.targets) return "the base target";
  const SweepGrid grid(b.grid);
  std::string text;
  for (const core::Vec3& t : grid.targets()) text += (text.empty() ? "" : ", ") + fmt(t.x(), "(%g") + fmt(t.y(), ", %g)");
  return std::to_string(grid.targets().size()) + (grid.targets().size() == 1 ? " target " : " targets ") + text + " m";
}

// One sentence for a mass ratio, from the paper's (the first compared set's) numbers:
//   regret    the paper's error − the best free instants with at most its NUM_u;
//   gain      the paper's error − the family fitted to each scenario (better coefficients, any NUM_u);
//   shape gap the family fit − the best free instants with at most its NUM_u.
std::string verdict(const MassRatioBound& m) {
  if (m.compared.empty() || !m.mean_family_error_m || !m.mean_family_shape_gap_m) return "";
  const ComparedSummary& paper = m.compared.front();
  const double gain = paper.mean_error_m - *m.mean_family_error_m;
  const double regret = paper.mean_regret_m;
  const double gap = *m.mean_family_shape_gap_m;
  const double error = paper.mean_error_m;
  std::ostringstream out;
  out << "R_M = " << fmt(m.mass_ratio, "%g") << ": the paper's error " << cm(error) << " cm at NUM_u "
      << fmt(paper.mean_num_updates, "%.1f") << ", regret " << cm(regret) << " cm ("
      << fmt(100 * paper.mean_relative_regret, "%.0f") << " % of its error); the family fitted to each scenario gains "
      << cm(gain) << " cm at NUM_u " << fmt(*m.mean_family_num_updates, "%.1f") << ", and its shape leaves " << cm(gap)
      << " cm to free instants. ";
  if (large(regret, error) && large(gain, error) && gain >= 0.5 * regret) {
    out << "**A better formula could exist**: the paper's regret is large and coefficients fitted to each scenario "
           "recover "
        << fmt(regret > 0.0 ? 100.0 * std::min(gain, regret) / regret : 0.0, "%.0f")
        << " % of it (one set for every scenario gets less)";
    if (*m.mean_family_num_updates > 2.0 * paper.mean_num_updates) {
      out << ", though with " << fmt(*m.mean_family_num_updates, "%.1f") << " updates against "
          << fmt(paper.mean_num_updates, "%.1f") << ": part of that gain is the number of updates, not their placement";
    }
    out << ".";
  } else if (large(gap, error) && gap > gain) {
    out << "**The family's shape is the limit**: fitted to each scenario it still trails free instants by more than "
           "better coefficients gain; a new schedule kind could do better, new coefficients could not.";
  } else if (large(gain, error)) {
    out << "**Better coefficients gain by the number of updates, not their placement**: the paper's instants are "
           "near the best for its NUM_u (a small regret), and the family fit's gain comes with "
        << fmt(*m.mean_family_num_updates, "%.1f") << " updates against " << fmt(paper.mean_num_updates, "%.1f") << ".";
  } else if (large(regret, error)) {
    out << "**Undecided**: the regret is large, but neither the family fit's gain nor its shape gap is; the local "
           "searches may be too short to say where it lies.";
  } else {
    out << "**Little to gain**: neither better coefficients nor free instants reach " << fmt(100 * kLarge, "%.0f")
        << " % of the paper's error here.";
  }
  if (m.compared.size() > 1) {
    const ComparedSummary& other = m.compared[1];
    out << " The " << other.name << " set's error is " << cm(other.mean_error_m) << " cm at NUM_u "
        << fmt(other.mean_num_updates, "%.1f") << ", regret " << cm(other.mean_regret_m) << " cm.";
  }
  return out.str();
}

}  // namespace

void bound_section(std::ostringstream& md, const StudySpec& spec, const RetuneEvidence& e) {
  const ScheduleBoundSpec& b = e.bound_spec;
  const ScheduleBoundResult& r = e.bound;
  md << "## 6. How good can a schedule be\n\n"
     << "`study::schedule_bound` (docs/study.md, \"How good can a schedule be\") on a subset of the training grid, "
        "to keep the report within minutes: its mass ratios × "
     << targets_text(b) << " (of " << point_count(spec.training) << " training scenarios, "
     << (e.budgets.bound_targets_per_mass_ratio == 0 ? std::string("all kept")
                                                     : std::to_string(e.budgets.bound_targets_per_mass_ratio) +
                                                           " targets per mass ratio, evenly spread over its list")
     << "). The first movement only, servoing off. Free instants searched for at most n = ";
  for (std::size_t i = 0; i < b.num_updates.size(); ++i) md << (i ? ", " : "") << b.num_updates[i];
  md << " updates, " << to_string(b.algorithm) << " with maxeval " << b.maxeval << " per search and "
     << b.family_maxeval << " for the family fitted to each scenario; compared: ";
  for (std::size_t i = 0; i < b.compare.size(); ++i) md << (i ? ", " : "") << b.compare[i].name;
  md << ". " << r.scenarios.size() << " scenarios, " << r.runs << " runs in " << fmt(r.wall_time_s, "%.1f")
     << " s. The searches are local, so each best is the best found and each regret a lower bound.\n\n";
  if (r.by_mass_ratio.empty()) {
    md << "No scenario ran.\n\n";
    return;
  }
  std::uint64_t left_out = 0;
  for (const MassRatioBound& m : r.by_mass_ratio) left_out += m.excluded_scenarios;
  if (left_out > 0) {
    md << left_out << " scenarios are left out of the means below: a set's first movement ended early there "
       << "(the target left the workspace), so its error is the penalty.\n\n";
  }
  md << "Mean first-movement error (cm), the best found with at most n free instants:\n\n| R_M | scenarios | no "
        "update |";
  for (int n : b.num_updates) md << " n ≤ " << n << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < b.num_updates.size(); ++i) md << "---|";
  md << "\n";
  for (const MassRatioBound& m : r.by_mass_ratio) {
    md << "| " << fmt(m.mass_ratio, "%g") << " | " << m.scenarios << " | " << cm(m.mean_no_update_error_m) << " |";
    for (double v : m.mean_best_error_m) md << " " << cm(v) << " |";
    md << "\n";
  }
  md << "\nEach set's heuristic and the family fit (means over the scenarios of each R_M; regret = the set's error "
        "minus the best found with at most its NUM_u; gain = the set's error minus the family fit's; shape "
        "gap = the family fit minus the free instants at the fit's NUM_u):\n\n"
     << "| R_M | set | error (cm) | NUM_u | regret (cm) | worst regret (cm) | regret, % of error | family fit's gain over it (cm) | "
        "shape gap (cm) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const MassRatioBound& m : r.by_mass_ratio) {
    for (const ComparedSummary& c : m.compared) {
      md << "| " << fmt(m.mass_ratio, "%g") << " | " << c.name << " | " << cm(c.mean_error_m) << " | "
         << fmt(c.mean_num_updates, "%.1f") << " | " << cm(c.mean_regret_m) << " | " << cm(c.max_regret_m) << " | "
         << fmt(100 * c.mean_relative_regret, "%.0f") << " | "
         << (m.mean_family_error_m ? cm(c.mean_error_m - *m.mean_family_error_m) : "–") << " | |\n";
    }
    if (m.mean_family_error_m) {
      md << "| " << fmt(m.mass_ratio, "%g") << " | family fit | " << cm(*m.mean_family_error_m) << " | "
         << fmt(m.mean_family_num_updates.value_or(kNaN), "%.1f") << " | | | | | "
         << cm(m.mean_family_shape_gap_m.value_or(kNaN)) << " |\n";
    }
  }
  md << "\nRead per mass ratio (large = at least " << fmt(100 * kLarge, "%.0f") << " % of the paper's error and "
     << cm(kFloorM) << " cm):\n\n";
  for (const MassRatioBound& m : r.by_mass_ratio) {
    const std::string v = verdict(m);
    if (!v.empty()) md << "- " << v << "\n";
  }
  md << "\n";
}

}  // namespace floatarm::study::detail
