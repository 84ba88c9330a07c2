#include "floatarm/server/codec/json_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_writer.hpp"

namespace floatarm::server::codec {
namespace {

using core::BaseSpec;
using core::BaseType;
using core::BodySpec;
using core::JointLimits;
using core::JointType;
using core::LinkSpec;
using core::Mat3;
using core::ModelSpec;
using core::Pose;
using core::SpecError;
using core::Vec3;

// Defaults: the paper's system (§8.1, core/paper_system.hpp).
constexpr double kDefaultBaseMass_kg = core::kPaperMassRatio * 2.0 * core::kPaperLinkMass_kg;
constexpr double kUnitQuaternionTolerance = 1e-6;

BodySpec default_base_body(double mass_kg) {
  return core::square_plate(mass_kg, core::kPaperBaseSide_m);
}

// A number (planar I_zz), [Ixx, Iyy, Izz] or a 3x3 matrix of rows.
Mat3 inertia_from_json(const Json& value, const std::string& path, bool planar) {
  if (!value.is_array()) {
    const double izz = read_number(value, path);
    if (!planar) {
      throw SpecError(path,
                      "a single number (the planar I_zz) needs a planar base; "
                      "give [Ixx, Iyy, Izz] or a 3x3 matrix");
    }
    // A thin plate in the x-y plane: positive definite and on the triangle limit Ixx + Iyy = Izz.
    return Vec3(0.5 * izz, 0.5 * izz, izz).asDiagonal();
  }
  const auto is_array = [](const Json& element) { return element.is_array(); };
  if (value.size() == 3 && std::none_of(value.begin(), value.end(), is_array)) {
    return read_vec3(value, path).asDiagonal();
  }
  if (value.size() == 3 && std::all_of(value.begin(), value.end(), is_array)) {
    Mat3 inertia;
    for (std::size_t r = 0; r < 3; ++r) {
      inertia.row(static_cast<Eigen::Index>(r)) = read_vec3(value[r], element_path(path, r));
    }
    return inertia;
  }
  throw SpecError(path, "must be a number (planar I_zz), [Ixx, Iyy, Izz] or a 3x3 matrix");
}

// Fields left out take the values of `defaults(mass)`, the body's default shape.
template <class Defaults>
BodySpec body_from_json(const Json& value, const std::string& path, bool planar,
                        double default_mass_kg, Defaults defaults) {
  ObjectReader in(value, path);
  double mass_kg = default_mass_kg;
  in.read_number("mass_kg", mass_kg);
  BodySpec body = defaults(mass_kg);
  in.read_vec3("com_m", body.com_m);
  if (const Json* inertia = in.get("inertia_kgm2")) {
    body.inertia_kgm2 = inertia_from_json(*inertia, in.path_of("inertia_kgm2"), planar);
  }
  in.finish();
  return body;
}

Mat3 quaternion_from_json(const Json& value, const std::string& path) {
  const core::VecX wxyz = read_vector(value, path, 4);
  const double norm = wxyz.norm();
  if (norm == 0.0) throw SpecError(path, "must not be the zero quaternion");
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
    throw SpecError(path,
                    "must be a unit quaternion [w, x, y, z] (norm " + std::to_string(norm) + ")");
  }
  return core::Quat(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized().toRotationMatrix();
}

// Roll about x, then pitch about y, then yaw about z, all about fixed axes (as URDF).
Mat3 rpy_from_json(const Json& value, const std::string& path) {
  const Vec3 rpy = read_vec3(value, path);
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Pose origin_from_json(const Json& value, const std::string& path, const Vec3& default_position) {
  ObjectReader in(value, path);
  Pose pose;
  pose.position = default_position;
  in.read_vec3("position_m", pose.position);
  const Json* rotation = in.get("rotation");
  const Json* rpy = in.get("rpy_rad");
  if (rotation != nullptr && rpy != nullptr) {
    throw SpecError(in.path_of("rpy_rad"), "give either rotation or rpy_rad, not both");
  }
  if (rotation != nullptr) pose.rotation = quaternion_from_json(*rotation, in.path_of("rotation"));
  if (rpy != nullptr) pose.rotation = rpy_from_json(*rpy, in.path_of("rpy_rad"));
  in.finish();
  return pose;
}

// null or absent: unlimited.
void read_bound(ObjectReader& in, std::string_view key, double& bound) {
  const Json* value = in.get(key);
  if (value != nullptr && !value->is_null()) bound = read_number(*value, in.path_of(key));
}

JointLimits limits_from_json(const Json& value, const std::string& path) {
  ObjectReader in(value, path);
  JointLimits limits;
  read_bound(in, "position_min", limits.position_min);
  read_bound(in, "position_max", limits.position_max);
  read_bound(in, "velocity_max", limits.velocity_max);
  read_bound(in, "torque_max", limits.torque_max);
  in.finish();
  return limits;
}

LinkSpec link_from_json(const Json& value, const std::string& path, bool planar,
                        const Vec3& default_origin) {
  ObjectReader in(value, path);
  LinkSpec link;
  in.read_string("name", link.name);
  if (const Json* joint = in.get("joint")) {
    link.joint = read_enum<JointType>(
        *joint, in.path_of("joint"),
        {{"revolute", JointType::Revolute}, {"prismatic", JointType::Prismatic}});
  }
  in.read_vec3("axis", link.axis);
  link.origin.position = default_origin;
  if (const Json* origin = in.get("origin")) {
    link.origin = origin_from_json(*origin, in.path_of("origin"), default_origin);
  }
  link.length_m = core::kPaperLinkLength_m;
  in.read_number("length_m", link.length_m);
  const auto bar = [&link](double mass_kg) { return core::solid_bar(mass_kg, link.length_m); };
  const Json* body = in.get("body");
  link.body = body != nullptr
                  ? body_from_json(*body, in.path_of("body"), planar, core::kPaperLinkMass_kg, bar)
                  : bar(core::kPaperLinkMass_kg);
  if (const Json* limits = in.get("limits")) {
    link.limits = limits_from_json(*limits, in.path_of("limits"));
  }
  in.finish();
  return link;
}

BaseSpec base_from_json(const Json& value, const std::string& path) {
  ObjectReader in(value, path);
  BaseSpec base;
  if (const Json* type = in.get("type")) {
    base.type = read_enum<BaseType>(*type, in.path_of("type"),
                                    {{"planar", BaseType::Planar}, {"spatial", BaseType::Spatial}});
  }
  const bool planar = base.type == BaseType::Planar;
  const Json* body = in.get("body");
  base.body = body != nullptr ? body_from_json(*body, in.path_of("body"), planar,
                                               kDefaultBaseMass_kg, default_base_body)
                              : default_base_body(kDefaultBaseMass_kg);
  in.finish();
  return base;
}

bool is_paper_shorthand(const Json& model) { return model.is_object() && model.contains("paper"); }

ModelSpec paper_shorthand_from_json(ObjectReader& model) {
  model.forbid("base", "cannot be combined with the paper shorthand");
  model.forbid("links", "cannot be combined with the paper shorthand");
  ObjectReader paper(model.require("paper"), model.path_of("paper"));
  double mass_ratio = core::kPaperMassRatio;
  if (paper.read_number("mass_ratio", mass_ratio) && !(mass_ratio > 0.0)) {
    throw SpecError(paper.path_of("mass_ratio"), "must be > 0");
  }
  paper.finish();
  model.finish();
  return core::paper_model_spec(mass_ratio);
}

Json inertia_to_json(const Mat3& inertia) {
  const bool diagonal = (inertia - Mat3(inertia.diagonal().asDiagonal())).isZero(0.0);
  return diagonal ? vec3_to_json(inertia.diagonal()) : matrix_to_json(inertia);
}

Json body_to_json(const BodySpec& body) {
  return Json{{"mass_kg", body.mass_kg},
              {"com_m", vec3_to_json(body.com_m)},
              {"inertia_kgm2", inertia_to_json(body.inertia_kgm2)}};
}

Json origin_to_json(const Pose& pose) {
  core::Quat q(pose.rotation);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the same rotation; keep w >= 0
  return Json{{"position_m", vec3_to_json(pose.position)},
              {"rotation", Json::array({q.w(), q.x(), q.y(), q.z()})}};
}

Json limits_to_json(const JointLimits& limits) {
  return Json{{"position_min", bound_to_json(limits.position_min)},
              {"position_max", bound_to_json(limits.position_max)},
              {"velocity_max", bound_to_json(limits.velocity_max)},
              {"torque_max", bound_to_json(limits.torque_max)}};
}

Json link_to_json(const LinkSpec& link) {
  return Json{{"name", link.name},
              {"joint", link.joint == JointType::Revolute ? "revolute" : "prismatic"},
              {"axis", vec3_to_json(link.axis)},
              {"origin", origin_to_json(link.origin)},
              {"length_m", link.length_m},
              {"body", body_to_json(link.body)},
              {"limits", limits_to_json(link.limits)}};
}

}  // namespace

ModelSpec model_spec_from_json(const Json& value) {
  ObjectReader model(value, "");
  if (is_paper_shorthand(value)) return paper_shorthand_from_json(model);
  ModelSpec spec;
  const Json* base = model.get("base");
  spec.base =
      base != nullptr ? base_from_json(*base, "base") : base_from_json(Json::object(), "base");
  const bool planar = spec.base.type == BaseType::Planar;
  if (const Json* links = model.get("links")) {
    read_array(*links, "links");
    for (std::size_t i = 0; i < links->size(); ++i) {
      // Each joint sits at the tip of the previous link unless its origin says otherwise.
      const Vec3 default_origin =
          i == 0 ? Vec3::Zero() : Vec3(spec.links.back().length_m, 0.0, 0.0);
      spec.links.push_back(
          link_from_json((*links)[i], element_path("links", i), planar, default_origin));
    }
  } else {
    spec.links =
        core::paper_model_spec().links;  // the paper's two-link arm, mounted on the top edge
  }
  model.finish();
  return spec;
}

Json model_spec_to_json(const ModelSpec& spec) {
  Json links = Json::array();
  for (const LinkSpec& link : spec.links) links.push_back(link_to_json(link));
  return Json{{"base",
               {{"type", spec.base.type == BaseType::Planar ? "planar" : "spatial"},
                {"body", body_to_json(spec.base.body)}}},
              {"links", std::move(links)}};
}

LoadedModel load_model(const Json& value) {
  core::RobotModel model(model_spec_from_json(value));
  core::VecX q = is_paper_shorthand(value) ? core::paper_initial_configuration(model)
                                           : model.neutral_configuration();
  return LoadedModel{std::move(model), std::move(q)};
}

}  // namespace floatarm::server::codec
