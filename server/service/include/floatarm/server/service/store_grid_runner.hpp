#pragma once
// A study's evaluation grids spread over every worker that shares the store
// (issue 13 §4). The process driving a study (it holds the study's lease)
// turns each grid the optimiser asks for into a sweep of the study
// (Store::study_sweep), whose points every worker claims like any sweep's,
// on any machine. The driver runs points of it too, so a single worker
// still finishes the study, then reads the stored results back as the
// study layer's points (codec::point_result) and the objective is computed
// from them.
//
// The grid's key is the SHA-256 of its stored spec: the same coefficients on
// the same grid are the same sweep. A study resumed by another process after
// its driver died replays its stored evaluations (study.hpp, "Resume") and,
// for the evaluation that was in flight, finds that sweep with the points
// already done; the rest are run, so nothing is computed twice and the
// evaluations equal an uninterrupted run's.

#include <cstdint>
#include <functional>
#include <string>

#include "floatarm/server/store/store.hpp"
#include "floatarm/study/grid_runner.hpp"

namespace floatarm::server::service {

class StoreGridRunner final : public study::GridRunner {
 public:
  // Claims a batch of the sweep's queued points for the driver and runs
  // them, writing their results; false when none was queued.
  using RunSomePoints = std::function<bool(std::int64_t sweep_id)>;
  // Said after a grid's sweep is stored (wakes this process's idle workers;
  // other processes hear of it from the store's notifications or polling).
  using Announce = std::function<void()>;
  // Sets the study's stop token: called when the grid ended because the
  // study's cancel was requested through another process, before this
  // process's heartbeat has told the token, so the study stops now instead
  // of recording the cut-short grid as a failed evaluation.
  using StopStudy = std::function<void()>;

  StoreGridRunner(store::Store& store, std::int64_t study_id, RunSomePoints run_some_points,
                  Announce announce, StopStudy stop_study);

  // Throws when the grid's sweep ended cancelled while the study was not
  // (someone cancelled that sweep alone): an evaluation without its points.
  study::SweepResult run(const study::SweepGrid& grid,
                         const study::CancellationToken& cancel) override;

 private:
  store::Store& store_;
  std::int64_t study_id_;
  RunSomePoints run_some_points_;
  Announce announce_;
  StopStudy stop_study_;
};

}  // namespace floatarm::server::service
