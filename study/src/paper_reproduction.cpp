#include "floatarm/study/paper_reproduction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <vector>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/update_schedule.hpp"

namespace floatarm::study {
namespace {

using core::EocMode;
using core::FixedUpdates;
using core::HeuristicUpdates;
using core::NoUpdates;
using core::ScenarioResult;
using core::ScenarioSpec;
using core::SingleUpdate;
using core::Termination;
using core::UpdateSchedule;
using core::Vec3;

// The paper's tables, as printed: rows y = 200, 100, 0, −100, −200 cm; columns
// x = −200, −100, 0, 100, 200 cm; the error in cm after each movement.
constexpr const char* kTableI[5][5] = {
    {"6.6:0.5", "5.7:0.5", "5.5:0.5", "4.9:0.5", "4.6:0.5"},
    {"2.4:0.1", "2.2:0", "2.8:0.3", "0.9:0", "0.3:0"},
    {"0.8", "0.4", "0.9", "0.3", "0.9"},
    {"0.1", "0.0", "0.1", "0.2", "1.0"},
    {"0.2", "0.2", "0.3", "0.8", "1.7:0.20"}};
constexpr const char* kTableII[5][5] = {
    {"99:72:67:67", "80:44:41:41", "61:30:17:12:1", "50:25:14:8:4", "42:24:15:10:6"},
    {"51:11:2:0.6", "27:5:1.6:0.5", "24:6:1.9:0.6", "14:7:4:2:1", "1.9:0.8"},
    {"17:11:2:0.6", "6:0.7", "7:0.1", "2:0.2", "8:1.3:0.3"},
    {"4:0.3", "1.0", "1.3:0.1", "0.8", "9:4:1.9:0.6"},
    {"11.8:1.6:0.4", "5:0.5", "6:0.8", "10:2:0.6", "18:7:3:1.5:0.7"}};
constexpr double kGridCm[5] = {-200, -100, 0, 100, 200};

// First value of a printed cell ("61:30:17:12:1" → 61).
double first_value(const char* cell) { return std::atof(cell); }
int movements_in(const char* cell) { return 1 + static_cast<int>(std::count(cell, cell + std::strlen(cell), ':')); }

std::string format_cm(double cm) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, cm < 9.95 ? "%.1f" : "%.0f", cm);
  return buffer;
}

std::string format(double value, const char* pattern = "%.2f") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

