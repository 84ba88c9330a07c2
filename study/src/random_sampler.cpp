#include "floatarm/study/random_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "floatarm/core/inverse_kinematics.hpp"
#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/point_random.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;
using core::Vec3;

// Attempts at a direction by rejection before the fallback: each is accepted with
// probability π/4 (disc) or π/6 (ball), so 64 all failing has probability < 1e-17.
constexpr int kDirectionAttempts = 64;

void require_finite(double v, const std::string& path) {
  if (!std::isfinite(v)) throw SpecError(path, "must be finite");
}

void check_range(const RandomRange& range, const std::string& path) {
  require_finite(range.from, path + ".from");
  require_finite(range.to, path + ".to");
  if (range.from > range.to) throw SpecError(path + ".from", "must be <= to");
  if (range.log && !(range.from > 0.0)) throw SpecError(path + ".from", "must be > 0 with log");
}

// u in [0, 1) onto [from, to], uniformly or log-uniformly (ln x uniform).
double map_range(const RandomRange& range, double u) {
  const double x = range.log
                       ? std::exp(std::log(range.from) + u * (std::log(range.to) - std::log(range.from)))
                       : range.from + u * (range.to - range.from);
  return std::clamp(x, range.from, range.to);  // the end a rounding may pass
}

// A uniform direction: a point uniform in the unit disc (planar) or ball (spatial) by
// rejection from the square or cube, normalised. Only +, −, ×, ÷ and sqrt, which IEEE 754
// rounds correctly, so it is the same on every machine (no sin, cos).
Vec3 uniform_direction(SplitMix64& random, bool planar) {
  for (int attempt = 0; attempt < kDirectionAttempts; ++attempt) {
    const double x = 2.0 * random.next_unit() - 1.0;
    const double y = 2.0 * random.next_unit() - 1.0;
    const double z = planar ? 0.0 : 2.0 * random.next_unit() - 1.0;
    const double n2 = x * x + y * y + z * z;
    if (n2 > 1e-12 && n2 <= 1.0) {
      const double n = std::sqrt(n2);
      return Vec3(x / n, y / n, z / n);
    }
  }
  return Vec3::UnitX();
}

}  // namespace

RandomSampling::RandomSampling(const RandomSampler& sampler, const core::ScenarioSpec& base,
                               const std::string& path)
    : sampler_(sampler) {
  if (sampler.count < 1) throw SpecError(path + ".count", "must be >= 1");
  const core::RobotModel model(base.model);  // the base scenario is valid (point_count)
  planar_ = model.planar();
  num_links_ = model.num_links();
  start_q_ = base.q0.size() != 0 ? base.q0 : core::default_initial_configuration(model);

  if (sampler.mass_ratios) check_range(*sampler.mass_ratios, path + ".mass_ratios");
  if (sampler.mass_ratios && !(sampler.mass_ratios->from > 0.0)) {
    throw SpecError(path + ".mass_ratios.from", "must be > 0 (R_M = M_B / Σ m_link)");
  }
  if (sampler.joint_offsets) {
    if (sampler.joint_offsets->log) {
      throw SpecError(path + ".joint_offsets.log", "must be false: offsets are drawn uniformly");
    }
    check_range(*sampler.joint_offsets, path + ".joint_offsets");
  }
  if (!sampler.targets) return;

  const std::string targets = path + ".targets";
  // The first joint's frame at q_1 = 0 with the base where the start puts it: the
  // origin of the arm frame the inverse kinematics works in (inverse_kinematics.cpp).
  centre_m_ = core::base_pose(model, start_q_).compose(model.link(0).origin).position;
  if (planar_) centre_m_.z() = 0.0;
  if (const auto* workspace = std::get_if<WorkspaceTargets>(&*sampler.targets)) {
    const std::string margin = targets + ".margin_fraction";
    require_finite(workspace->margin_fraction, margin);
    if (!(workspace->margin_fraction >= 0.0 && workspace->margin_fraction < 0.5)) {
      throw SpecError(margin, "must be in [0, 0.5)");
    }
    if (!core::closed_form_two_link_applies(model)) {
      throw SpecError(targets, std::string("\"workspace\" is the annulus of the paper's planar two-link arm; ") +
                                   "this model is not one: give {\"r_min_m\", \"r_max_m\"}");
    }
    const double l1 = model.link(0).length_m;
    const double l2 = model.link(1).length_m;
    const double reach = l1 + l2;
    // Eq 21 as corrected: |l1 − l2| <= r <= l1 + l2, the margin kept clear of both edges.
    r_min_m_ = std::abs(l1 - l2) + workspace->margin_fraction * reach;
    r_max_m_ = reach - workspace->margin_fraction * reach;
    if (!(r_min_m_ < r_max_m_)) {
      throw SpecError(margin, "leaves no annulus: |l1 − l2| + 2 × margin × (l1 + l2) must be < l1 + l2");
    }
    return;
  }
  const auto& shell = std::get<ShellTargets>(*sampler.targets);
  require_finite(shell.r_min_m, targets + ".r_min_m");
  require_finite(shell.r_max_m, targets + ".r_max_m");
  if (!(shell.r_min_m >= 0.0)) throw SpecError(targets + ".r_min_m", "must be >= 0");
  if (!(shell.r_max_m > 0.0)) throw SpecError(targets + ".r_max_m", "must be > 0");
  if (shell.r_min_m > shell.r_max_m) throw SpecError(targets + ".r_min_m", "must be <= r_max_m");
  r_min_m_ = shell.r_min_m;
  r_max_m_ = shell.r_max_m;
}

RandomDraw RandomSampling::draw(std::uint64_t index) const {
  RandomDraw out;
  const std::uint64_t seed = sampler_.seed;
  if (sampler_.mass_ratios) {
    SplitMix64 random = point_random(seed, index, RandomStream::MassRatio);
    out.mass_ratio = map_range(*sampler_.mass_ratios, random.next_unit());
  }
  if (sampler_.targets) {
    SplitMix64 random = point_random(seed, index, RandomStream::Target);
    const double u = random.next_unit();
    const double lo = r_min_m_;
    const double hi = r_max_m_;
    // Uniform by area: P(r <= ρ) = (ρ² − r_min²) / (r_max² − r_min²); by volume with cubes.
    const double r = planar_ ? std::sqrt(lo * lo + u * (hi * hi - lo * lo))
                             : std::cbrt(lo * lo * lo + u * (hi * hi * hi - lo * lo * lo));
    out.target_m = centre_m_ + std::clamp(r, lo, hi) * uniform_direction(random, planar_);
    if (planar_) out.target_m->z() = 0.0;
  }
  if (sampler_.joint_offsets) {
    SplitMix64 random = point_random(seed, index, RandomStream::JointOffsets);
    out.joint_offsets.resize(static_cast<std::size_t>(num_links_));
    for (double& offset : out.joint_offsets) offset = map_range(*sampler_.joint_offsets, random.next_unit());
  }
  return out;
}

}  // namespace floatarm::study
