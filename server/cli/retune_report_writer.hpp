#pragma once
// `floatarm study --report FILE` on a multi-objective study (one with
// `pareto`): runs the retune report's pieces after the study (the optimisers
// compared, the front's points against the paper's on both grids, the Morris
// design, the schedule bound), each with a progress bar on stderr, then
// writes the report (study::retune_report_markdown) to FILE and the front's
// drawing beside it (retune_front_path).

#include <string>
#include <vector>

#include "floatarm/study/evaluation_cache.hpp"
#include "floatarm/study/retune_report.hpp"
#include "study_report.hpp"

namespace floatarm::server::cli {

// The drawing's path beside the report: "docs/retune-report.md" gives
// "docs/retune-front.svg"; any other "x.md" gives "x-front.svg"; "" for
// standard output ("-").
std::string retune_front_path(const std::string& report_path);

void write_retune_report(const std::string& path, const std::string& spec_path, const study::StudySpec& spec,
                         const study::StudyResult& result, const std::vector<study::EvaluationRecord>& records,
                         study::InMemoryEvaluationCache& cache, unsigned threads, const StudyRunClock& clock,
                         const study::RetuneBudgets& budgets);

}  // namespace floatarm::server::cli
