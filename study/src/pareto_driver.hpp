#pragma once
// Private to study/: the Pareto scan of pareto_scan.hpp, run by run_study.

#include <vector>

#include "evaluation_recorder.hpp"
#include "floatarm/study/constraints.hpp"
#include "floatarm/study/optimizer.hpp"
#include "floatarm/study/pareto_scan.hpp"

namespace floatarm::study::detail {

// The training objective with its value replaced by the scalarisation of the
// normalised metrics under the current weights; the components unchanged.
class ScalarisedObjective final : public Objective {
 public:
  ScalarisedObjective(Objective& inner, const ParetoSpec& spec, std::vector<double> scales)
      : inner_(inner), spec_(spec), scales_(std::move(scales)) {}

  void set_weights(std::vector<double> weights) { weights_ = std::move(weights); }
  // z_i = f_i / s_i.
  std::vector<double> normalised(const ObjectiveComponents& components) const;

  ObjectiveValue evaluate(const CoefficientValues& coefficients, const CancellationToken& cancel) override;

 private:
  Objective& inner_;
  const ParetoSpec& spec_;
  std::vector<double> scales_;
  std::vector<double> weights_;
};

// s_i: the paper's value, or 1 where it is 0 or not a number.
std::vector<double> pareto_scales(const ParetoSpec& spec, const ObjectiveComponents& paper);

// Every weight's run, warm started from the run before's best; then the
// front, its hypervolume and knee from the store's records. The recorder must
// have been made with `objective`.
ParetoResult run_pareto_scan(const ParetoSpec& spec, const OptimizerSpec& optimizer, const OptimizerBox& box,
                             const std::vector<double>& start, const ConstraintSet& constraints,
                             const ObjectiveComponents& paper, ScalarisedObjective& objective,
                             EvaluationRecorder& recorder, EvaluationStore& store);

}  // namespace floatarm::study::detail
