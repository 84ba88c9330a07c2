#pragma once
// One study driven by one worker: NLopt over the training grid with every
// evaluation a row of the store (so it resumes after a restart), each
// evaluation's grid run by `grids` (store_grid_runner.hpp: over every worker
// sharing the store), progress in the study's row, and the paper-vs-fitted
// result at the end.

#include <cstdint>
#include <string>

#include "floatarm/server/store/store.hpp"
#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/grid_runner.hpp"

namespace floatarm::server::service {

struct StudyRun {
  bool interrupted = false;  // stopped by the shutdown, not by a cancel: to be resumed
  store::StudyOutcome outcome;
};

// Never throws. `cancel` is flipped by a user's cancel or by the shutdown;
// `cancel_requested` tells the two apart afterwards.
StudyRun run_stored_study(store::Store& store, const store::StudyRow& row, study::GridRunner& grids,
                          const study::CancellationToken& cancel);

}  // namespace floatarm::server::service
