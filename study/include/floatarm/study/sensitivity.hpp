#pragma once
// Global sensitivity of a scalar output to k inputs on a box (issue 14 §5):
// which of the nine coefficients matter. Two methods, each split into a
// design (the input points to evaluate, so they can run as one grid on every
// worker) and the indices computed from the outputs at those points:
//
// - Morris elementary effects (Morris 1991; mu* of Campolongo, Cariboni and
//   Saltelli 2007): r trajectories of k + 1 points on a p-level grid of the
//   unit cube, each step moving one input by Delta = p / (2 (p - 1)). An
//   input's elementary effect is EE_i = (f(x + Delta e_i) - f(x)) / Delta,
//   in output units per unit of the input's range (the box is scaled to the
//   unit cube). Reported: mu (mean EE), mu* (mean |EE|) and sigma (sample
//   standard deviation of EE): mu* ranks importance, sigma shows
//   interactions or non-linearity. Cost: r (k + 1) evaluations.
//
// - Sobol indices by Saltelli's scheme (Saltelli et al. 2010, "Variance based
//   sensitivity analysis of model output", Comput. Phys. Commun. 181):
//   matrices A and B of N rows from a Sobol sequence of dimension 2k (Boost's
//   sobol, its first point, the origin, skipped), and for each input i the
//   matrix A_B^i (A with column i from B). With V the variance of f over A
//   and B together:
//     first order  S_i  = (1/N) sum_j f(B)_j (f(A_B^i)_j - f(A)_j) / V
//                   (Saltelli 2010, Table 2 (b));
//     total        ST_i = (1/(2N)) sum_j (f(A)_j - f(A_B^i)_j)^2 / V
//                   (Jansen 1999; Saltelli 2010, Table 2 (f)).
//   Cost: N (k + 2) evaluations (sobol_cost, shown before a study runs).
//   Each index carries a bootstrap standard error and 95 % interval over the
//   N rows (resampled with a seeded generator), so a reported index says how
//   far its sampling error reaches. The rows are quasi-random, not
//   independent, so the bootstrap overstates the error (on Ishigami with
//   N = 8192: standard errors of 0.005-0.018 for actual errors under 0.002);
//   an interval is conservative.
//
// The study kinds over the coefficients that use these (their designs run
// as a study's evaluations, the cost refused past a limit) are in
// sensitivity_study.hpp.
//
// Everything is deterministic for a given seed.

#include <cstdint>
#include <vector>

namespace floatarm::study {

// The box the inputs range over: lower[i] < upper[i], both finite.
struct InputBox {
  std::vector<double> lower;
  std::vector<double> upper;
};

// Throws std::invalid_argument naming the first bad bound ("upper[2]: must be > lower[2]").
void validate(const InputBox& box);

using DesignPoints = std::vector<std::vector<double>>;  // each a point of the box

// ------------------------------------------------------------------- Morris
struct MorrisOptions {
  unsigned trajectories = 10;  // r >= 2
  unsigned levels = 4;         // p: even, >= 2
  std::uint64_t seed = 1;
};

struct MorrisIndices {
  std::vector<double> mu, mu_star, sigma;  // per input
};

// r trajectories of k + 1 points, trajectory after trajectory. Throws
// std::invalid_argument for bad options.
DesignPoints morris_design(const InputBox& box, const MorrisOptions& options);
// From the outputs at morris_design(box, options), in its order.
MorrisIndices morris_indices(const InputBox& box, const MorrisOptions& options,
                             const std::vector<double>& outputs);

// -------------------------------------------------------------------- Sobol
struct SobolOptions {
  std::uint64_t base_samples = 1024;  // N >= 2
  unsigned bootstrap_resamples = 200;  // B; 0: no intervals
  std::uint64_t seed = 1;              // of the bootstrap's resampling
};

// An index with its sampling error (bootstrap over the N rows).
struct SensitivityIndex {
  double value = 0.0;
  double standard_error = 0.0;   // 0 without resamples
  double low = 0.0, high = 0.0;  // 95 % percentile interval (value, value without resamples)
};

struct SobolIndices {
  std::vector<SensitivityIndex> first_order, total;  // per input
  double variance = 0.0;                             // V of the output
};

// N (k + 2): the evaluations saltelli_design asks for.
std::uint64_t sobol_cost(std::uint64_t base_samples, std::size_t inputs);
// The points A (N rows), B (N rows), then A_B^1 ... A_B^k (N rows each).
DesignPoints saltelli_design(const InputBox& box, const SobolOptions& options);
// From the outputs at saltelli_design(box, options), in its order. Throws
// std::invalid_argument when the outputs do not match the design or the
// output does not vary (V = 0).
SobolIndices sobol_indices(std::size_t inputs, const SobolOptions& options,
                           const std::vector<double>& outputs);

}  // namespace floatarm::study
