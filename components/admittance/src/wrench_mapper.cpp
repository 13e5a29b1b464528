#include "dtr/admittance/wrench_mapper.hpp"

#include <limits>

namespace dtr::admittance {

WrenchMapper::WrenchMapper(const RobotModel& model, WrenchSign sign)
    : model_(model), sign_(sign == WrenchSign::robot_on_partner ? 1.0 : -1.0) {
  const auto& frames = model.frames();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].joint >= 0) joint_frame_[static_cast<std::size_t>(frames[i].joint)] = i;
  }
}

Axes WrenchMapper::map(RobotModel::FrameId frame, const std::array<double, 3>& force,
                       const std::array<double, 3>& torque,
                       const JointPositions& q) const noexcept {
  if (frame >= model_.frames().size()) return filled(std::numeric_limits<double>::quiet_NaN());
  const auto& frames = model_.frames();
  if (!cache_.valid || cache_.frame != frame) {
    cache_.valid = false;
    cache_.frame = frame;
    cache_.mask = frames[frame].moved_by;
    for (std::size_t j = kQ1; j < kAxes; ++j) cache_.mask |= frames[joint_frame_[j]].moved_by;
  }
  bool same = cache_.valid;
  for (std::size_t j = 0; j < kAxes && same; ++j) {
    if ((cache_.mask & (1u << j)) && !(q[j] == cache_.q[j])) same = false;
  }
  if (!same) {
    // The sensor's frame and the q1..q4 frames in one pass (each joint transform once).
    std::array<RobotModel::FrameId, 1 + kAxes - kQ1> ids{};
    std::array<Eigen::Isometry3d, 1 + kAxes - kQ1> in_base;
    ids[0] = frame;
    for (std::size_t j = kQ1; j < kAxes; ++j) ids[1 + j - kQ1] = joint_frame_[j];
    model_.frames_in_base(ids.data(), ids.size(), q, in_base.data());
    cache_.sensor = in_base[0];
    for (std::size_t j = kQ1; j < kAxes; ++j) cache_.joint[j] = in_base[1 + j - kQ1];
    cache_.q = q;
    cache_.valid = true;
  }
  const Eigen::Isometry3d& t = cache_.sensor;
  const Eigen::Vector3d f = sign_ * (t.linear() * Eigen::Vector3d(force[0], force[1], force[2]));
  const Eigen::Vector3d m =
      sign_ * (t.linear() * Eigen::Vector3d(torque[0], torque[1], torque[2])) +
      t.translation().cross(f);
  Axes out{};
  out[kX] = f.x();
  out[kY] = f.y();
  out[kPhi] = m.z();
  for (std::size_t j = kQ1; j < kAxes; ++j) {
    const Eigen::Isometry3d& jt = cache_.joint[j];
    const auto& fr = frames[joint_frame_[j]];
    const Eigen::Vector3d a = jt.linear() * fr.axis;
    out[j] = fr.prismatic ? f.dot(a) : (m - jt.translation().cross(f)).dot(a);
  }
  return out;
}

}  // namespace dtr::admittance
