#pragma once
// Who runs the grid of an objective evaluation (GridObjective): this
// process's threads (run_sweep, when no GridRunner is given), or something
// else that gives the same points. The server's runner spreads each
// evaluation's points over every worker sharing its store, so one study
// uses every machine (issue 13 §4; server/service/store_grid_runner.hpp).
//
// A runner must give each point what evaluate_point gives for it, bit for
// bit: a study's evaluations, and so the optimiser's path, are then the same
// whichever runner computed them.

#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::study {

class GridRunner {
 public:
  virtual ~GridRunner() = default;
  // Every point of `grid`, sorted by index (failed points carry their
  // error), with the counts filled in; or `cancelled` set once `cancel` is
  // (the points are then incomplete). Throws when the grid cannot be run.
  virtual SweepResult run(const SweepGrid& grid, const CancellationToken& cancel) = 0;
};

}  // namespace floatarm::study
