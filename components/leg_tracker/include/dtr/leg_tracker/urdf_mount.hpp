#pragma once
// An LRF's mount pose (its scan frame in base_link: x, y, yaw) from the robot model: the
// frame must be in the URDF, rigidly fixed to base_link and level (tilted by at most 2 deg:
// the tracker needs level scan planes). Set-up only.
#include <string>

#include "dtr/common/robot_model.hpp"
#include "dtr/leg_tracker/mount_pose.hpp"

namespace dtr::leg_tracker {

// Throws ConfigError naming the frame (and, when it is not in the URDF, the LRF frames there).
MountPose mount_from_model(const RobotModel& model, const std::string& frame);

}  // namespace dtr::leg_tracker
