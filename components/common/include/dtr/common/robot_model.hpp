#pragma once
// The robot model: the URDF (config/robot.urdf) parsed with urdfdom, checked on load, and
// turned into what the components need at run time: frame transforms, joint limits, the
// omni-base kinematics, the motion-space inertia and the payload of the F/T sensor.
//
// Conventions (see the comment at the top of config/robot.urdf):
// - SI units: m, kg, rad, s, N, N m. Angles counter-clockwise positive.
// - base_link on the floor at the base centre; +x forward (towards the partner), +y left, +z up.
// - Joint order everywhere (JointPositions, limits(), joint_names(), dtr/joints/*):
//   wheel_1, wheel_2, wheel_3, q1, q2, q3, q4.
// - Motion space X = [x, y, phi, q1, q2, q3, q4]; its velocity is the base twist
//   [vx, vy, wz] expressed in base_link followed by the joint rates of q1..q4.
//
// Errors: load() / from_string() throw RobotModelError naming the source, the element and
// why. After a successful load nothing throws except the std::string_view overloads given an
// unknown frame name (a programming error, RobotModelError listing the known frames); the
// FrameId overloads are noexcept and allocation-free, for control loops.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace urdf {
class Link;
}  // namespace urdf

namespace dtr {

class RobotModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Indices into JointPositions / limits() / joint_names().
enum JointIndex : std::size_t {
  kWheel1 = 0,
  kWheel2 = 1,
  kWheel3 = 2,
  kQ1 = 3,
  kQ2 = 4,
  kQ3 = 5,
  kQ4 = 6,
  kJointCount = 7,
};

// rad (wheels, q2..q4) or m (q1), in JointIndex order. The wheel angles move only the wheel
// links' own frames.
using JointPositions = std::array<double, kJointCount>;

struct JointLimits {
  double lower;             // rad or m; -inf for a continuous joint
  double upper;             // rad or m; +inf for a continuous joint
  double max_velocity;      // rad/s or m/s (URDF <limit velocity>)
  double max_acceleration;  // rad/s^2 or m/s^2 (robot_limits.yaml)
  double max_effort;        // N m or N (URDF <limit effort>)
  bool continuous;          // true for the wheels: no position limit
};

struct WheelGeometry {
  double radius;    // m, from the wheel link's collision cylinder
  double distance;  // m, from the base centre to the wheel centre (in the floor plane)
  double angle;     // rad in [0, 2 pi): wheel position around the centre, from base +x, CCW
  // Unit vector (base x, y): the direction the wheel centre moves for a positive wheel
  // rotation, = joint axis x base z. In config/robot.urdf it is the CCW tangent.
  Eigen::Vector2d rolling_direction;
};

// Mass and centre of mass of the links downstream of a frame (the frame's own link included).
struct MassAndCom {
  double mass;          // kg
  Eigen::Vector3d com;  // m, in the frame; zero when mass == 0
};

class RobotModel {
 public:
  using FrameId = std::size_t;
  static constexpr FrameId kBaseFrame = 0;  // base_link is always frame 0

  // Parses the URDF file and the acceleration limits from robot_limits.yaml in the URDF's
  // directory. Throws RobotModelError.
  static RobotModel load(const std::string& urdf_path);
  static RobotModel load(const std::string& urdf_path, const std::string& limits_path);
  // `source_name` names the text in messages. Acceleration limits from
  // default_config_path("robot_limits.yaml") (config.hpp).
  static RobotModel from_string(const std::string& xml, const std::string& source_name);
  // Acceleration limits from YAML text (`limits_source` names it in messages).
  static RobotModel from_string(const std::string& xml, const std::string& source_name,
                                const std::string& limits_yaml, const std::string& limits_source);

  const std::string& source() const noexcept { return source_; }
  const std::string& robot_name() const noexcept { return robot_name_; }

  // ---- frames (every URDF link is a frame) ----
  bool has_frame(std::string_view name) const noexcept;
  std::optional<FrameId> frame_id(std::string_view name) const noexcept;
  const std::string& frame_name(FrameId id) const noexcept;  // "" when out of range
  const std::vector<std::string>& frame_names() const noexcept { return frame_names_; }

  // Pose of `to_frame` in `from_frame` (maps coordinates in to_frame to from_frame) at q.
  Eigen::Isometry3d transform(std::string_view from_frame, std::string_view to_frame,
                              const JointPositions& q) const;
  Eigen::Isometry3d transform(FrameId from_frame, FrameId to_frame,
                              const JointPositions& q) const noexcept;
  // Pose of the frame in base_link.
  Eigen::Isometry3d frame_in_base(std::string_view name, const JointPositions& q) const;
  Eigen::Isometry3d frame_in_base(FrameId id, const JointPositions& q) const noexcept;
  // frame_in_base() of n frames at once (out[i] for ids[i]), the same bits, each frame's
  // own joint transform computed once for all of them. noexcept, allocation-free.
  void frames_in_base(const FrameId* ids, std::size_t n, const JointPositions& q,
                      Eigen::Isometry3d* out) const noexcept;
  // True when the frame is rigidly fixed to base_link (only fixed joints up to it), e.g.
  // the LRF mounts: then frame_in_base() does not depend on q.
  bool is_fixed_to_base(FrameId id) const noexcept;

  // ---- joints ----
  const std::array<std::string, kJointCount>& joint_names() const noexcept {
    return joint_names_;
  }
  const std::array<JointLimits, kJointCount>& limits() const noexcept { return limits_; }
  // Joint axis (unit) in base_link at q = 0. q1..q4: +z in config/robot.urdf.
  const Eigen::Vector3d& joint_axis_in_base(std::size_t joint) const noexcept;

