#include "floatarm/study/pareto_scan.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

std::string element(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Every k with Σ k = remaining over `left` slots, the first slot descending.
void lattice(std::size_t left, int remaining, int divisions, std::vector<int>& k,
             std::vector<std::vector<double>>& out) {
  if (left == 1) {
    k.push_back(remaining);
    std::vector<double> w;
    for (int v : k) w.push_back(static_cast<double>(v) / divisions);
    out.push_back(std::move(w));
    k.pop_back();
    return;
  }
  for (int v = remaining; v >= 0; --v) {
    k.push_back(v);
    lattice(left - 1, remaining - v, divisions, k, out);
    k.pop_back();
  }
}

}  // namespace

const char* to_string(Scalarisation method) {
  return method == Scalarisation::WeightedSum ? "weighted_sum" : "chebyshev";
}

std::size_t weight_count(std::size_t objectives, int divisions) {
  // C(H + m − 1, m − 1), computed exactly for the small m allowed.
  double count = 1.0;
  for (std::size_t i = 1; i < objectives; ++i) count = count * (divisions + static_cast<double>(i)) / static_cast<double>(i);
  return static_cast<std::size_t>(std::llround(count));
}

std::vector<std::vector<double>> weight_vectors(std::size_t objectives, int divisions) {
  std::vector<std::vector<double>> out;
  std::vector<int> k;
  if (objectives > 0 && divisions > 0) lattice(objectives, divisions, divisions, k, out);
  return out;
}

double scalarise(const std::vector<double>& z, const std::vector<double>& weights, Scalarisation method,
                 double augmentation) {
  double sum = 0.0, worst = -INFINITY;
  for (std::size_t i = 0; i < z.size(); ++i) {
    sum += weights[i] * z[i];
    worst = std::max(worst, weights[i] * z[i]);
  }
  return method == Scalarisation::WeightedSum ? sum : worst + augmentation * sum;
}

void validate(const ParetoSpec& spec, const OptimizerSpec& optimizer, const std::string& path) {
  const std::size_t m = spec.objectives.size();
  if (m < 2 || m > kMaxParetoObjectives) {
    throw SpecError(path + ".objectives", "needs 2 to " + std::to_string(kMaxParetoObjectives) + " metrics (got " +
                                              std::to_string(m) + ")");
  }
  std::set<Metric> seen;
  for (std::size_t i = 0; i < m; ++i) {
    if (!seen.insert(spec.objectives[i]).second) throw SpecError(element(path + ".objectives", i), "is listed twice");
    if (spec.objectives[i] == Metric::MinCf) {
      throw SpecError(element(path + ".objectives", i),
                      "min_c_f_percent can be negative and is not minimised; bound it with a constraint instead");
    }
  }
  if (spec.divisions < 1) throw SpecError(path + ".divisions", "must be >= 1");
  if (spec.divisions > 1000 || weight_count(m, spec.divisions) > kMaxParetoWeights) {
    throw SpecError(path + ".divisions",
                    "gives more than " + std::to_string(kMaxParetoWeights) + " weight vectors for " +
                        std::to_string(m) + " objectives",
                    SpecError::Kind::OverLimit);
  }
  if (!(std::isfinite(spec.augmentation) && spec.augmentation >= 0.0)) {
    throw SpecError(path + ".augmentation", "must be a finite number >= 0");
  }
  if (spec.reference) {
    if (spec.reference->size() != m) {
      throw SpecError(path + ".reference", "needs one value per objective (" + std::to_string(m) + ")");
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (!(std::isfinite((*spec.reference)[i]) && (*spec.reference)[i] > 0.0)) {
        throw SpecError(element(path + ".reference", i), "must be a finite number > 0");
      }
    }
  }
  if (optimizer.polish) {
    throw SpecError("optimizer.polish", "a Pareto scan's runs are each one optimiser run; set no polish");
  }
}

}  // namespace floatarm::study
