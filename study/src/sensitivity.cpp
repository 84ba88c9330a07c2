#include "floatarm/study/sensitivity.hpp"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "floatarm/study/statistics.hpp"

namespace floatarm::study {
namespace {

std::string at(const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

// A point of the unit cube mapped into the box.
std::vector<double> into_box(const InputBox& box, const std::vector<double>& unit) {
  std::vector<double> x(unit.size());
  for (std::size_t i = 0; i < unit.size(); ++i) {
    x[i] = box.lower[i] + unit[i] * (box.upper[i] - box.lower[i]);
  }
  return x;
}

void check_morris(const InputBox& box, const MorrisOptions& options) {
  validate(box);
  if (options.trajectories < 2) throw std::invalid_argument("trajectories: must be >= 2");
  if (options.levels < 2 || options.levels % 2 != 0) {
    throw std::invalid_argument("levels: must be even and >= 2");
  }
}

// Delta = p / (2 (p - 1)): with an even p, every level x has x + Delta or
// x - Delta on the grid, and each level is reached equally often.
double morris_delta(unsigned levels) { return levels / (2.0 * (levels - 1.0)); }

// Sample standard deviation (n - 1); 0 for fewer than two values.
double sample_sd(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double m = mean(values);
  double sum = 0.0;
  for (double v : values) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// S_i and ST_i over the rows `rows` (a bootstrap resample, or 0..N-1).
struct RowIndices {
  std::vector<double> first, total;
};
RowIndices indices_over(std::size_t k, std::uint64_t n, const std::vector<double>& f,
                        const std::vector<std::uint64_t>& rows) {
  const auto fa = [&](std::uint64_t j) { return f[j]; };
  const auto fb = [&](std::uint64_t j) { return f[n + j]; };
  const auto fab = [&](std::size_t i, std::uint64_t j) { return f[(2 + i) * n + j]; };
  // V over A and B together (population variance).
  double sum = 0.0;
  for (const std::uint64_t j : rows) sum += fa(j) + fb(j);
  const double m = sum / (2.0 * static_cast<double>(rows.size()));
  double squares = 0.0;
  for (const std::uint64_t j : rows) {
    squares += (fa(j) - m) * (fa(j) - m) + (fb(j) - m) * (fb(j) - m);
  }
  const double variance = squares / (2.0 * static_cast<double>(rows.size()));
  RowIndices out{std::vector<double>(k, 0.0), std::vector<double>(k, 0.0)};
  if (!(variance > 0.0)) return out;
  const double count = static_cast<double>(rows.size());
  for (std::size_t i = 0; i < k; ++i) {
    double first = 0.0, total = 0.0;
    for (const std::uint64_t j : rows) {
      first += fb(j) * (fab(i, j) - fa(j));               // Saltelli 2010, Table 2 (b)
      total += (fa(j) - fab(i, j)) * (fa(j) - fab(i, j));  // Jansen 1999
    }
    out.first[i] = first / count / variance;
    out.total[i] = total / (2.0 * count) / variance;
  }
  return out;
}

SensitivityIndex with_interval(double value, std::vector<double> resampled) {
  SensitivityIndex index;
  index.value = value;
  index.low = index.high = value;
  if (resampled.empty()) return index;
  index.standard_error = sample_sd(resampled);
  std::sort(resampled.begin(), resampled.end());
  index.low = percentile_sorted(resampled, 0.025);
  index.high = percentile_sorted(resampled, 0.975);
  return index;
}

}  // namespace

void validate(const InputBox& box) {
  if (box.lower.empty()) throw std::invalid_argument("lower: at least one input");
  if (box.lower.size() != box.upper.size()) {
    throw std::invalid_argument("upper: as many bounds as lower (" + std::to_string(box.lower.size()) + ")");
  }
  for (std::size_t i = 0; i < box.lower.size(); ++i) {
    if (!std::isfinite(box.lower[i])) throw std::invalid_argument(at("lower", i) + ": must be finite");
    if (!std::isfinite(box.upper[i]) || !(box.upper[i] > box.lower[i])) {
      throw std::invalid_argument(at("upper", i) + ": must be finite and > " + at("lower", i));
    }
  }
}

DesignPoints morris_design(const InputBox& box, const MorrisOptions& options) {
  check_morris(box, options);
  const std::size_t k = box.lower.size();
  const double delta = morris_delta(options.levels);
  const double step = 1.0 / (options.levels - 1.0);  // between grid levels
  std::mt19937_64 random(options.seed);
  DesignPoints design;
  design.reserve(options.trajectories * (k + 1));
  for (unsigned r = 0; r < options.trajectories; ++r) {
    // A random start on the grid, a random order of the inputs, and for each
    // input the direction that stays inside the cube.
    std::vector<double> x(k);
    for (std::size_t i = 0; i < k; ++i) {
      x[i] = step * static_cast<double>(random() % options.levels);
    }
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), random);
    design.push_back(into_box(box, x));
    for (const std::size_t i : order) {
      x[i] = x[i] + delta <= 1.0 + 1e-12 ? x[i] + delta : x[i] - delta;
      design.push_back(into_box(box, x));
    }
  }
  return design;
}

MorrisIndices morris_indices(const InputBox& box, const MorrisOptions& options,
                             const std::vector<double>& outputs) {
  const DesignPoints design = morris_design(box, options);
  if (outputs.size() != design.size()) {
    throw std::invalid_argument("outputs: " + std::to_string(outputs.size()) + " for a design of " +
                                std::to_string(design.size()) + " points");
  }
  const std::size_t k = box.lower.size();
  const double delta = morris_delta(options.levels);
  std::vector<std::vector<double>> effects(k);
  for (unsigned r = 0; r < options.trajectories; ++r) {
    const std::size_t first = r * (k + 1);
    for (std::size_t s = 0; s < k; ++s) {
      const std::vector<double>& before = design[first + s];
      const std::vector<double>& after = design[first + s + 1];
      // The one input this step moved, and which way (in units of its range).
      std::size_t moved = 0;
      while (moved < k && after[moved] == before[moved]) ++moved;
      const double signed_delta =
          (after[moved] - before[moved]) > 0.0 ? delta : -delta;
      effects[moved].push_back((outputs[first + s + 1] - outputs[first + s]) / signed_delta);
    }
  }
  MorrisIndices out;
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<double> magnitudes(effects[i].size());
    std::transform(effects[i].begin(), effects[i].end(), magnitudes.begin(),
                   [](double e) { return std::abs(e); });
    out.mu.push_back(mean(effects[i]));
    out.mu_star.push_back(mean(magnitudes));
    out.sigma.push_back(sample_sd(effects[i]));
  }
  return out;
}

