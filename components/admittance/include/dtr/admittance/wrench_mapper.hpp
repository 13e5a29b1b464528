#pragma once
// The measured wrench (force and torque at the origin of a URDF frame, in that frame's
// axes; dtr/ft/wrench with its frame_id, normally ft_sensor_link) to the generalised
// interaction force Fi in the motion space, through the URDF transforms at the current q:
//   f_b = R f,  m_b = R m + p x f_b          (the wrench at the base origin, base axes)
//   Fi_x = f_b.x, Fi_y = f_b.y, Fi_phi = m_b.z  (moment about the base's vertical axis)
//   Fi_q1 = f_b . a_q1 (prismatic),  Fi_qj = (m_b - p_j x f_b) . a_j (revolute q2..q4)
// with the joint axes a_j through their origins p_j at q. The sign follows
// AdmittanceConfig::wrench_sign. noexcept, allocation-free. The transforms are kept while
// the frame and the joint positions that move it and the q1..q4 frames stay the same (the
// arm moves slowly; the wheels do not move these frames): the same bits, computed once.
#include <array>

#include "dtr/admittance/axes.hpp"
#include "dtr/admittance/admittance_config.hpp"
#include "dtr/common/robot_model.hpp"

namespace dtr::admittance {

class WrenchMapper {
 public:
  WrenchMapper(const RobotModel& model, WrenchSign sign);
  // `frame` from RobotModel::frame_id(); an unknown frame gives NaN (the caller rejects it).
  Axes map(RobotModel::FrameId frame, const std::array<double, 3>& force,
           const std::array<double, 3>& torque, const JointPositions& q) const noexcept;

 private:
  const RobotModel& model_;
  double sign_;
  std::array<RobotModel::FrameId, kAxes> joint_frame_{};  // child frame of each joint
  // The transforms of the last call, valid for cache_frame_ at the joints in cache_mask_.
  struct Cache {
    bool valid = false;
    RobotModel::FrameId frame = 0;
    unsigned mask = 0;           // bit j: joint j moves one of the frames used
    JointPositions q{};
    Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
    std::array<Eigen::Isometry3d, kAxes> joint{};
  };
  mutable Cache cache_;
};

}  // namespace dtr::admittance
