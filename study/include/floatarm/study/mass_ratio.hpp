#pragma once
// The mass-ratio axis (paper §8.1: R_M = M_B / (m1 + m2)).

#include "floatarm/core/model_spec.hpp"

namespace floatarm::study {

// Σ of the links' masses, kg.
double arm_mass_kg(const core::ModelSpec& model);

// R_M of a model: base mass over arm mass.
double mass_ratio_of(const core::ModelSpec& model);

// Sets the base mass to R_M × the arm's mass and scales the base inertia by the
// same factor (a denser base of the same shape; the CoM offset is unchanged).
// mass_ratio > 0 finite; the model's base mass and arm mass must be > 0.
void set_mass_ratio(core::ModelSpec& model, double mass_ratio);

}  // namespace floatarm::study
