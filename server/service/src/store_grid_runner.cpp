#include "floatarm/server/service/store_grid_runner.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "floatarm/server/codec/sweep_documents.hpp"
#include "floatarm/study/canonical_spec.hpp"
#include "store_retry.hpp"

namespace floatarm::server::service {
namespace {

// While other workers hold the last points, the driver looks at the sweep
// this often: one row read, a small cost beside a point (milliseconds).
constexpr auto kWaitForOthers = std::chrono::milliseconds(50);

// Sleeps up to `wait` in short steps, returning early once `cancel` is set.
void sleep_unless_cancelled(std::chrono::milliseconds wait, const study::CancellationToken& cancel) {
  constexpr auto kStep = std::chrono::milliseconds(10);
  for (auto slept = std::chrono::milliseconds(0); slept < wait && !cancel.cancelled();
       slept += kStep) {
    std::this_thread::sleep_for(kStep);
  }
}

}  // namespace

StoreGridRunner::StoreGridRunner(store::Store& store, std::int64_t study_id,
                                 RunSomePoints run_some_points, Announce announce,
                                 StopStudy stop_study)
    : store_(store),
      study_id_(study_id),
      run_some_points_(std::move(run_some_points)),
      announce_(std::move(announce)),
      stop_study_(std::move(stop_study)) {}

study::SweepResult StoreGridRunner::run(const study::SweepGrid& grid,
                                        const study::CancellationToken& cancel) {
  const auto started = std::chrono::steady_clock::now();
  const std::string spec_json = codec::encode_sweep(grid.spec());
  std::vector<store::NewPoint> points;
  points.reserve(grid.size());
  for (std::uint64_t i = 0; i < grid.size(); ++i) points.push_back(codec::new_point(grid.point(i)));
  // Every store call waits out a database that is briefly away (store_retry.hpp).
  const std::string grid_key = study::sha256_hex(spec_json);
  const std::int64_t sweep_id = until_the_store_answers(
      cancel, [&] { return store_.study_sweep(study_id_, grid_key, spec_json, points); });
  announce_();

  study::SweepResult result;
  result.total = grid.size();
  std::optional<store::SweepRow> row;
  for (;;) {
    if (cancel.cancelled()) {
      result.cancelled = true;
      return result;
    }
    if (until_the_store_answers(cancel, [&] { return run_some_points_(sweep_id); })) continue;
    row = until_the_store_answers(cancel, [&] { return store_.sweep(sweep_id); });
    if (!row) throw std::runtime_error("the sweep of an evaluation grid is gone");
    if (store::is_final(row->state)) break;
    sleep_unless_cancelled(kWaitForOthers, cancel);  // its last points run elsewhere
  }
  if (row->state == store::State::Cancelled || row->counts.cancelled > 0) {
    if (cancel.cancelled() ||
        until_the_store_answers(cancel, [&] { return store_.study_cancel_requested(study_id_); })) {
      stop_study_();  // the study's cancel cut the grid short: the study stops here
      result.cancelled = true;
      return result;
    }
    throw std::runtime_error("sweep " + std::to_string(sweep_id) +
                             " of this evaluation grid was cancelled");
  }
  const std::vector<store::PointRow> rows =
      until_the_store_answers(cancel, [&] { return store_.finished_points(sweep_id); });
  for (const store::PointRow& point : rows) result.points.push_back(codec::point_result(grid, point));
  for (const study::PointResult& point : result.points) {
    ++result.done;
    if (point.failed) ++result.failed;
    if (point.cached) ++result.cached;
  }
  if (result.done != result.total) {
    throw std::logic_error("sweep " + std::to_string(sweep_id) + " ended with " +
                           std::to_string(result.done) + " of " + std::to_string(result.total) +
                           " points");
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace floatarm::server::service
