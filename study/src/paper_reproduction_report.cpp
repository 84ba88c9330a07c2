// The reproduction's markdown (docs/paper-reproduction.md): the paper's
// printed values beside the simulated ones, and the verdicts of paper_claims.hpp.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "floatarm/core/scenario.hpp"
#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/paper_reproduction.hpp"
#include "floatarm/study/statistics.hpp"
#include "report_format.hpp"

namespace floatarm::study {
namespace {

using core::ScenarioResult;
using core::Termination;
using detail::fmt;

// The paper's tables, as printed: rows y = 200, 100, 0, −100, −200 cm; columns
// x = −200, −100, 0, 100, 200 cm; the error in cm after each movement.
using PaperTable = const char* const[5][5];
constexpr PaperTable kTableI = {{"6.6:0.5", "5.7:0.5", "5.5:0.5", "4.9:0.5", "4.6:0.5"},
                                {"2.4:0.1", "2.2:0", "2.8:0.3", "0.9:0", "0.3:0"},
                                {"0.8", "0.4", "0.9", "0.3", "0.9"},
                                {"0.1", "0.0", "0.1", "0.2", "1.0"},
                                {"0.2", "0.2", "0.3", "0.8", "1.7:0.20"}};
constexpr PaperTable kTableII = {
    {"99:72:67:67", "80:44:41:41", "61:30:17:12:1", "50:25:14:8:4", "42:24:15:10:6"},
    {"51:11:2:0.6", "27:5:1.6:0.5", "24:6:1.9:0.6", "14:7:4:2:1", "1.9:0.8"},
    {"17:11:2:0.6", "6:0.7", "7:0.1", "2:0.2", "8:1.3:0.3"},
    {"4:0.3", "1.0", "1.3:0.1", "0.8", "9:4:1.9:0.6"},
    {"11.8:1.6:0.4", "5:0.5", "6:0.8", "10:2:0.6", "18:7:3:1.5:0.7"}};

// First value of a printed cell ("61:30:17:12:1" → 61).
double first_value(const char* cell) { return std::atof(cell); }
int movements_in(const char* cell) {
  return 1 + static_cast<int>(std::count(cell, cell + std::strlen(cell), ':'));
}

// An error in cm as the paper's tables print it: one decimal below 10 cm.
std::string format_cm(double cm) { return fmt(cm, cm < 9.95 ? "%.1f" : "%.0f"); }

const char* termination_mark(Termination t) {
  switch (t) {
    case Termination::Reached:
      return "";
    case Termination::MaxServos:
      return " …";
    case Termination::Unreachable:
      return " ✗";
    case Termination::JointLimit:
      return " ⊘";
    case Termination::NumericalFailure:
      return " !";
    case Termination::Stopped:  // the reproduction sets no stop nor budget
      return " ■";
  }
  return "";
}

// "a:b:c" as the tables print it, with a mark for how the run ended.
std::string cell_text(const ScenarioResult& r) {
  std::string text;
  for (double e : r.errors_cm()) {
    if (!text.empty()) text += ':';
    text += format_cm(e);
  }
  if (text.empty()) text = "–";
  return text + termination_mark(r.termination);
}

const char* verdict(bool agrees) { return agrees ? "**agrees**" : "**does not agree**"; }

void setup(std::ostringstream& md) {
  const core::ScenarioSpec d;
  md << "## Set-up\n\n"
     << "The paper's system (§8.1) in the project's default geometry (`docs/scenario.md`): "
        "links 2 m, 100 kg, solid bars; a 2 m × 2 m base of mass R_M · 200 kg; shoulder at the "
        "middle of the base's top edge, at the inertial origin; start θ1 = 45°, θ2 = −90° "
        "(end-effector at (282.8, 0) cm), at rest. First movement "
     << d.movement_time_s << " s, servos " << d.servoing.movement_time_s << " s, tolerance "
     << 100 * d.servoing.tolerance_m << " cm, at most " << d.servoing.max_servos
     << " servos; PD servo ω_n = " << d.controller.omega_n << " rad/s, ζ = " << d.controller.zeta
     << ", gains scaled by each joint's straight-arm inertia; " << 1.0 / d.control_period_s
     << " Hz control, RK4; the §9.1 heuristic schedule with the paper's coefficients; EOC by "
        "the §10 rule (g = 1, on after a first miss > 25 % of the arm); joint limits off.\n\n"
     << "Cells: the error in cm after each movement, as the paper prints them. Marks: "
        "✗ the target left the workspace (kinematic singularity, run stopped); … the servo "
        "limit was used up; ⊘ joint limit; ! numerical failure (the servo went unstable for "
        "the control rate, detected by the drift of the system centre of mass).\n\n";
}

// `paper` may be nullptr (a grid the paper does not print).
void grid(std::ostringstream& md, const TargetGridResults& ours, const PaperTable* paper) {
  md << "| y \\ x (cm) | −200 | −100 | 0 | 100 | 200 |\n|---|---|---|---|---|---|\n";
  for (int row = 0; row < 5; ++row) {
    md << "| " << kPaperGridCm[4 - row];
    for (int col = 0; col < 5; ++col) {
      md << " | " << cell_text(ours[row][col]);
      if (paper != nullptr) md << " <br>*" << (*paper)[row][col] << "*";
    }
    md << " |\n";
  }
  md << "\n";
}

struct GridSummary {
  double mean_first_ours, mean_first_paper;
  int reached_first_ours, reached_first_paper, reached_ours, unreachable_ours;
};

GridSummary summarise(const TargetGridResults& ours, const PaperTable& paper) {
  GridSummary s{};
  std::vector<double> first_ours, first_paper;
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      const ScenarioResult& res = ours[r][c];
      if (std::isfinite(first_error_cm(res))) first_ours.push_back(first_error_cm(res));
      first_paper.push_back(first_value(paper[r][c]));
      s.reached_first_ours += res.termination == Termination::Reached && res.movements.size() == 1;
      s.reached_first_paper += movements_in(paper[r][c]) == 1 && first_value(paper[r][c]) <= 1.0;
      s.reached_ours += res.termination == Termination::Reached;
      s.unreachable_ours += res.termination == Termination::Unreachable;
    }
  }
  s.mean_first_ours = mean(first_ours);
  s.mean_first_paper = mean(first_paper);
  return s;
}