  // ---- omni base ----
  const std::array<WheelGeometry, 3>& wheels() const noexcept { return wheels_; }
  // Wheel angular speeds (rad/s, wheel_1..3) = base_to_wheels() * [vx, vy, wz] (base frame,
  // m/s, rad/s). Row i = [d_x, d_y, p_x d_y - p_y d_x] / r_i with the wheel position p and
  // rolling direction d: the wheel turns with the component of its centre's velocity along d.
  const Eigen::Matrix3d& base_to_wheels() const noexcept { return base_to_wheels_; }
  // Its inverse: base twist [vx, vy, wz] from the three wheel speeds.
  const Eigen::Matrix3d& wheels_to_base() const noexcept { return wheels_to_base_; }

  // ---- mass properties ----
  double total_mass() const noexcept { return total_mass_; }
  // Full 7x7 rigid-body inertia matrix in the motion space (velocity coordinates above):
  // M = sum over links of m Jv^T Jv + Jw^T I Jw with each link's centre-of-mass Jacobian. It
  // is symmetric positive definite; its diagonal is, per axis: total mass (x, y), the whole
  // robot's z-inertia about the base centre (phi, parallel-axis theorem), the mass moved by
  // q1 (q1), and the inertia of the links moved by q2 / q3 / q4 about that joint's axis.
  // Off-diagonal terms couple e.g. phi with q2..q4 and x, y with phi (centre of mass off the
  // base centre). Use .diagonal() for per-axis (decoupled) inertias. Wheel spin and motor
  // rotor inertias are not modelled (the wheels count as rigid with the base).
  Eigen::Matrix<double, 7, 7> motion_space_inertia(const JointPositions& q) const noexcept;
  // Its diagonal only (what Md of eq. 1 takes), by the same arithmetic, bit for bit
  // (tests/common), at a fraction of the cost.
  std::array<double, 7> motion_space_inertia_diagonal(const JointPositions& q) const noexcept;
  // Mass and centre of mass (in the frame) of the frame's link and every link downstream of
  // it, e.g. payload_mass_and_com("ft_sensor_link", q) for the F/T gravity compensation.
  MassAndCom payload_mass_and_com(std::string_view frame, const JointPositions& q) const;
  MassAndCom payload_mass_and_com(FrameId frame, const JointPositions& q) const noexcept;
  // Mass and centre of mass of the whole robot in base_link.
  MassAndCom centre_of_mass(const JointPositions& q) const noexcept;

  // One link (= frame) of the tree; frames are ordered parents first (base_link = 0).
  struct Frame {
    std::string name;
    std::size_t parent;           // index of the parent frame; == own index for base_link
    std::string joint_name;       // joint from the parent ("" for base_link)
    Eigen::Isometry3d origin;     // joint origin: child frame in parent frame at q = 0
    int joint;                    // JointIndex of the moving joint, -1 for fixed
    bool prismatic;               // with joint >= 0: translation, else rotation
    Eigen::Vector3d axis;         // unit, in this (child) frame
    double mass;                  // kg
    Eigen::Vector3d com;          // m, in this frame
    Eigen::Matrix3d inertia;      // about the centre of mass, axes of this frame
    std::uint8_t moved_by;        // bit j set: joint j moves this frame relative to the base
  };
  const std::vector<Frame>& frames() const noexcept { return frames_; }

 private:
  RobotModel() = default;
  static RobotModel build(const std::string& xml, const std::string& source,
                          const std::string& limits_yaml, const std::string& limits_source);
  // build(), model assembly in order (each step runs its URDF checks, robot_model.cpp): a
  // link's frame (and its joint), the tree's structure, one omni wheel, the wheels'
  // kinematics, the acceleration limits.
  void add_frame(const urdf::Link& link, bool root, const std::string& source);
  void check_structure(const std::string& source) const;
  void add_wheel(std::size_t w, const urdf::Link& link, const std::string& source);
  void check_wheel_kinematics(const std::string& source);
  void read_acceleration_limits(const std::string& limits_yaml, const std::string& limits_source);
  FrameId require_frame(std::string_view name) const;
  Eigen::Isometry3d local(const Frame& f, const JointPositions& q) const noexcept;
  bool is_ancestor_or_self(FrameId ancestor, FrameId frame) const noexcept;
  // motion_space_inertia_diagonal: one frame's terms, and those of the frames no joint moves.
  struct FixedInertia {
    bool fixed = false;
    std::array<double, 7> v{}, w{};
  };
  void diagonal_terms(const Frame& f, const Eigen::Isometry3d& t_in_base,
                      const std::array<Eigen::Vector3d, kJointCount>& axis,
                      const std::array<Eigen::Vector3d, kJointCount>& point,
                      std::array<double, 7>& v, std::array<double, 7>& w) const noexcept;
  void precompute_fixed_inertia();
  std::vector<FixedInertia> fixed_inertia_;
  // Every frame's terms at q = 0, used when the joints that move it are at +0.0 (the wheels:
  // the controller passes their angles as 0): the same inputs, so the same bits.
  std::vector<FixedInertia> zero_inertia_;

  std::string source_;
  std::string robot_name_;
  std::vector<Frame> frames_;
  std::vector<std::string> frame_names_;
  std::array<std::string, kJointCount> joint_names_;
  std::array<JointLimits, kJointCount> limits_{};
  std::array<FrameId, kJointCount> joint_child_{};  // frame moved by each joint
  std::array<Eigen::Vector3d, kJointCount> axis_in_base_{};
  std::array<WheelGeometry, 3> wheels_{};
  Eigen::Matrix3d base_to_wheels_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d wheels_to_base_ = Eigen::Matrix3d::Zero();
  double total_mass_ = 0.0;
};

}  // namespace dtr
