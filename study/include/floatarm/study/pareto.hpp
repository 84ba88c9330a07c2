#pragma once
// Pareto fronts of objective vectors, every objective minimised (issue 14
// §3): which evaluations are non-dominated, and the hypervolume a front
// dominates up to a reference point, the usual single figure for how good a
// front is and how it grows over a study.
//
// Hypervolume: the Lebesgue measure of the union of the boxes [p, r] over the
// front's points p that are below the reference r in every objective (points
// that are not add nothing). Computed exactly by slicing (Zitzler's HSO,
// While et al. 2006): sort by the last objective, and sum over the slabs
// between consecutive values the (m - 1)-dimensional hypervolume of the
// points below the slab, times its thickness; two objectives are one sweep.
// O(n^(m-1)) for n points in m objectives: fine for the fronts of a study
// (tens to hundreds of points, two to four objectives).

#include <cstddef>
#include <vector>

namespace floatarm::study {

using ObjectiveVector = std::vector<double>;  // every component minimised

// a dominates b: no worse in every objective and better in one.
bool dominates(const ObjectiveVector& a, const ObjectiveVector& b);

// The indices of the points no other point dominates, in their order; of
// equal points the first is kept. Points with a non-finite component are left
// out (an infeasible or failed evaluation is not on the front). Throws
// std::invalid_argument when the points' sizes differ.
std::vector<std::size_t> non_dominated(const std::vector<ObjectiveVector>& points);

// The hypervolume dominated by `points` up to `reference` (units: the product
// of the objectives' units). Throws std::invalid_argument for a point whose
// size differs from the reference's or a reference that is not finite.
double hypervolume(const std::vector<ObjectiveVector>& points, const ObjectiveVector& reference);

}  // namespace floatarm::study
