#pragma once
// Workspace: everything a dynamics computation writes, allocated once for one
// model (like MuJoCo's mjData, Pinocchio's Data). Calls on a workspace allocate
// nothing, so one model can drive many simulations, one workspace per thread.

#include <memory>

#include "floatarm/core/robot_model.hpp"

namespace floatarm::core {

namespace detail {
struct WorkspaceData;
}

class Workspace {
 public:
  explicit Workspace(const RobotModel& model);
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  int nv() const { return static_cast<int>(acceleration.size()); }

  MatX mass_matrix;        // M(q), nv x nv
  VecX bias;               // N(q, v), nv
  VecX generalized_force;  // τ from inverse dynamics, nv
  VecX acceleration;       // v̇ from forward dynamics, nv
  VecX rhs;                // scratch: τ − N, nv
  MatX factor;             // scratch: Cholesky factor of M, nv x nv

  detail::WorkspaceData& data() { return *data_; }

 private:
  std::unique_ptr<detail::WorkspaceData> data_;
};

}  // namespace floatarm::core
