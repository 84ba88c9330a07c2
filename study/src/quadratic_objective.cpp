#include "floatarm/study/quadratic_objective.hpp"

#include <stdexcept>
#include <string>

namespace floatarm::study {

QuadraticObjective::QuadraticObjective(std::vector<QuadraticTerm> terms, double offset)
    : terms_(std::move(terms)), offset_(offset) {
  for (const QuadraticTerm& t : terms_) {
    if (!(t.scale > 0.0)) throw std::invalid_argument("quadratic objective: scale must be > 0");
  }
}

ObjectiveValue QuadraticObjective::evaluate(const CoefficientValues& coefficients,
                                            const CancellationToken&) {
  ++evaluations_;
  double value = offset_;
  for (const QuadraticTerm& t : terms_) {
    const CoefficientValue* given = nullptr;
    for (const CoefficientValue& c : coefficients) {
      if (c.name == t.name) given = &c;
    }
    if (given == nullptr) {
      throw std::invalid_argument("quadratic objective: no value for " +
                                  std::string(to_string(t.name)));
    }
    const double d = (given->value - t.optimum) / t.scale;
    value += d * d;
  }
  ObjectiveValue out;
  out.value = value;
  out.components.error_m = value;
  return out;
}

}  // namespace floatarm::study
