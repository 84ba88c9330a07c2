#pragma once
// The paper's claims (Carter & Cherchas 1998, §8–10) judged on simulated
// results. ReproductionResults is what the reproduction ran, as plain
// results; each judge_* function is a pure function of some of them that says
// whether one claim holds and with which figures. paper_reproduction.hpp runs
// the scenarios and prints the verdicts; tests judge made-up results.

#include <array>

#include "floatarm/core/scenario_result.hpp"

namespace floatarm::study {

// The paper's 5 × 5 target grid of Tables I and II, in cm. A grid of results is
// indexed [row][col] as the paper prints it: target x = kPaperGridCm[col],
// y = kPaperGridCm[4 − row] (the first row is y = 200 cm).
inline constexpr std::array<double, 5> kPaperGridCm = {-200, -100, 0, 100, 200};
using TargetGridResults = std::array<std::array<core::ScenarioResult, 5>, 5>;

// R_M of the error-against-mass-ratio scan (claim 3).
inline constexpr std::array<double, 6> kScanMassRatios = {3, 5, 10, 25, 50, 100};

// Table III: the two targets (x, y in cm), and the three EOC settings run at each.
inline constexpr double kTableIIITargetsCm[2][2] = {{100, 200}, {200, 200}};
enum EocCase { kEocOff, kEocPaperRule, kEocEveryServo, kEocCases };

// §8.2: the update schedules compared at (0, 100) cm, in this order.
enum TimingCase {
  kNoUpdate,     // none
  kOneAt80,      // one update at 80 %
  kTwoFrom80,    // 80 % and 82.5 %
  kEveryFrom80,  // every 2.5 % from 80 % to 97.5 %
  kEveryFrom60,  // every 2.5 % from 60 % to 97.5 %
  kHeuristic,    // the §9.1 heuristic
  kTimingCases
};

// Fig. 13: fixed schedules from a start of 20, 25, …, 90 % to 97.5 %, at two
// targets (x, y in cm) and three spacings (% of the movement).
inline constexpr double kFig13TargetsCm[2][2] = {{0, 0}, {0, 100}};
inline constexpr std::array<double, 3> kFig13SpacingsPercent = {2.5, 5.0, 10.0};
inline constexpr int kFig13Starts = 15;
constexpr int fig13_start_percent(int k) { return 20 + 5 * k; }
// First-movement error (cm) per start; NaN where the movement did not complete.
using Fig13Series = std::array<double, kFig13Starts>;

struct ReproductionResults {
  TargetGridResults table_i;             // R_M = 25
  TargetGridResults table_ii;            // R_M = 3
  TargetGridResults table_ii_no_update;  // R_M = 3 without updates (not in the paper)
  // Mean first-movement error over the grid (cm) per kScanMassRatios: heuristic
  // updates, no servos, over the cells that completed the movement.
  std::array<double, kScanMassRatios.size()> mean_first_error_cm{};
  std::array<std::array<core::ScenarioResult, kEocCases>, 2> table_iii;  // [target][EocCase]
  std::array<core::ScenarioResult, kTimingCases> timing;  // R_M = 3, first movement only
  std::array<std::array<Fig13Series, 3>, 2> fig13_cm{};   // [target][spacing], R_M = 3
};

// The error after the first movement in cm; NaN when it did not complete.
double first_error_cm(const core::ScenarioResult& result);

// 1. Updating cuts the error by an order of magnitude against no update: over
// the cells of the R_M = 3 grid that completed the first movement both ways,
// the mean first-movement error with updates is below 0.2 of the mean without.
struct UpdatingClaim {
  double mean_with_cm = 0.0;
  double mean_without_cm = 0.0;
  double ratio = 0.0;  // with / without
  bool holds = false;
};
UpdatingClaim judge_updating(const TargetGridResults& with, const TargetGridResults& without);

// 2. Early multiple updates beat a single late one, and earlier beats later
// (§8.2): every 2.5 % from 60 % leaves less than one update at 80 % and less
// than every 2.5 % from 80 %.
struct TimingClaim {
  double single_cm = 0.0;   // kOneAt80
  double from_80_cm = 0.0;  // kEveryFrom80
  double from_60_cm = 0.0;  // kEveryFrom60
  bool holds = false;
};
TimingClaim judge_timing(const std::array<core::ScenarioResult, kTimingCases>& timing);

// 3. The error falls as R_M rises: each mass ratio's mean below the lighter one's.
bool error_falls_with_mass_ratio(const std::array<double, kScanMassRatios.size()>& mean_cm);

// 4. Servoing converges below the tolerance wherever the target stays
// reachable: every run of Tables I and II that never left the workspace (nor
// hit a joint limit) ends Reached.
struct ServoingClaim {
  int reachable = 0;  // runs neither Unreachable nor JointLimit
  int reached = 0;
  int numerical = 0;  // of the reachable, ended by a numerical failure
  bool holds = false;
};
ServoingClaim judge_servoing(const TargetGridResults& table_i, const TargetGridResults& table_ii);

// 5. EOC saves servos for the large movements: at both Table III targets EOC
// on every servo does better than EOC off (eoc_does_better).
struct EocClaim {
  int better = 0;  // of the 2 targets
  bool holds = false;
};
// Better: reaches where off does not, or ends the same way with fewer servos,
// or ends closer with no more servos.
bool eoc_does_better(const core::ScenarioResult& off, const core::ScenarioResult& on);
EocClaim judge_eoc(const std::array<std::array<core::ScenarioResult, kEocCases>, 2>& table_iii);

// 6. Unreachable targets are detected and stop the run: every run of Tables I
// and II that ended Unreachable ended in the movement where it was found (its
// last movement).
struct UnreachableClaim {
  int unreachable = 0;
  int stopped = 0;  // of those, ended at their last movement
  bool holds = false;
};
UnreachableClaim judge_unreachable(const TargetGridResults& table_i,
                                   const TargetGridResults& table_ii);

// 7. Fig. 13: the error is flat for starts of 20–60 % (the largest within 1.5
// times the smallest) and rises sharply after 75 % (at 90 % more than twice
// the error at 60 %). Judged on one series (the reproduction's: (0, 100) cm,
// 2.5 % spacing, the non-degenerate target).
struct Fig13Claim {
  double low_cm = 0.0;   // smallest error for starts of 20–60 %
  double high_cm = 0.0;  // largest
  double at_90_cm = 0.0;
  int best_start_percent = 0;
  bool flat = false;
  bool rising = false;
  bool holds = false;  // flat and rising
};
Fig13Claim judge_fig13(const Fig13Series& series_cm);

// The start (%) with the lowest finite error; the first start when none is finite.
int best_start_percent(const Fig13Series& series_cm);

}  // namespace floatarm::study