void tables_i_and_ii(std::ostringstream& md, const ReproductionResults& r) {
  md << "## Tables I and II: the 5 × 5 target grid\n\n"
     << "Each cell: ours, and below it in italics the paper's.\n\n### Table I, R_M = 25\n\n";
  grid(md, r.table_i, &kTableI);
  const GridSummary one = summarise(r.table_i, kTableI);
  md << "Mean error after the first movement: ours " << fmt(one.mean_first_ours, "%.1f")
     << " cm, paper " << fmt(one.mean_first_paper, "%.1f") << " cm. Within 1 cm after the first "
     << "movement: ours " << one.reached_first_ours << ", paper " << one.reached_first_paper
     << " of 25. Reached the tolerance in the end: ours " << one.reached_ours << " of 25.\n\n"
     << "### Table II, R_M = 3\n\n";
  grid(md, r.table_ii, &kTableII);
  const GridSummary two = summarise(r.table_ii, kTableII);
  md << "Mean error after the first movement (cells that completed it): ours "
     << fmt(two.mean_first_ours, "%.1f") << " cm, paper " << fmt(two.mean_first_paper, "%.1f")
     << " cm. Reached in the end: ours " << two.reached_ours << " of 25 (the paper: 22, of which 2 "
     << "after more than five servos); stopped as unreachable: ours " << two.unreachable_ours
     << " (the paper: 3).\n\n"
     << "### R_M = 3 without updates (for comparison; not in the paper)\n\n";
  grid(md, r.table_ii_no_update, nullptr);
}

