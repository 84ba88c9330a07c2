#pragma once
// A sweep point between the study layer and the store: a PointResult becomes
// the row's outcome (its whole scenario result as the codec's document, no
// trajectory), and a stored row becomes the same PointResult again, so the
// study layer's aggregates run unchanged on what the server stored.

#include "floatarm/server/store/store.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::server::service {

store::NewPoint new_point(const study::SweepPoint& point);
store::PointOutcome point_outcome(const study::PointResult& result);
// The point as the study layer sees it (grid coordinates from the grid,
// result fields from the stored summary).
study::PointResult rebuild_point_result(const study::SweepGrid& grid, const store::PointRow& row);

}  // namespace floatarm::server::service
