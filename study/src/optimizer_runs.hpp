#pragma once
// Private to study/: one optimiser run of a study, the recorder as its
// problem (study.cpp), shared by the single-objective study and the Pareto
// scan (pareto_driver.cpp).

#include <vector>

#include "evaluation_recorder.hpp"
#include "floatarm/study/constraints.hpp"
#include "floatarm/study/optimizer.hpp"

namespace floatarm::study::detail {

// One run of `algorithm` from x; its evaluations are recorded with `phase`.
OptimizerRun run_optimizer(Algorithm algorithm, const StoppingCriteria& stopping, const OptimizerSpec& spec,
                           const OptimizerBox& box, std::vector<double> x, const ConstraintSet& constraints,
                           EvaluationRecorder& recorder, int phase);

}  // namespace floatarm::study::detail
