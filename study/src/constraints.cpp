#include "floatarm/study/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

std::string element(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

void require_constraint_algorithm(Algorithm algorithm, const std::string& path) {
  if (!handles_constraints(algorithm)) {
    throw SpecError(path, std::string(to_string(algorithm)) +
                              " does not handle constraints; choose COBYLA, ISRES or AUGLAG");
  }
}

}  // namespace

const char* to_string(ConstraintSense sense) { return sense == ConstraintSense::AtMost ? "at_most" : "at_least"; }

const char* to_string(ConstraintReference reference) {
  return reference == ConstraintReference::Absolute ? "absolute" : "paper";
}

void validate(const std::vector<ConstraintSpec>& constraints, const OptimizerSpec& optimizer,
              const std::string& path) {
  if (constraints.size() > kMaxConstraints) {
    throw SpecError(path, "at most " + std::to_string(kMaxConstraints) + " constraints (got " +
                              std::to_string(constraints.size()) + ")",
                    SpecError::Kind::OverLimit);
  }
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const ConstraintSpec& c = constraints[i];
    if (!std::isfinite(c.limit)) throw SpecError(element(path, i) + ".limit", "must be finite");
    if (c.reference == ConstraintReference::Paper && !(c.limit > 0.0)) {
      throw SpecError(element(path, i) + ".limit",
                      "must be > 0: it is a factor of the paper's value (reference \"paper\")");
    }
  }
  if (constraints.empty()) return;
  require_constraint_algorithm(optimizer.algorithm, "optimizer.algorithm");
  // A polish after a constrained run must keep to the constraints too.
  if (optimizer.polish) require_constraint_algorithm(*optimizer.polish, "optimizer.polish");
}

bool needs_paper_reference(const std::vector<ConstraintSpec>& constraints) {
  for (const ConstraintSpec& c : constraints) {
    if (c.reference == ConstraintReference::Paper) return true;
  }
  return false;
}

ConstraintSet::ConstraintSet(std::vector<ConstraintSpec> specs, const ObjectiveComponents* paper)
    : specs_(std::move(specs)) {
  for (const ConstraintSpec& c : specs_) {
    if (c.reference == ConstraintReference::Absolute) {
      thresholds_.push_back(c.limit);
      continue;
    }
    if (paper == nullptr) throw std::invalid_argument("a constraint relative to the paper needs its value");
    const double reference = value_of(*paper, c.metric);
    if (!std::isfinite(reference)) {
      throw std::runtime_error(std::string("the constraint on ") + std::string(to_string(c.metric)) +
                               " is relative to the paper's value, which is not a number on the "
                               "training grid");
    }
    thresholds_.push_back(c.limit * reference);
  }
}

std::vector<double> ConstraintSet::violations(const ObjectiveComponents& components, double penalty) const {
  std::vector<double> g;
  for (std::size_t j = 0; j < specs_.size(); ++j) {
    const double v = value_of(components, specs_[j].metric);
    if (!std::isfinite(v)) {
      g.push_back(penalty);
      continue;
    }
    g.push_back(specs_[j].sense == ConstraintSense::AtMost ? v - thresholds_[j] : thresholds_[j] - v);
  }
  return g;
}

std::vector<double> ConstraintSet::tolerances() const {
  std::vector<double> out;
  for (double t : thresholds_) out.push_back(kConstraintRelativeTolerance * std::max(1.0, std::abs(t)));
  return out;
}

bool ConstraintSet::feasible(const std::vector<double>& violations) const {
  const std::vector<double> tolerance = tolerances();
  for (std::size_t j = 0; j < violations.size(); ++j) {
    if (!(violations[j] <= (j < tolerance.size() ? tolerance[j] : 0.0))) return false;
  }
  return true;
}

}  // namespace floatarm::study