void table_iii(std::ostringstream& md, const ReproductionResults& r) {
  md << "## Table III: endpoint overcompensation (R_M = 3)\n\n"
     << "| target (cm) | EOC off | §10 rule (on after a miss > 25 % of the arm) | on for every "
        "servo | paper, no EOC | paper, with EOC |\n|---|---|---|---|---|---|\n";
  const char* paper[2][2] = {{"2.6 cm", "0.8 cm"}, {"4.0 cm", "0.9 cm"}};
  for (int p = 0; p < 2; ++p) {
    md << "| (" << kTableIIITargetsCm[p][0] << ", " << kTableIIITargetsCm[p][1] << ")";
    for (int m = 0; m < kEocCases; ++m) {
      md << " | " << cell_text(r.table_iii[p][m]) << " (" << r.table_iii[p][m].servos()
         << " servos)";
    }
    md << " | " << paper[p][0] << " | " << paper[p][1] << " |\n";
  }
  md << "\nThe paper gives one final error per column; the number of movements behind it is not "
        "printed. With the default geometry the first miss at these points is below 25 % of "
        "the 4 m arm, so the §10 rule alone does not switch EOC on; the third column turns it "
        "on for every servo to show its effect.\n\n";
}

void timing(std::ostringstream& md, const ReproductionResults& r) {
  const char* names[kTimingCases] = {"no update",
                                     "one update at 80 %",
                                     "two updates, 80 % and 82.5 %",
                                     "every 2.5 % from 80 % to 97.5 %",
                                     "every 2.5 % from 60 % to 97.5 %",
                                     "the §9.1 heuristic"};
  const char* paper[kTimingCases] = {"≈ 190 cm",
                                     "100 cm",
                                     "12 cm (\"two updates\")",
                                     "41 cm (\"multiple updates starting at 80 %\")",
                                     "23 cm",
                                     "–"};
  md << "## §8.2: when and how often to update (R_M = 3, target (0, 100) cm, first movement)\n\n"
     << "| schedule | updates | error | paper |\n|---|---|---|---|\n";
  for (int i = 0; i < kTimingCases; ++i) {
    md << "| " << names[i] << " | " << r.timing[i].num_updates << " | "
       << fmt(first_error_cm(r.timing[i]), "%.1f") << " cm | " << paper[i] << " |\n";
  }
  md << "\nThe paper's text is ambiguous here (docs/paper-reading.md §8): it calls the 12 cm "
        "case \"2.5 % starting at 80 % (two updates)\" and later quotes 41 cm for multiple "
        "updates starting at 80 %. Both readings are shown.\n\n";
}

void fig13(std::ostringstream& md, const ReproductionResults& r) {
  md << "## Fig. 13: first-movement error against the start of updating (R_M = 3)\n\n"
     << "Fixed schedules from the start given to 97.5 %, spacing 2.5, 5 and 10 %. Target (0, 0) "
        "is the shoulder itself, a degenerate cell (the arm must fold, θ1 is undefined); "
        "(0, 100) cm beside it is not.\n\n"
     << "| start % | (0,0) 2.5 % | (0,0) 5 % | (0,0) 10 % | (0,100) 2.5 % | (0,100) 5 % | "
        "(0,100) 10 % "
        "|\n|---|---|---|---|---|---|---|\n";
  for (int k = 0; k < kFig13Starts; ++k) {
    md << "| " << fig13_start_percent(k);
    for (int t = 0; t < 2; ++t) {
      for (int s = 0; s < 3; ++s) md << " | " << fmt(r.fig13_cm[t][s][k], "%.1f");
    }
    md << " |\n";
  }
  md << "\nBest start (lowest error) per series:";
  for (int t = 0; t < 2; ++t) {
    for (int s = 0; s < 3; ++s) {
      md << " " << (t == 0 ? "(0,0)" : "(0,100)") << " " << kFig13SpacingsPercent[s]
         << " %: " << best_start_percent(r.fig13_cm[t][s]) << " %;";
    }
  }
  md << " the paper finds the optimum at about 50–65 % and flat curves from 20 % to 60 %.\n\n";
}

