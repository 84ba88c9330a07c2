#pragma once
// A synthetic objective with a known optimum, for checking the study machinery
// (NLopt, recording, best-so-far, resume) without simulating anything:
//   J(c) = offset + Σ_p ((c_p − c*_p) / scale_p)²

#include <vector>

#include "floatarm/study/objective.hpp"

namespace floatarm::study {

struct QuadraticTerm {
  Coefficient name = Coefficient::A0;
  double optimum = 0.0;  // c*_p
  double scale = 1.0;    // > 0
};

class QuadraticObjective final : public Objective {
 public:
  explicit QuadraticObjective(std::vector<QuadraticTerm> terms, double offset = 0.0);

  // Coefficients without a term are ignored; a term whose coefficient is missing throws.
  ObjectiveValue evaluate(const CoefficientValues& coefficients,
                          const CancellationToken& cancel) override;

  int evaluations() const { return evaluations_; }

 private:
  std::vector<QuadraticTerm> terms_;
  double offset_;
  int evaluations_ = 0;
};

}  // namespace floatarm::study
