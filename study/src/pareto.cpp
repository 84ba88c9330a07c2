#include "floatarm/study/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace floatarm::study {
namespace {

bool finite(const ObjectiveVector& p) {
  return std::all_of(p.begin(), p.end(), [](double v) { return std::isfinite(v); });
}

// The hypervolume of `points` (each strictly below `reference` in every one
// of the first `m` objectives) in those m objectives.
double slice(std::vector<ObjectiveVector> points, const ObjectiveVector& reference, std::size_t m) {
  if (points.empty()) return 0.0;
  const std::size_t last = m - 1;
  std::sort(points.begin(), points.end(),
            [last](const ObjectiveVector& a, const ObjectiveVector& b) { return a[last] < b[last]; });
  if (m == 1) return reference[0] - points.front()[0];
  double volume = 0.0;
  std::vector<ObjectiveVector> below;  // the points under the current slab
  for (std::size_t i = 0; i < points.size(); ++i) {
    below.push_back(points[i]);
    const double top = i + 1 < points.size() ? points[i + 1][last] : reference[last];
    const double thickness = top - points[i][last];
    if (thickness > 0.0) volume += thickness * slice(below, reference, m - 1);
  }
  return volume;
}

}  // namespace

bool dominates(const ObjectiveVector& a, const ObjectiveVector& b) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) better = true;
  }
  return better;
}

std::vector<std::size_t> non_dominated(const std::vector<ObjectiveVector>& points) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i].size() != points[0].size()) {
      throw std::invalid_argument("points[" + std::to_string(i) + "]: " +
                                  std::to_string(points[i].size()) + " objectives, not " +
                                  std::to_string(points[0].size()));
    }
  }
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite(points[i])) continue;
    bool kept = true;
    for (std::size_t j = 0; j < points.size() && kept; ++j) {
      if (j == i || !finite(points[j])) continue;
      // Dominated, or equal to an earlier point.
      if (dominates(points[j], points[i]) || (j < i && points[j] == points[i])) kept = false;
    }
    if (kept) front.push_back(i);
  }
  return front;
}

double hypervolume(const std::vector<ObjectiveVector>& points, const ObjectiveVector& reference) {
  if (reference.empty() || !finite(reference)) {
    throw std::invalid_argument("reference: must be finite, one value per objective");
  }
  std::vector<ObjectiveVector> inside;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != reference.size()) {
      throw std::invalid_argument("points[" + std::to_string(i) + "]: " +
                                  std::to_string(points[i].size()) + " objectives, the reference has " +
                                  std::to_string(reference.size()));
    }
    bool below = finite(points[i]);
    for (std::size_t k = 0; k < reference.size() && below; ++k) below = points[i][k] < reference[k];
    if (below) inside.push_back(points[i]);
  }
  // Dominated points add nothing: slicing the front alone is the same volume, faster.
  std::vector<ObjectiveVector> front;
  for (const std::size_t i : non_dominated(inside)) front.push_back(inside[i]);
  return slice(std::move(front), reference, reference.size());
}

}  // namespace floatarm::study
