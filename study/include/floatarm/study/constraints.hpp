#pragma once
// Constraints as data (issue 14 §2): inequality constraints on the metrics of
// a training evaluation (metrics.hpp), for example
//   min_c_f_percent  at_least 1               (c_f > 0 at every training point, eq 47)
//   max_num_updates  at_most 20               (NUM_u <= N)
//   mean_energy_J    at_most 2 × the paper's  (EN_j no more than twice the paper's)
//
// Each becomes g_j(x) <= 0 for the optimiser, in the metric's unit:
//   at_most:  g = metric − threshold,   at_least:  g = threshold − metric,
// threshold = limit, or limit × the metric at the paper's coefficients on the
// training grid (reference "paper"). An evaluation is feasible when every
// g_j <= tolerance_j = 1e-6 · max(1, |threshold_j|) (the optimiser, NLopt, is
// given the same tolerances: its iterates approach an active constraint to
// within roundoff from either side); a failed one, or one whose metric is not a
// number, violates each by the optimizer's failed_objective. Only COBYLA, ISRES and AUGLAG take constraints
// (OptimizerSpec is refused otherwise); infeasible evaluations are recorded
// like any other, and the study's best is the best feasible one.

#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/metrics.hpp"
#include "floatarm/study/optimizer_spec.hpp"

namespace floatarm::study {

enum class ConstraintSense { AtMost, AtLeast };
enum class ConstraintReference { Absolute, Paper };

struct ConstraintSpec {
  Metric metric = Metric::MinCf;
  ConstraintSense sense = ConstraintSense::AtMost;
  double limit = 0.0;  // the metric's unit, or a factor of the paper's value
  ConstraintReference reference = ConstraintReference::Absolute;
};

inline constexpr std::size_t kMaxConstraints = 16;

const char* to_string(ConstraintSense sense);          // "at_most", "at_least"
const char* to_string(ConstraintReference reference);  // "absolute", "paper"

// Throws SpecError below `path` (`constraints[1].limit: must be > 0 ...`), and
// when the optimizer (or its polish) cannot take constraints.
void validate(const std::vector<ConstraintSpec>& constraints, const OptimizerSpec& optimizer,
              const std::string& path = "constraints");

bool needs_paper_reference(const std::vector<ConstraintSpec>& constraints);

// The constraints with their thresholds resolved.
class ConstraintSet {
 public:
  ConstraintSet() = default;
  // `paper`: the training components at the paper's coefficients; required
  // (std::invalid_argument otherwise) when a constraint has reference "paper",
  // and its metric must then be finite (std::runtime_error names it).
  ConstraintSet(std::vector<ConstraintSpec> specs, const ObjectiveComponents* paper);

  std::size_t size() const { return specs_.size(); }
  bool empty() const { return specs_.empty(); }
  const std::vector<ConstraintSpec>& specs() const { return specs_; }
  const std::vector<double>& thresholds() const { return thresholds_; }
  std::vector<double> tolerances() const;  // 1e-6 · max(1, |threshold|)
  // Every g_j <= its tolerance (NaN is not feasible); true for no constraints.
  bool feasible(const std::vector<double>& violations) const;

  // g_j for each constraint; `penalty` where the metric is not finite.
  std::vector<double> violations(const ObjectiveComponents& components, double penalty) const;
  std::vector<double> penalties(double penalty) const { return std::vector<double>(size(), penalty); }

 private:
  std::vector<ConstraintSpec> specs_;
  std::vector<double> thresholds_;
};

inline constexpr double kConstraintRelativeTolerance = 1e-6;

}  // namespace floatarm::study
