#pragma once
// The objective of a study over a grid of scenarios (issue 4 §2):
//
//   J = S({e_i}) + w_u · mean(NUM_u) + w_E · mean(EN_j) + w_s · mean(servos)
//
// where S is the mean, p90 or max over every point of the sweep and e_i the
// point's error (m): after the first movement (ACC_e of movement 1) or at the
// end. A point's error when the run did not give one:
//   - the first movement ended early (target left the workspace, joint limit,
//     numerical failure): the distance where the run stopped (final_error_m);
//   - the run threw, or the value is not finite: failed_point_error_m.
// The means of NUM_u, EN_j and servos are over the points that ran. Every point
// failing makes the evaluation fail (it throws).

#include <memory>

#include "floatarm/study/evaluation_cache.hpp"
#include "floatarm/study/grid_runner.hpp"
#include "floatarm/study/objective.hpp"
#include "floatarm/study/statistics.hpp"
#include "floatarm/study/sweep_runner.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study {

enum class ErrorMeasure { FirstMovement, Final };

struct ObjectiveSpec {
  ErrorMeasure error = ErrorMeasure::FirstMovement;
  Statistic statistic = Statistic::Mean;
  double num_updates_weight_m = 0.0;   // w_u, m per update
  double energy_weight_m_per_J = 0.0;  // w_E, m per J
  double servos_weight_m = 0.0;        // w_s, m per servo
  // e_i of a point whose run threw: twice the paper arm's reach (8 m), worse
  // than any miss inside the paper's workspace.
  double failed_point_error_m = 8.0;
};

// Throws SpecError below `path` (`objective.servos_weight_m: must be >= 0`).
void validate(const ObjectiveSpec& spec, const std::string& path = "objective");

const char* to_string(ErrorMeasure measure);

// J and every component (the evaluation vector) for finished points of `grid`
// (pure: used by GridObjective and reports). The grid gives each point's
// schedule, for c_f.
ObjectiveValue grid_objective_value(const ObjectiveSpec& spec, const SweepGrid& grid,
                                    const std::vector<PointResult>& points);

struct GridObjectiveOptions {
  unsigned threads = 0;                   // sweep workers, 0 = one per core
  EvaluationCache* cache = nullptr;       // shared across evaluations (and studies)
  SweepProgressSink* progress = nullptr;  // progress inside each evaluation
  // Runs each evaluation's grid instead of run_sweep on `threads` (then
  // `cache` and `progress` are the runner's business); optional.
  GridRunner* runner = nullptr;
};

class GridObjective final : public Objective {
 public:
  // Validates the sweep (SpecError) once; evaluations revalidate with the coefficients set.
  GridObjective(SweepSpec sweep, ObjectiveSpec spec, GridObjectiveOptions options = {});

  ObjectiveValue evaluate(const CoefficientValues& coefficients,
                          const CancellationToken& cancel) override;

  const SweepSpec& sweep() const { return sweep_; }

 private:
  SweepSpec sweep_;
  ObjectiveSpec spec_;
  GridObjectiveOptions options_;
};

}  // namespace floatarm::study
