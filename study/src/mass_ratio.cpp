#include "floatarm/study/mass_ratio.hpp"

#include <cmath>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {

double arm_mass_kg(const core::ModelSpec& model) {
  double mass = 0.0;
  for (const core::LinkSpec& link : model.links) mass += link.body.mass_kg;
  return mass;
}

double mass_ratio_of(const core::ModelSpec& model) {
  return model.base.body.mass_kg / arm_mass_kg(model);
}

void set_mass_ratio(core::ModelSpec& model, double mass_ratio) {
  if (!(std::isfinite(mass_ratio) && mass_ratio > 0.0)) {
    throw core::SpecError("mass_ratio", "must be a finite number > 0");
  }
  const double arm = arm_mass_kg(model);
  const double base = model.base.body.mass_kg;
  if (!(arm > 0.0)) throw core::SpecError("model.links", "the arm's mass must be > 0");
  if (!(base > 0.0)) throw core::SpecError("model.base.body.mass_kg", "must be > 0");
  const double mass = mass_ratio * arm;  // R_M = M_B / Σ m_i (§8.1)
  model.base.body.inertia_kgm2 *= mass / base;
  model.base.body.mass_kg = mass;
}

}  // namespace floatarm::study
