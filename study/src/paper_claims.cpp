#include "floatarm/study/paper_claims.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "floatarm/study/statistics.hpp"

namespace floatarm::study {

using core::ScenarioResult;
using core::Termination;

double first_error_cm(const ScenarioResult& result) {
  if (result.movements.empty() || !result.movements[0].completed) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return 100.0 * result.movements[0].error_m;
}

UpdatingClaim judge_updating(const TargetGridResults& with, const TargetGridResults& without) {
  std::vector<double> errors_with, errors_without;
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      const double a = first_error_cm(with[r][c]), b = first_error_cm(without[r][c]);
      if (std::isfinite(a) && std::isfinite(b)) {
        errors_with.push_back(a);
        errors_without.push_back(b);
      }
    }
  }
  UpdatingClaim claim;
  claim.mean_with_cm = mean(errors_with);
  claim.mean_without_cm = mean(errors_without);
  claim.ratio = claim.mean_with_cm / claim.mean_without_cm;
  claim.holds = claim.ratio < 0.2;
  return claim;
}

TimingClaim judge_timing(const std::array<ScenarioResult, kTimingCases>& timing) {
  TimingClaim claim;
  claim.single_cm = first_error_cm(timing[kOneAt80]);
  claim.from_80_cm = first_error_cm(timing[kEveryFrom80]);
  claim.from_60_cm = first_error_cm(timing[kEveryFrom60]);
  claim.holds = claim.from_60_cm < claim.single_cm && claim.from_60_cm < claim.from_80_cm;
  return claim;
}

bool error_falls_with_mass_ratio(const std::array<double, kScanMassRatios.size()>& mean_cm) {
  bool falling = true;
  for (std::size_t i = 1; i < mean_cm.size(); ++i) falling = falling && mean_cm[i] < mean_cm[i - 1];
  return falling;
}

ServoingClaim judge_servoing(const TargetGridResults& table_i, const TargetGridResults& table_ii) {
  ServoingClaim claim;
  for (const TargetGridResults* table : {&table_i, &table_ii}) {
    for (const auto& row : *table) {
      for (const ScenarioResult& run : row) {
        if (run.termination == Termination::Unreachable ||
            run.termination == Termination::JointLimit) {
          continue;
        }
        ++claim.reachable;
        claim.reached += run.termination == Termination::Reached;
        claim.numerical += run.termination == Termination::NumericalFailure;
      }
    }
  }
  claim.holds = claim.reached == claim.reachable;
  return claim;
}

bool eoc_does_better(const ScenarioResult& off, const ScenarioResult& on) {
  return (on.termination == Termination::Reached && off.termination != Termination::Reached) ||
         (on.termination == off.termination && on.servos() < off.servos()) ||
         (on.final_error_m < off.final_error_m && on.servos() <= off.servos());
}

EocClaim judge_eoc(const std::array<std::array<ScenarioResult, kEocCases>, 2>& table_iii) {
  EocClaim claim;
  for (const auto& target : table_iii) {
    claim.better += eoc_does_better(target[kEocOff], target[kEocEveryServo]);
  }
  claim.holds = claim.better == 2;
  return claim;
}

UnreachableClaim judge_unreachable(const TargetGridResults& table_i,
                                   const TargetGridResults& table_ii) {
  UnreachableClaim claim;
  for (const TargetGridResults* table : {&table_i, &table_ii}) {
    for (const auto& row : *table) {
      for (const ScenarioResult& run : row) {
        if (run.termination != Termination::Unreachable) continue;
        ++claim.unreachable;
        claim.stopped += run.termination_movement + 1 == static_cast<int>(run.movements.size());
      }
    }
  }
  claim.holds = claim.stopped == claim.unreachable;
  return claim;
}

int best_start_percent(const Fig13Series& series_cm) {
  int best = 0;
  for (int k = 1; k < kFig13Starts; ++k) {
    if (std::isfinite(series_cm[k]) &&
        (!std::isfinite(series_cm[best]) || series_cm[k] < series_cm[best])) {
      best = k;
    }
  }
  return fig13_start_percent(best);
}

Fig13Claim judge_fig13(const Fig13Series& series_cm) {
  constexpr int k60 = 8, k90 = 14;  // starts 60 % and 90 %
  Fig13Claim claim;
  claim.low_cm = claim.high_cm = series_cm[0];
  for (int k = 0; k <= k60; ++k) {
    claim.low_cm = std::min(claim.low_cm, series_cm[k]);
    claim.high_cm = std::max(claim.high_cm, series_cm[k]);
  }
  claim.at_90_cm = series_cm[k90];
  claim.best_start_percent = best_start_percent(series_cm);
  claim.flat = claim.high_cm < 1.5 * claim.low_cm;
  claim.rising = series_cm[k90] > 2.0 * series_cm[k60];
  claim.holds = claim.flat && claim.rising;
  return claim;
}

}  // namespace floatarm::study
