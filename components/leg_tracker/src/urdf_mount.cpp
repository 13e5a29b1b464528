#include "dtr/leg_tracker/urdf_mount.hpp"

#include <cmath>

#include "dtr/common/config.hpp"

namespace dtr::leg_tracker {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

MountPose mount_from_model(const RobotModel& model, const std::string& frame) {
  const auto id = model.frame_id(frame);
  if (!id) {
    std::string known;
    for (const auto& f : model.frame_names()) {
      if (f.find("lrf") != std::string::npos) known += (known.empty() ? "" : ", ") + f;
    }
    throw ConfigError("LRF '" + frame + "' is not a frame of " + model.source() +
                      " (LRF frames there: " + known + ")");
  }
  if (!model.is_fixed_to_base(*id)) {
    throw ConfigError("LRF frame '" + frame + "' is not rigidly fixed to base_link");
  }
  const Eigen::Isometry3d T = model.frame_in_base(*id, JointPositions{});
  if (T.linear()(2, 2) < std::cos(2.0 * kPi / 180.0)) {
    throw ConfigError("LRF frame '" + frame +
                      "' is tilted by more than 2 deg: the tracker needs level scan planes");
  }
  return {T.translation().x(), T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
}

}  // namespace dtr::leg_tracker