void servoing(std::ostringstream& md, const ReproductionResults& r) {
  md << "## §8.3: endpoint servoing\n\n"
     << "The paper's example: 24.2 cm after the 30 s movement, 6.3 cm after one 6 s servo, 1.9 cm "
        "after the second (each servo leaves about 0.26–0.30 of the error before it). Our R_M = 3 "
        "cells that needed two servos or more:\n\n"
     << "| target (cm) | errors (cm) | error ratio per servo |\n|---|---|---|\n";
  for (int row = 0; row < 5; ++row) {
    for (int col = 0; col < 5; ++col) {
      const ScenarioResult& run = r.table_ii[row][col];
      const std::vector<double> e = run.errors_cm();
      if (e.size() < 3) continue;
      md << "| (" << kPaperGridCm[col] << ", " << kPaperGridCm[4 - row] << ") | " << cell_text(run)
         << " | ";
      for (std::size_t i = 1; i < e.size(); ++i) md << (i > 1 ? ", " : "") << fmt(e[i] / e[i - 1]);
      md << " |\n";
    }
  }
  md << "\n";
}

void formulas(std::ostringstream& md) {
  md << "## Figs. 14–16: the formulas\n\n| R_M | T_u (eq 43), % |\n|---|---|\n";
  for (double rm : {0.0, 1.0, 3.0, 5.0, 10.0, 25.0, 50.0, 100.0}) {
    md << "| " << rm << " | " << fmt(core::update_start_percent(rm)) << " |\n";
  }
  md << "\n| Δe, % of arm length | k_T (eq 44) |\n|---|---|\n";
  for (double de : {0.0, 50.0, 100.0, 150.0, 200.0}) {
    md << "| " << de << " | " << fmt(core::distance_factor(de), "%.3f") << " |\n";
  }
  md << "\nThe update sequence (eqs 45–50) at Δe = 100 %:\n\n| R_M | T_u after k_T | updates (%) "
        "|\n|---|---|---|\n";
  for (double rm : {3.0, 25.0, 100.0}) {
    const core::HeuristicSequence seq = core::heuristic_sequence(rm, 100.0);
    md << "| " << rm << " | " << fmt(seq.t_u_percent) << " | ";
    for (std::size_t i = 0; i < seq.times_percent.size(); ++i) {
      md << (i ? ", " : "") << fmt(seq.times_percent[i], "%.1f");
    }
    md << " |\n";
  }
  md << "\nThe worked values of docs/paper-reading.md §8 (R_M = 3: T_u = 59.53, 14 updates "
        "from 56.42 % to 96 %; R_M = 25: T_u = 78.98, 6 updates from 74.88 % to 96 %) are "
        "unit tests.\n\n";
}

// ---- the claims, one paragraph each (paper_claims.hpp judges them) ---------

void updating_claim(std::ostringstream& md, const ReproductionResults& r) {
  const UpdatingClaim c = judge_updating(r.table_ii, r.table_ii_no_update);
  md << "1. *Updating cuts the error by an order of magnitude against no update.* "
     << verdict(c.holds) << ": on the R_M = 3 grid the mean first-movement error is "
     << fmt(c.mean_with_cm, "%.1f") << " cm with the heuristic updates against "
     << fmt(c.mean_without_cm, "%.1f") << " cm without (ratio " << fmt(c.ratio)
     << "); at (0, 100) cm the miss without updates is "
     << fmt(first_error_cm(r.timing[kNoUpdate]), "%.0f") << " cm (paper ≈ 190 cm).\n";
}

void timing_claim(std::ostringstream& md, const ReproductionResults& r) {
  const TimingClaim c = judge_timing(r.timing);
  md << "2. *Early multiple updates beat a single late one, and earlier beats later.* "
     << verdict(c.holds) << ": one update at 80 % leaves " << fmt(c.single_cm, "%.1f")
     << " cm, updates every 2.5 % from 80 % leave " << fmt(c.from_80_cm, "%.1f")
     << " cm, from 60 % " << fmt(c.from_60_cm, "%.1f") << " cm (paper 100, 41 and 23 cm).\n";
}

