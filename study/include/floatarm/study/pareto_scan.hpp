#pragma once
// A multi-objective study (issue 14 §3): the Pareto front of two to four
// metrics of the evaluation vector (metrics.hpp), traced by scalarisation.
//
// Each objective is normalised by its value at the paper's coefficients on the
// training grid, z_i = f_i / s_i (s_i = the paper's f_i, or 1 where that is
// 0), so the paper's point is (1, ..., 1) and the weights trade comparable
// numbers. For each weight vector w of a Das–Dennis lattice (H divisions of
// the simplex: C(H + m − 1, m − 1) vectors, Σ w_i = 1) one optimiser run
// minimises
//   weighted sum:          Σ w_i z_i
//   augmented Chebyshev:   max_i w_i z_i + ρ Σ w_i z_i   (ideal point 0)
// The weighted sum finds only the convex part of a front; the augmented
// Chebyshev form reaches every Pareto-optimal point (Steuer & Choo 1983), ρ
// keeping it off weakly dominated ones. Each run after the first is warm
// started from the best point of the run before it (the neighbouring weight).
// The runs' evaluations are recorded in order, phase = the weight's index.
//
// The front is the non-dominated set of every successful feasible evaluation
// of every run (in the metrics' own units). Its hypervolume is reported in the
// normalised units against a stated reference point: by default twice the
// paper's value in each objective, z_ref = (2, ..., 2). The study's fitted
// coefficients are the front's knee: the point that minimises the augmented
// Chebyshev function with equal weights.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/metrics.hpp"
#include "floatarm/study/optimizer_spec.hpp"

namespace floatarm::study {

enum class Scalarisation { WeightedSum, Chebyshev };

struct ParetoSpec {
  std::vector<Metric> objectives;  // 2 to 4, each minimised
  Scalarisation method = Scalarisation::Chebyshev;
  int divisions = 10;              // H: 11 weights for two objectives
  double augmentation = 1e-3;      // ρ of the augmented Chebyshev form, >= 0
  std::optional<std::vector<double>> reference;  // in the metrics' units; default 2 × the paper's
};

inline constexpr std::size_t kMaxParetoObjectives = 4;
inline constexpr std::size_t kMaxParetoWeights = 100;

const char* to_string(Scalarisation method);  // "weighted_sum", "chebyshev"

// Throws SpecError below `path` (`pareto.objectives[1]: listed twice`), and
// for an optimizer with a polish (`optimizer.polish`).
void validate(const ParetoSpec& spec, const OptimizerSpec& optimizer, const std::string& path = "pareto");

// The Das–Dennis lattice: every w with w_i = k_i / H, Σ k_i = H, in
// lexicographic order of k descending in the first objective (so consecutive
// vectors are neighbours).
std::vector<std::vector<double>> weight_vectors(std::size_t objectives, int divisions);
std::size_t weight_count(std::size_t objectives, int divisions);

double scalarise(const std::vector<double>& z, const std::vector<double>& weights, Scalarisation method,
                 double augmentation);

struct ParetoRun {
  std::vector<double> weights;
  OptimizerResult result = OptimizerResult::Failure;
  std::string message;
  std::vector<double> start;               // the warm start
  std::optional<std::uint64_t> best_index;  // the run's best feasible evaluation
  std::uint64_t evaluations = 0;
};

struct ParetoPoint {
  std::uint64_t index = 0;          // of the evaluation
  std::vector<double> objectives;   // the metrics, their units
  std::vector<double> coefficients;  // in the study's order
};

struct ParetoResult {
  std::vector<Metric> objectives;
  Scalarisation method = Scalarisation::Chebyshev;
  std::vector<double> scales;       // s_i
  std::vector<double> paper_point;  // f_i at the paper's coefficients
  std::vector<double> reference;    // the hypervolume's reference point, the metrics' units
  std::vector<ParetoRun> runs;
  std::vector<ParetoPoint> front;  // sorted by the first objective
  double hypervolume = 0.0;        // of the front, normalised units (the paper's point alone: below)
  double paper_hypervolume = 0.0;  // of the paper's point alone, normalised units
  // (evaluations so far, hypervolume of their front) after each run.
  std::vector<std::pair<std::uint64_t, double>> hypervolume_history;
  std::optional<std::uint64_t> knee_index;  // the front's knee (the study's fitted point)
};

}  // namespace floatarm::study
