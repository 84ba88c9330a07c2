#include "floatarm/core/two_link_ik.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kStraightSin = 1e-12;     // |sin θ2| below this: arm straight or folded
constexpr double kShoulderRadius = 1e-12;  // r / (l1 + l2) below this: target at joint 1

// The representative θ + 2πk nearest `current`.
double nearest_representative(double theta, double current) {
  return current + std::remainder(theta - current, kTwoPi);
}

struct Candidate {
  double theta1 = 0.0;
  double theta2 = 0.0;
};

void validate(const TwoLinkArm& arm, const Vec2& target_m, double theta1, double theta2,
              const TwoLinkIkOptions& options) {
  if (!(std::isfinite(arm.l1_m) && arm.l1_m > 0.0)) {
    throw SpecError("arm.l1_m", "must be finite and > 0");
  }
  if (!(std::isfinite(arm.l2_m) && arm.l2_m > 0.0)) {
    throw SpecError("arm.l2_m", "must be finite and > 0");
  }
  if (!target_m.allFinite()) throw SpecError("target_m", "must be finite");
  if (!std::isfinite(theta1)) throw SpecError("theta1_current_rad", "must be finite");
  if (!std::isfinite(theta2)) throw SpecError("theta2_current_rad", "must be finite");
  for (std::size_t j = 0; j < 2; ++j) {
    const AngleRange& r = options.joint_limits[j];
    const char* field = j == 0 ? "options.joint_limits[0]" : "options.joint_limits[1]";
    if (std::isnan(r.min_rad) || std::isnan(r.max_rad)) {
      throw SpecError(field, "min_rad and max_rad must not be NaN");
    }
    if (r.min_rad > r.max_rad) {
      throw SpecError(std::string(field) + ".min_rad", "must be <= max_rad");
    }
  }
  if (!(options.workspace_tolerance >= 0.0 && std::isfinite(options.workspace_tolerance))) {
    throw SpecError("options.workspace_tolerance", "must be finite and >= 0");
  }
}

}  // namespace

Vec2 two_link_forward(const TwoLinkArm& arm, double theta1_rad, double theta2_rad) {
  const double a12 = theta1_rad + theta2_rad;
  return Vec2(arm.l1_m * std::cos(theta1_rad) + arm.l2_m * std::cos(a12),
              arm.l1_m * std::sin(theta1_rad) + arm.l2_m * std::sin(a12));
}

TwoLinkIkResult solve_two_link_ik(const TwoLinkArm& arm, const Vec2& target_m,
                                  double theta1_current_rad, double theta2_current_rad,
                                  const TwoLinkIkOptions& options) {
  validate(arm, target_m, theta1_current_rad, theta2_current_rad, options);
  const double l1 = arm.l1_m;
  const double l2 = arm.l2_m;
  const double x = target_m.x();
  const double y = target_m.y();
  const double r2 = x * x + y * y;  // eq 16
  const double reach = l1 + l2;
  const double tol = options.workspace_tolerance * reach * reach;

  TwoLinkIkResult result;
  // Eq 21 as corrected: (l1 − l2)² <= r² <= (l1 + l2)².
  const double inner = (l1 - l2) * (l1 - l2);
  if (r2 > reach * reach + tol || r2 < inner - tol) {
    result.status = TwoLinkIkStatus::OutsideWorkspace;
    result.theta1_rad = theta1_current_rad;
    result.theta2_rad = theta2_current_rad;
    std::ostringstream msg;
    msg << "target at r = " << std::sqrt(r2) << " m is outside the workspace " << std::abs(l1 - l2)
        << " m <= r <= " << reach << " m";
    result.message = msg.str();
    return result;
  }

  // Eq 17 with the missing denominator; clamped so targets within the tolerance work.
  const double C = std::clamp((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0);
  const double S = std::sqrt(1.0 - C * C);  // eq 18, |D|
  const bool at_shoulder = std::sqrt(r2) <= kShoulderRadius * reach;

  auto candidate = [&](double sign) {
    Candidate c;
    const double theta2 = std::atan2(sign * S, C);  // eq 19
    // Eq 20 as corrected: atan2(y, x) − atan2(l2 sin θ2, l1 + l2 cos θ2). At the shoulder
    // θ1 is undefined; keep the current one.
    c.theta1 =
        at_shoulder
            ? theta1_current_rad
            : nearest_representative(
                  std::atan2(y, x) - std::atan2(l2 * std::sin(theta2), l1 + l2 * std::cos(theta2)),
                  theta1_current_rad);
    c.theta2 = nearest_representative(theta2, theta2_current_rad);
    return c;
  };

  const double sin_current = std::sin(theta2_current_rad);
  Candidate chosen;
  if (sin_current > kStraightSin) {
    chosen = candidate(+1.0);
  } else if (sin_current < -kStraightSin) {
    chosen = candidate(-1.0);
  } else {
    // Straight or folded now: either branch is a continuation; take the nearer one.
    const Candidate plus = candidate(+1.0);
    const Candidate minus = candidate(-1.0);
    auto distance = [&](const Candidate& c) {
      return std::hypot(c.theta1 - theta1_current_rad, c.theta2 - theta2_current_rad);
    };
    chosen = distance(plus) < distance(minus) ? plus : minus;
  }
  result.theta1_rad = chosen.theta1;
  result.theta2_rad = chosen.theta2;

  const double angles[2] = {chosen.theta1, chosen.theta2};
  for (std::size_t j = 0; j < 2; ++j) {
    const AngleRange& range = options.joint_limits[j];
    if (angles[j] < range.min_rad || angles[j] > range.max_rad) {
      result.status = TwoLinkIkStatus::JointLimit;
      std::ostringstream msg;
      msg << "joint " << j + 1 << " needs " << angles[j] << " rad, outside [" << range.min_rad
          << ", " << range.max_rad << "] rad";
      result.message = msg.str();
      return result;
    }
  }
  result.status = TwoLinkIkStatus::Solved;
  result.message = at_shoulder ? "solved; target at the shoulder, current theta1 kept" : "solved";
  return result;
}

}  // namespace floatarm::core
