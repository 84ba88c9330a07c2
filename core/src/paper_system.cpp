#include "floatarm/core/paper_system.hpp"

#include <numbers>

namespace floatarm::core {

ModelSpec paper_model_spec(double mass_ratio) {
  ModelSpec spec;
  spec.base.type = BaseType::Planar;
  spec.base.body = square_plate(mass_ratio * 2.0 * kPaperLinkMass_kg, kPaperBaseSide_m);
  for (int i = 0; i < 2; ++i) {
    LinkSpec link;
    link.name = i == 0 ? "upper_arm" : "forearm";
    link.joint = JointType::Revolute;
    link.axis = Vec3::UnitZ();
    // Link 1 sits at the middle of the base's top edge; link 2 at the tip of link 1.
    link.origin.position = i == 0 ? Vec3(0.0, 0.5 * kPaperBaseSide_m, 0.0)
                                  : Vec3(kPaperLinkLength_m, 0.0, 0.0);
    link.length_m = kPaperLinkLength_m;
    link.body = solid_bar(kPaperLinkMass_kg, kPaperLinkLength_m);
    spec.links.push_back(link);
  }
  return spec;
}

VecX paper_initial_configuration(const RobotModel& model) {
  VecX q = model.neutral_configuration();
  q(1) = -0.5 * kPaperBaseSide_m;       // base centre below the shoulder
  q(3) = std::numbers::pi / 4.0;        // θ1 = +45°
  q(4) = -std::numbers::pi / 2.0;       // θ2 = −90°, elbow up
  return q;
}

}  // namespace floatarm::core