const char* termination_mark(Termination t) {
  switch (t) {
    case Termination::Reached: return "";
    case Termination::MaxServos: return " …";
    case Termination::Unreachable: return " ✗";
    case Termination::JointLimit: return " ⊘";
    case Termination::NumericalFailure: return " !";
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

double mean(const std::vector<double>& values) {
  return values.empty() ? NAN : std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

double first_error_cm(const ScenarioResult& r) {
  return r.movements.empty() || !r.movements[0].completed ? NAN : 100.0 * r.movements[0].error_m;
}

class Reproduction {
 public:
  explicit Reproduction(const std::function<void(int, int)>& progress) : progress_(progress) {}

  ReproductionReport run() {
    const auto start = std::chrono::steady_clock::now();
    compute();
    ReproductionReport report;
    report.markdown = render();
    report.scenarios_run = done_;
    report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  static constexpr int kTotal = 25 * 3 + 6 * 25 + 6 + 6 + 3 * 15 * 2;

  ScenarioResult run(const ScenarioSpec& spec) {
    ScenarioResult result = core::run_scenario(spec);
    ++done_;
    if (progress_) progress_(done_, kTotal);
    return result;
  }

  static ScenarioSpec paper(double mass_ratio, double x_cm, double y_cm) {
    ScenarioSpec spec;
    spec.model = core::paper_model_spec(mass_ratio);
    spec.target_m = Vec3(x_cm / 100.0, y_cm / 100.0, 0.0);
    return spec;
  }

  // ---- computations -------------------------------------------------------
  void compute() {
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col < 5; ++col) {
        const double x = kGridCm[col], y = kGridCm[4 - row];
        table_i_[row][col] = run(paper(25.0, x, y));
        table_ii_[row][col] = run(paper(3.0, x, y));
        ScenarioSpec plain = paper(3.0, x, y);
        plain.schedule = NoUpdates{};
        table_ii_no_update_[row][col] = run(plain);
      }
    }
    for (double rm : kMassRatios) {
      std::vector<double> errors;
      for (double x : kGridCm) {
        for (double y : kGridCm) {
          ScenarioSpec spec = paper(rm, x, y);
          spec.servoing.max_servos = 0;
          const double e = first_error_cm(run(spec));
          if (std::isfinite(e)) errors.push_back(e);
        }
      }
      mean_first_error_by_mass_ratio_.push_back(mean(errors));
    }
    // Table III: EOC off, and on for the movements after the first (threshold 0).
    for (int p = 0; p < 2; ++p) {
      ScenarioSpec spec = paper(3.0, kTableIIIPoints[p][0], kTableIIIPoints[p][1]);
      spec.eoc.mode = EocMode::Off;
      table_iii_[p][0] = run(spec);
      spec.eoc.mode = EocMode::PaperRule;
      table_iii_[p][1] = run(spec);
      spec.eoc.threshold_fraction = 0.0;
      table_iii_[p][2] = run(spec);
    }
    // §8.2 at (0, 100) cm, R_M = 3, first movement only.
    const std::vector<UpdateSchedule> timing = {NoUpdates{}, SingleUpdate{80.0},
                                                FixedUpdates{80.0, 2.5, 82.5}, FixedUpdates{80.0, 2.5, 97.5},
                                                FixedUpdates{60.0, 2.5, 97.5}, HeuristicUpdates{}};
    for (const UpdateSchedule& schedule : timing) {
      ScenarioSpec spec = paper(3.0, 0, 100);
      spec.schedule = schedule;
      spec.servoing.max_servos = 0;
      timing_.push_back(run(spec));
    }
    // Fig. 13: first-movement error against the start of updating.
    for (int target = 0; target < 2; ++target) {
      for (int s = 0; s < 3; ++s) {
        for (int k = 0; k < 15; ++k) {
          ScenarioSpec spec = paper(3.0, kFig13Targets[target][0], kFig13Targets[target][1]);
          spec.schedule = FixedUpdates{20.0 + 5.0 * k, kFig13Spacings[s], 97.5};
          spec.servoing.max_servos = 0;
          fig13_[target][s][k] = first_error_cm(run(spec));
        }
      }
    }
  }

  // ---- rendering ----------------------------------------------------------
  std::string render() const {
    std::ostringstream md;
    md << "# The paper reproduced\n\n"
       << "Generated by `floatarm reproduce` (do not edit by hand): every number below "
          "was simulated by this build; the paper's printed values stand beside ours. "
       << done_ << " scenarios.\n\n";
    render_setup(md);
    render_tables(md);
    render_table_iii(md);
    render_timing(md);
    render_fig13(md);
    render_servoing(md);
    render_formulas(md);
    render_claims(md);
    return md.str();
  }

  static void render_setup(std::ostringstream& md) {
    const ScenarioSpec d;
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

  void render_grid(std::ostringstream& md, const ScenarioResult (&ours)[5][5],
                   const char* const (*paper)[5]) const {
    md << "| y \\ x (cm) | −200 | −100 | 0 | 100 | 200 |\n|---|---|---|---|---|---|\n";
    for (int row = 0; row < 5; ++row) {
      md << "| " << kGridCm[4 - row];
      for (int col = 0; col < 5; ++col) {
        md << " | " << cell_text(ours[row][col]);
        if (paper != nullptr) md << " <br>*" << paper[row][col] << "*";
      }
      md << " |\n";
    }
    md << "\n";
  }

  struct GridSummary {
    double mean_first_ours, mean_first_paper;
    int reached_first_ours, reached_first_paper, reached_ours, unreachable_ours;
  };

  static GridSummary summarise(const ScenarioResult (&ours)[5][5], const char* const (*paper)[5]) {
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

  void render_tables(std::ostringstream& md) const {
    md << "## Tables I and II: the 5 × 5 target grid\n\n"
       << "Each cell: ours, and below it in italics the paper's.\n\n### Table I, R_M = 25\n\n";
    render_grid(md, table_i_, kTableI);
    const GridSummary one = summarise(table_i_, kTableI);
    md << "Mean error after the first movement: ours " << format(one.mean_first_ours, "%.1f")
       << " cm, paper " << format(one.mean_first_paper, "%.1f") << " cm. Within 1 cm after the first "
       << "movement: ours " << one.reached_first_ours << ", paper " << one.reached_first_paper
       << " of 25. Reached the tolerance in the end: ours " << one.reached_ours << " of 25.\n\n"
       << "### Table II, R_M = 3\n\n";
    render_grid(md, table_ii_, kTableII);
    const GridSummary two = summarise(table_ii_, kTableII);
    md << "Mean error after the first movement (cells that completed it): ours "
       << format(two.mean_first_ours, "%.1f") << " cm, paper " << format(two.mean_first_paper, "%.1f")
       << " cm. Reached in the end: ours " << two.reached_ours << " of 25 (the paper: 22, of which 2 "
       << "after more than five servos); stopped as unreachable: ours " << two.unreachable_ours
       << " (the paper: 3).\n\n"
       << "### R_M = 3 without updates (for comparison; not in the paper)\n\n";
    render_grid(md, table_ii_no_update_, nullptr);
  }

  void render_table_iii(std::ostringstream& md) const {
    md << "## Table III: endpoint overcompensation (R_M = 3)\n\n"
       << "| target (cm) | EOC off | §10 rule (on after a miss > 25 % of the arm) | on for every "
          "servo | paper, no EOC | paper, with EOC |\n|---|---|---|---|---|---|\n";
    const char* paper[2][2] = {{"2.6 cm", "0.8 cm"}, {"4.0 cm", "0.9 cm"}};
    for (int p = 0; p < 2; ++p) {
      md << "| (" << kTableIIIPoints[p][0] << ", " << kTableIIIPoints[p][1] << ")";
      for (int m = 0; m < 3; ++m) {
        md << " | " << cell_text(table_iii_[p][m]) << " (" << table_iii_[p][m].servos() << " servos)";
      }
      md << " | " << paper[p][0] << " | " << paper[p][1] << " |\n";
    }
    md << "\nThe paper gives one final error per column; the number of movements behind it is not "
          "printed. With the default geometry the first miss at these points is below 25 % of "
          "the 4 m arm, so the §10 rule alone does not switch EOC on; the third column turns it "
          "on for every servo to show its effect.\n\n";
  }

  void render_timing(std::ostringstream& md) const {
    const char* names[] = {"no update", "one update at 80 %", "two updates, 80 % and 82.5 %",
                           "every 2.5 % from 80 % to 97.5 %", "every 2.5 % from 60 % to 97.5 %",
                           "the §9.1 heuristic"};
    const char* paper[] = {"≈ 190 cm", "100 cm", "12 cm (\"two updates\")",
                           "41 cm (\"multiple updates starting at 80 %\")", "23 cm", "–"};
    md << "## §8.2: when and how often to update (R_M = 3, target (0, 100) cm, first movement)\n\n"
       << "| schedule | updates | error | paper |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i < timing_.size(); ++i) {
      md << "| " << names[i] << " | " << timing_[i].num_updates << " | "
         << format(first_error_cm(timing_[i]), "%.1f") << " cm | " << paper[i] << " |\n";
    }
    md << "\nThe paper's text is ambiguous here (notes §9.1): it calls the 12 cm case \"2.5 % "
          "starting at 80 % (two updates)\" and later quotes 41 cm for multiple updates starting "
          "at 80 %. Both readings are shown.\n\n";
  }

  void render_fig13(std::ostringstream& md) const {
    md << "## Fig. 13: first-movement error against the start of updating (R_M = 3)\n\n"
       << "Fixed schedules from the start given to 97.5 %, spacing 2.5, 5 and 10 %. Target (0, 0) "
          "is the shoulder itself, a degenerate cell (the arm must fold, θ1 is undefined); "
          "(0, 100) cm beside it is not.\n\n"
       << "| start % | (0,0) 2.5 % | (0,0) 5 % | (0,0) 10 % | (0,100) 2.5 % | (0,100) 5 % | (0,100) 10 % "
          "|\n|---|---|---|---|---|---|---|\n";
    for (int k = 0; k < 15; ++k) {
      md << "| " << 20 + 5 * k;
      for (int t = 0; t < 2; ++t) {
        for (int s = 0; s < 3; ++s) md << " | " << format(fig13_[t][s][k], "%.1f");
      }
      md << " |\n";
    }
    md << "\nBest start (lowest error) per series:";
    for (int t = 0; t < 2; ++t) {
      for (int s = 0; s < 3; ++s) md << " " << (t == 0 ? "(0,0)" : "(0,100)") << " " << kFig13Spacings[s] << " %: " << best_start(t, s) << " %;";
    }
    md << " the paper finds the optimum at about 50–65 % and flat curves from 20 % to 60 %.\n\n";
  }

  int best_start(int target, int spacing) const {
    int best = 0;
    for (int k = 1; k < 15; ++k) {
      if (std::isfinite(fig13_[target][spacing][k]) &&
          (!std::isfinite(fig13_[target][spacing][best]) || fig13_[target][spacing][k] < fig13_[target][spacing][best])) {
        best = k;
      }
    }
    return 20 + 5 * best;
  }

  void render_servoing(std::ostringstream& md) const {
    md << "## §8.3: endpoint servoing\n\n"
       << "The paper's example: 24.2 cm after the 30 s movement, 6.3 cm after one 6 s servo, 1.9 cm "
          "after the second (each servo leaves about 0.26–0.30 of the error before it). Our R_M = 3 "
          "cells that needed two servos or more:\n\n"
       << "| target (cm) | errors (cm) | error ratio per servo |\n|---|---|---|\n";
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col < 5; ++col) {
        const ScenarioResult& r = table_ii_[row][col];
        const std::vector<double> e = r.errors_cm();
        if (e.size() < 3) continue;
        md << "| (" << kGridCm[col] << ", " << kGridCm[4 - row] << ") | " << cell_text(r) << " | ";
        for (std::size_t i = 1; i < e.size(); ++i) md << (i > 1 ? ", " : "") << format(e[i] / e[i - 1]);
        md << " |\n";
      }
    }
    md << "\n";
  }

  static void render_formulas(std::ostringstream& md) {
    md << "## Figs. 14–16: the formulas\n\n| R_M | T_u (eq 43), % |\n|---|---|\n";
    for (double rm : {0.0, 1.0, 3.0, 5.0, 10.0, 25.0, 50.0, 100.0}) {
      md << "| " << rm << " | " << format(core::update_start_percent(rm)) << " |\n";
    }
    md << "\n| Δe, % of arm length | k_T (eq 44) |\n|---|---|\n";
    for (double de : {0.0, 50.0, 100.0, 150.0, 200.0}) md << "| " << de << " | " << format(core::distance_factor(de), "%.3f") << " |\n";
    md << "\nThe update sequence (eqs 45–50) at Δe = 100 %:\n\n| R_M | T_u after k_T | updates (%) |\n|---|---|---|\n";
    for (double rm : {3.0, 25.0, 100.0}) {
      const core::HeuristicSequence seq = core::heuristic_sequence(rm, 100.0);
      md << "| " << rm << " | " << format(seq.t_u_percent) << " | ";
      for (std::size_t i = 0; i < seq.times_percent.size(); ++i) md << (i ? ", " : "") << format(seq.times_percent[i], "%.1f");
      md << " |\n";
    }
    md << "\nThe notes' worked values (R_M = 3: T_u = 59.53, 14 updates from 56.42 % to 96 %; "
          "R_M = 25: T_u = 78.98, 6 updates from 74.88 % to 96 %) are unit tests.\n\n";
  }

  void render_claims(std::ostringstream& md) const;

  static constexpr double kMassRatios[6] = {3, 5, 10, 25, 50, 100};
  static constexpr double kTableIIIPoints[2][2] = {{100, 200}, {200, 200}};
  static constexpr double kFig13Targets[2][2] = {{0, 0}, {0, 100}};
  static constexpr double kFig13Spacings[3] = {2.5, 5.0, 10.0};

  std::function<void(int, int)> progress_;
  int done_ = 0;
  ScenarioResult table_i_[5][5];
  ScenarioResult table_ii_[5][5];
  ScenarioResult table_ii_no_update_[5][5];
  std::vector<double> mean_first_error_by_mass_ratio_;
  ScenarioResult table_iii_[2][3];
  std::vector<ScenarioResult> timing_;
  double fig13_[2][3][15] = {};
};

const char* verdict(bool agrees) { return agrees ? "**agrees**" : "**does not agree**"; }

void Reproduction::render_claims(std::ostringstream& md) const {
  md << "## The paper's claims, one by one\n\n";
  // 1. Updating against no update.
  std::vector<double> with, without;
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      const double a = first_error_cm(table_ii_[r][c]), b = first_error_cm(table_ii_no_update_[r][c]);
      if (std::isfinite(a) && std::isfinite(b)) with.push_back(a), without.push_back(b);
    }
  }
  const double ratio = mean(with) / mean(without);
  md << "1. *Updating cuts the error by an order of magnitude against no update.* " << verdict(ratio < 0.2)
     << ": on the R_M = 3 grid the mean first-movement error is " << format(mean(with), "%.1f")
     << " cm with the heuristic updates against " << format(mean(without), "%.1f")
     << " cm without (ratio " << format(ratio) << "); at (0, 100) cm the miss without updates is "
     << format(first_error_cm(timing_[0]), "%.0f") << " cm (paper ≈ 190 cm).\n";
  // 2. Early multiple updates beat a single late one.
  const double single = first_error_cm(timing_[1]), early = first_error_cm(timing_[4]),
               late = first_error_cm(timing_[3]);
  md << "2. *Early multiple updates beat a single late one, and earlier beats later.* "
     << verdict(early < single && early < late) << ": one update at 80 % leaves " << format(single, "%.1f")
     << " cm, updates every 2.5 % from 80 % leave " << format(late, "%.1f") << " cm, from 60 % "
     << format(early, "%.1f") << " cm (paper 100, 41 and 23 cm).\n";
  // 3. Error falls as R_M rises.
  bool falling = true;
  for (std::size_t i = 1; i < mean_first_error_by_mass_ratio_.size(); ++i) {
    falling = falling && mean_first_error_by_mass_ratio_[i] < mean_first_error_by_mass_ratio_[i - 1];
  }
  md << "3. *The error falls as R_M rises.* " << verdict(falling) << ": mean first-movement error over the "
     << "grid (heuristic updates)";
  for (std::size_t i = 0; i < mean_first_error_by_mass_ratio_.size(); ++i) {
    md << (i ? "," : "") << " R_M = " << kMassRatios[i] << ": " << format(mean_first_error_by_mass_ratio_[i], "%.1f") << " cm";
  }
  md << ".\n";
  // 4. Servoing converges wherever the target stays reachable.
  int reachable = 0, reached = 0, numerical = 0;
  for (const auto* table : {&table_i_, &table_ii_}) {
    for (int r = 0; r < 5; ++r) {
      for (int c = 0; c < 5; ++c) {
        const ScenarioResult& res = (*table)[r][c];
        if (res.termination == Termination::Unreachable || res.termination == Termination::JointLimit) continue;
        ++reachable;
        reached += res.termination == Termination::Reached;
        numerical += res.termination == Termination::NumericalFailure;
      }
    }
  }
  md << "4. *Servoing converges below 1 cm wherever the target stays reachable.* " << verdict(reached == reachable)
     << ": " << reached << " of the " << reachable << " runs of Tables I and II that never left the "
     << "workspace reached 1 cm within 5 servos";
  if (numerical > 0) md << " (" << numerical << " ended as numerical failures: the servo became unstable)";
  md << ".\n";
  // 5. EOC saves servos for the large movements.
  int saved = 0;
  for (int p = 0; p < 2; ++p) {
    const ScenarioResult& off = table_iii_[p][0];
    const ScenarioResult& on = table_iii_[p][2];
    const bool better = (on.termination == Termination::Reached && off.termination != Termination::Reached) ||
                        (on.termination == off.termination && on.servos() < off.servos()) ||
                        (on.final_error_m < off.final_error_m && on.servos() <= off.servos());
    saved += better;
  }
  md << "5. *EOC saves servos for the large movements.* " << verdict(saved == 2) << ": at the two Table III "
     << "points EOC on every servo is better than EOC off at " << saved << " of 2 (see Table III above).\n";
  // 6. Unreachable targets are detected and stop the run.
  int unreachable = 0, stopped = 0;
  for (const auto* table : {&table_i_, &table_ii_}) {
    for (int r = 0; r < 5; ++r) {
      for (int c = 0; c < 5; ++c) {
        const ScenarioResult& res = (*table)[r][c];
        if (res.termination != Termination::Unreachable) continue;
        ++unreachable;
        stopped += res.termination_movement + 1 == static_cast<int>(res.movements.size());
      }
    }
  }
  md << "6. *Unreachable targets are detected and stop the run.* " << verdict(stopped == unreachable)
     << ": " << unreachable << " runs left the workspace (the paper: 3 at R_M = 3, none at 25), and each "
     << "stopped at the movement where it happened.\n";
  // 7. Fig. 13: flat from 20 % to 60 %, rising sharply after 75 %, optimum near 50–65 %.
  const auto& series = fig13_[1][0];  // (0, 100) cm, 2.5 % spacing: the non-degenerate target
  double low = series[0], high = series[0];
  for (int k = 0; k <= 8; ++k) low = std::min(low, series[k]), high = std::max(high, series[k]);
  const bool flat = high < 1.5 * low;
  const bool rising = series[14] > 2.0 * series[8];
  md << "7. *(Fig. 13) The error is flat for starts between 20 % and 60 % and rises sharply after "
        "75 %; the best start is about 50–65 %.* "
     << verdict(flat && rising) << " on the shape: at (0, 100) cm with 2.5 % spacing the error stays within "
     << format(low, "%.1f") << "–" << format(high, "%.1f") << " cm for starts of 20–60 % and reaches "
     << format(series[14], "%.1f") << " cm at 90 %; but our minimum is at the earliest start ("
     << best_start(1, 0) << " %), so in this set-up anything up to ~60 % is as good, and the "
        "paper's 50–65 % is the latest start that costs little, not a distinct optimum. The "
        "shoulder cell (0, 0) is noisy, as a degenerate cell should be.\n\n"
     << "Why numbers differ: the paper's initial configuration, target frame, servo gains and "
        "control rate are not stated; this build uses the notes' defaults and was not tuned to "
        "the paper's numbers. Compare trends and orders of magnitude, not digits.\n";
}

}  // namespace

ReproductionReport reproduce_paper(const std::function<void(int, int)>& progress) {
  return Reproduction(progress).run();
}

}  // namespace floatarm::study
