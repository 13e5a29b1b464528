// mount_from_model: an LRF's mount pose from the URDF, and the set-up errors naming the frame
// (not in the URDF, not fixed to the base, not level).
#include "dtr/leg_tracker/urdf_mount.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "dtr/common/config.hpp"

namespace dtr::leg_tracker {
namespace {

std::string urdf_text() {
  std::ifstream in(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const RobotModel& m, const std::string& frame) {
  try {
    mount_from_model(m, frame);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(UrdfMount, TheMountPosesOfTheRobotsLrfs) {
  const RobotModel m = RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  const MountPose l = mount_from_model(m, "lrf_left_link");
  EXPECT_NEAR(l.x, 0.24, 1e-12);
  EXPECT_NEAR(l.y, 0.17, 1e-12);
  EXPECT_NEAR(l.yaw, 0.3490658503988659, 1e-12);
  const MountPose r = mount_from_model(m, "lrf_right_link");
  EXPECT_NEAR(r.y, -0.17, 1e-12);
  EXPECT_NEAR(r.yaw, -0.3490658503988659, 1e-12);
}

TEST(UrdfMount, AFrameNotInTheUrdfNamesTheLrfFramesThere) {
  const RobotModel m = RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  const std::string e = error_of(m, "lrf_rear_link");
  EXPECT_NE(e.find("LRF 'lrf_rear_link' is not a frame of"), std::string::npos) << e;
  EXPECT_NE(e.find("(LRF frames there: lrf_left_link, lrf_right_link)"), std::string::npos) << e;
}

TEST(UrdfMount, AFrameAJointMovesIsRefused) {
  const RobotModel m = RobotModel::load(std::string(DTR_CONFIG_DIR) + "/robot.urdf");
  const std::string e = error_of(m, "contact_hip_link");
  EXPECT_EQ(e, "LRF frame 'contact_hip_link' is not rigidly fixed to base_link");
}

TEST(UrdfMount, ATiltedScanPlaneIsRefused) {
  std::string xml = urdf_text();
  const std::string level = R"(<origin xyz="0.24 0.17 0.20" rpy="0 0 0.3490658503988659"/>)";
  const std::size_t at = xml.find(level);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, level.size(), R"(<origin xyz="0.24 0.17 0.20" rpy="0 0.05 0.3490658503988659"/>)");
  const RobotModel tilted = RobotModel::from_string(xml, "tilted.urdf");
  EXPECT_EQ(error_of(tilted, "lrf_left_link"),
            "LRF frame 'lrf_left_link' is tilted by more than 2 deg: the tracker needs level scan "
            "planes");
  // 1 deg is level enough.
  xml = urdf_text();
  xml.replace(xml.find(level), level.size(),
              R"(<origin xyz="0.24 0.17 0.20" rpy="0.0175 0 0.3490658503988659"/>)");
  EXPECT_NO_THROW(mount_from_model(RobotModel::from_string(xml, "tilted.urdf"), "lrf_left_link"));
}

}  // namespace
}  // namespace dtr::leg_tracker
