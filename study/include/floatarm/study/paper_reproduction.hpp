#pragma once
// The paper's results re-run with floatarm (Carter & Cherchas 1998, §8–10):
// Tables I–III, the update-timing cases of §8.2 and Fig. 13, the servoing
// example of §8.3 and the formula values of Figs. 14–16, each beside the
// paper's printed value, and a claim-by-claim reading (paper_claims.hpp).
// `floatarm reproduce` writes the rendered report to docs/paper-reproduction.md.

#include <functional>
#include <string>

#include "floatarm/study/paper_claims.hpp"

namespace floatarm::study {

struct ReproductionReport {
  std::string markdown;  // the whole report
  int scenarios_run = 0;
  double wall_time_s = 0.0;
};

// Runs the reproduction's scenarios on the sweep runner (`threads` workers,
// 0 = one per core). progress(done, total) is called after each scenario, from
// the calling thread.
ReproductionReport reproduce_paper(const std::function<void(int, int)>& progress = {},
                                   unsigned threads = 0);

// The report's markdown for `results`, a pure function of them; `scenarios` is
// the number of runs behind them, as the report's first paragraph states it.
std::string reproduction_markdown(const ReproductionResults& results, int scenarios);

}  // namespace floatarm::study