void mass_ratio_claim(std::ostringstream& md, const ReproductionResults& r) {
  md << "3. *The error falls as R_M rises.* "
     << verdict(error_falls_with_mass_ratio(r.mean_first_error_cm))
     << ": mean first-movement error over the "
     << "grid (heuristic updates)";
  for (std::size_t i = 0; i < kScanMassRatios.size(); ++i) {
    md << (i ? "," : "") << " R_M = " << kScanMassRatios[i] << ": "
       << fmt(r.mean_first_error_cm[i], "%.1f") << " cm";
  }
  md << ".\n";
}

void servoing_claim(std::ostringstream& md, const ReproductionResults& r) {
  const ServoingClaim c = judge_servoing(r.table_i, r.table_ii);
  md << "4. *Servoing converges below 1 cm wherever the target stays reachable.* "
     << verdict(c.holds) << ": " << c.reached << " of the " << c.reachable
     << " runs of Tables I and II that never left the "
     << "workspace reached 1 cm within 5 servos";
  if (c.numerical > 0) {
    md << " (" << c.numerical << " ended as numerical failures: the servo became unstable)";
  }
  md << ".\n";
}

void eoc_claim(std::ostringstream& md, const ReproductionResults& r) {
  const EocClaim c = judge_eoc(r.table_iii);
  md << "5. *EOC saves servos for the large movements.* " << verdict(c.holds)
     << ": at the two Table III "
     << "points EOC on every servo is better than EOC off at " << c.better
     << " of 2 (see Table III above).\n";
}

void unreachable_claim(std::ostringstream& md, const ReproductionResults& r) {
  const UnreachableClaim c = judge_unreachable(r.table_i, r.table_ii);
  md << "6. *Unreachable targets are detected and stop the run.* " << verdict(c.holds) << ": "
     << c.unreachable << " runs left the workspace (the paper: 3 at R_M = 3, none at 25), and each "
     << "stopped at the movement where it happened.\n";
}

void fig13_claim(std::ostringstream& md, const ReproductionResults& r) {
  // (0, 100) cm, 2.5 % spacing: the non-degenerate target.
  const Fig13Claim c = judge_fig13(r.fig13_cm[1][0]);
  md << "7. *(Fig. 13) The error is flat for starts between 20 % and 60 % and rises sharply after "
        "75 %; the best start is about 50–65 %.* "
     << verdict(c.holds)
     << " on the shape: at (0, 100) cm with 2.5 % spacing the error stays within "
     << fmt(c.low_cm, "%.1f") << "–" << fmt(c.high_cm, "%.1f")
     << " cm for starts of 20–60 % and reaches " << fmt(c.at_90_cm, "%.1f")
     << " cm at 90 %; but our minimum is at the earliest start (" << c.best_start_percent
     << " %), so in this set-up anything up to ~60 % is as good, and the "
        "paper's 50–65 % is the latest start that costs little, not a distinct optimum. The "
        "shoulder cell (0, 0) is noisy, as a degenerate cell should be.\n\n";
}

void claims(std::ostringstream& md, const ReproductionResults& r) {
  md << "## The paper's claims, one by one\n\n";
  updating_claim(md, r);
  timing_claim(md, r);
  mass_ratio_claim(md, r);
  servoing_claim(md, r);
  eoc_claim(md, r);
  unreachable_claim(md, r);
  fig13_claim(md, r);
  md << "Why numbers differ: the paper's initial configuration, target frame, servo gains and "
        "control rate are not stated; this build uses the defaults of docs/paper-reading.md "
        "and was not tuned to the paper's numbers. Compare trends and orders of magnitude, not "
        "digits.\n";
}

}  // namespace

std::string reproduction_markdown(const ReproductionResults& results, int scenarios) {
  std::ostringstream md;
  md << "# The paper reproduced\n\n"
     << "Generated by `floatarm reproduce` (do not edit by hand): every number below "
        "was simulated by this build; the paper's printed values stand beside ours. "
     << scenarios << " scenarios.\n\n";
  setup(md);
  tables_i_and_ii(md, results);
  table_iii(md, results);
  timing(md, results);
  fig13(md, results);
  servoing(md, results);
  formulas(md);
  claims(md, results);
  return md.str();
}

}  // namespace floatarm::study
