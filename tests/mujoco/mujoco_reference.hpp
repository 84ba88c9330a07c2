#pragma once
// A MuJoCo copy of a floatarm ModelSpec, for the cross-checks in tests/mujoco/
// and the reference timings in bench/. MuJoCo is only ever a reference: nothing
// in core/ depends on it.
//
// The copy follows the conventions of robot_model.hpp, so MuJoCo's qpos, qvel
// and qacc are floatarm's q, v and v̇ element for element:
//   - the base body's frame is floatarm's base frame; its <inertial> sits at
//     base.body.com_m with the inertia in principal axes (see inertial_element);
//   - planar base: slide x, slide y, then hinge z in the base body (the slides
//     first, so they move along the inertial axes, docs/dependencies.md);
//     spatial base: a free joint, whose qvel is [inertial linear velocity of the
//     body origin, body-frame angular velocity] like floatarm's v;
//   - link i is a child body at origin.position / origin.rotation in its parent
//     with its joint at the body origin along `axis` (hinge or slide);
//   - no gravity, no geoms (so no contacts), no damping, armature or limits.
// Joint torques go in through qfrc_applied with zero base entries.

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <cstring>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "floatarm/core/model_spec.hpp"
#include "floatarm/core/robot_model.hpp"

namespace floatarm::testing {

// The inertia (about the CoM, body axes) the MuJoCo copy gets. Spatial models
// keep the spec's inertia. In a planar model every body frame keeps its z axis
// along the inertial z axis and every angular velocity is along z, so only
// I_zz enters the dynamics: (ω × I ω)·e_z = 0 and ½ ωᵀ I ω = ½ I_zz ω_z². The
// paper's bars (axial moment 1e-6 of the transverse one) and plate (I_zz =
// I_xx + I_yy) sit on MuJoCo's triangle-inequality limit, so the copy uses the
// harmless isotropic inertia I_zz·1 instead (docs/dependencies.md). floatarm
// keeps the original spec, which also checks that the other entries do not leak
// into its planar dynamics.
inline core::Mat3 mujoco_inertia(const core::BodySpec& body, bool planar) {
  if (!planar) return body.inertia_kgm2;
  return body.inertia_kgm2(2, 2) * core::Mat3::Identity();
}

namespace detail {

inline std::string numbers(std::initializer_list<double> values) {
  std::ostringstream out;
  out << std::setprecision(17);
  bool first = true;
  for (double value : values) {
    if (!first) out << ' ';
    out << value;
    first = false;
  }
  return out.str();
}

// <inertial> in principal axes. MuJoCo's own diagonalisation of `fullinertia`
// (an iterative eig3 with a loose stopping tolerance) reproduces the inertia only
// to ~1e-7 relative, which shows up in M and qacc; Eigen's solver is exact to
// round-off, so the copy gives MuJoCo `quat` + `diaginertia` directly.
inline std::string inertial_element(const core::BodySpec& body, bool planar) {
  const core::Mat3 I = mujoco_inertia(body, planar);
  const Eigen::SelfAdjointEigenSolver<core::Mat3> eigen(I);
  core::Mat3 axes = eigen.eigenvectors();  // columns: principal axes in the body frame
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const core::Quat q(axes);
  const core::Vec3 moments = eigen.eigenvalues();
  return "<inertial pos=\"" + numbers({body.com_m.x(), body.com_m.y(), body.com_m.z()}) +
         "\" mass=\"" + numbers({body.mass_kg}) + "\" quat=\"" +
         numbers({q.w(), q.x(), q.y(), q.z()}) + "\" diaginertia=\"" +
         numbers({moments(0), moments(1), moments(2)}) + "\"/>";
}

}  // namespace detail

// MJCF text of the MuJoCo copy of `spec` (see the file comment). `timestep_s`
// and RK4 matter only to mj_step; mj_forward ignores them.
inline std::string to_mjcf(const core::ModelSpec& spec, double timestep_s = 0.01) {
  const bool planar = spec.base.type == core::BaseType::Planar;
  std::ostringstream xml;
  xml << "<mujoco model=\"floatarm\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option gravity=\"0 0 0\" timestep=\"" << detail::numbers({timestep_s})
      << "\" integrator=\"RK4\">\n"
      << "    <flag contact=\"disable\"/>\n"
      << "  </option>\n"
      << "  <worldbody>\n"
      << "    <body name=\"base\" pos=\"0 0 0\">\n";
  if (planar) {
    xml << "      <joint name=\"base_x\" type=\"slide\" axis=\"1 0 0\"/>\n"
        << "      <joint name=\"base_y\" type=\"slide\" axis=\"0 1 0\"/>\n"
        << "      <joint name=\"base_phi\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  } else {
    xml << "      <freejoint name=\"base\"/>\n";
  }
  xml << "      " << detail::inertial_element(spec.base.body, planar) << "\n";
  std::string indent = "      ";
  for (std::size_t i = 0; i < spec.links.size(); ++i) {
    const core::LinkSpec& link = spec.links[i];
    const core::Quat rotation(link.origin.rotation);
    const core::Vec3 axis = link.axis.normalized();
    const core::Vec3& p = link.origin.position;
    xml << indent << "<body name=\"link" << i << "\" pos=\""
        << detail::numbers({p.x(), p.y(), p.z()}) << "\" quat=\""
        << detail::numbers({rotation.w(), rotation.x(), rotation.y(), rotation.z()}) << "\">\n";
    indent += "  ";
    xml << indent << "<joint name=\"joint" << i << "\" type=\""
        << (link.joint == core::JointType::Revolute ? "hinge" : "slide")
        << "\" pos=\"0 0 0\" axis=\"" << detail::numbers({axis.x(), axis.y(), axis.z()})
        << "\"/>\n";
    xml << indent << detail::inertial_element(link.body, planar) << "\n";
  }
  for (std::size_t i = 0; i < spec.links.size(); ++i) {
    indent.resize(indent.size() - 2);
    xml << indent << "</body>\n";
  }
  xml << "    </body>\n  </worldbody>\n</mujoco>\n";
  return xml.str();
}

// An mjModel with one mjData, loaded from MJCF text through MuJoCo's virtual file system.
class MujocoModel {
 public:
  explicit MujocoModel(const std::string& mjcf) {
    // mjVFS holds 2000 file names of 1000 chars: far too big for the stack.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "floatarm_model.xml";
    const int size = static_cast<int>(mjcf.size());
    if (mj_makeEmptyFileVFS(vfs.get(), name, size) != 0) throw std::runtime_error("mjVFS: no room");
    const int index = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
    char error[1000] = "";
    m_ = mj_loadXML(name, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (m_ == nullptr) throw std::runtime_error(std::string("mj_loadXML: ") + error + "\n" + mjcf);
    d_ = mj_makeData(m_);
  }
  explicit MujocoModel(const core::ModelSpec& spec, double timestep_s = 0.01)
      : MujocoModel(to_mjcf(spec, timestep_s)) {}
  ~MujocoModel() {
    if (d_ != nullptr) mj_deleteData(d_);
    if (m_ != nullptr) mj_deleteModel(m_);
  }
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  const mjModel* model() const { return m_; }
  mjData* data() const { return d_; }

  // qpos = q, qvel = v, qfrc_applied = [0 (base), joint_torque].
  void set_state(const core::RobotModel& model, const core::VecX& q, const core::VecX& v,
                 const core::VecX& joint_torque) const {
    if (m_->nq != model.nq() || m_->nv != model.nv()) {
      throw std::logic_error("the MuJoCo copy has other dimensions than the floatarm model");
    }
    Eigen::Map<core::VecX>(d_->qpos, m_->nq) = q;
    Eigen::Map<core::VecX>(d_->qvel, m_->nv) = v;
    Eigen::Map<core::VecX> applied(d_->qfrc_applied, m_->nv);
    applied.head(model.base_dofs()).setZero();
    applied.tail(model.num_links()) = joint_torque;
  }

  Eigen::Map<const core::VecX> qacc() const { return {d_->qacc, m_->nv}; }
  Eigen::Map<const core::VecX> qfrc_bias() const { return {d_->qfrc_bias, m_->nv}; }
  Eigen::Map<const core::VecX> qpos() const { return {d_->qpos, m_->nq}; }
  Eigen::Map<const core::VecX> qvel() const { return {d_->qvel, m_->nv}; }

  // The dense mass matrix from d->qM (needs mj_forward, or at least mj_crb).
  core::MatX full_mass_matrix() const {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m_->nv, m_->nv);
    mj_fullM(m_, M.data(), d_->qM);
    return M;
  }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

}  // namespace floatarm::testing
