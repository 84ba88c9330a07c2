#pragma once
// Private to study/: a sensitivity study's run (sensitivity_study.hpp).

#include "evaluation_recorder.hpp"
#include "floatarm/study/sensitivity_study.hpp"

namespace floatarm::study::detail {

// Every design point evaluated in order (replayed from the store where it
// has them), then the indices from the store's records.
SensitivityResult run_sensitivity(const SensitivitySpec& spec, const InputBox& box, EvaluationRecorder& recorder,
                                  EvaluationStore& store);

}  // namespace floatarm::study::detail