std::uint64_t sobol_cost(std::uint64_t base_samples, std::size_t inputs) {
  return base_samples * (static_cast<std::uint64_t>(inputs) + 2);
}

DesignPoints saltelli_design(const InputBox& box, const SobolOptions& options) {
  validate(box);
  if (options.base_samples < 2) throw std::invalid_argument("base_samples: must be >= 2");
  const std::size_t k = box.lower.size();
  const std::uint64_t n = options.base_samples;
  boost::random::sobol sequence(static_cast<unsigned>(2 * k));
  sequence.discard(2 * k);  // the first point is the origin
  const double scale = static_cast<double>(sequence.max() - sequence.min()) + 1.0;
  std::vector<std::vector<double>> a(n, std::vector<double>(k)), b(n, std::vector<double>(k));
  for (std::uint64_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < 2 * k; ++i) {
      const double u = static_cast<double>(sequence() - sequence.min()) / scale;
      (i < k ? a[j][i] : b[j][i - k]) = u;
    }
  }
  DesignPoints design;
  design.reserve(sobol_cost(n, k));
  for (const auto& row : a) design.push_back(into_box(box, row));
  for (const auto& row : b) design.push_back(into_box(box, row));
  for (std::size_t i = 0; i < k; ++i) {
    for (std::uint64_t j = 0; j < n; ++j) {
      std::vector<double> row = a[j];
      row[i] = b[j][i];  // A_B^i
      design.push_back(into_box(box, row));
    }
  }
  return design;
}

SobolIndices sobol_indices(std::size_t inputs, const SobolOptions& options,
                           const std::vector<double>& outputs) {
  const std::uint64_t n = options.base_samples;
  if (inputs == 0 || n < 2 || outputs.size() != sobol_cost(n, inputs)) {
    throw std::invalid_argument("outputs: " + std::to_string(outputs.size()) + " for a design of " +
                                std::to_string(sobol_cost(n, inputs)) + " points");
  }
  std::vector<std::uint64_t> rows(n);
  std::iota(rows.begin(), rows.end(), 0);
  const RowIndices point = indices_over(inputs, n, outputs, rows);

  SobolIndices out;
  {
    double sum = 0.0;
    for (std::uint64_t j = 0; j < 2 * n; ++j) sum += outputs[j];
    const double m = sum / (2.0 * static_cast<double>(n));
    double squares = 0.0;
    for (std::uint64_t j = 0; j < 2 * n; ++j) squares += (outputs[j] - m) * (outputs[j] - m);
    out.variance = squares / (2.0 * static_cast<double>(n));
  }
  if (!(out.variance > 0.0)) throw std::invalid_argument("outputs: the output does not vary (V = 0)");

  // Bootstrap: the N rows resampled with replacement, B times.
  std::vector<std::vector<double>> first(inputs), total(inputs);
  std::mt19937_64 random(options.seed);
  std::uniform_int_distribution<std::uint64_t> pick(0, n - 1);
  for (unsigned b = 0; b < options.bootstrap_resamples; ++b) {
    for (std::uint64_t& row : rows) row = pick(random);
    const RowIndices resampled = indices_over(inputs, n, outputs, rows);
    for (std::size_t i = 0; i < inputs; ++i) {
      first[i].push_back(resampled.first[i]);
      total[i].push_back(resampled.total[i]);
    }
  }
  for (std::size_t i = 0; i < inputs; ++i) {
    out.first_order.push_back(with_interval(point.first[i], first[i]));
    out.total.push_back(with_interval(point.total[i], total[i]));
  }
  return out;
}

}  // namespace floatarm::study
