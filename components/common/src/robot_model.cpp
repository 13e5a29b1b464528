#include "dtr/common/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>

#include "dtr/common/config.hpp"

namespace dtr {
namespace {

constexpr std::array<const char*, kJointCount> kJointNames = {
    "wheel_1_joint", "wheel_2_joint", "wheel_3_joint", "q1_joint",
    "q2_joint",      "q3_joint",      "q4_joint"};

// Frames every component relies on (besides the joints' child links).
constexpr const char* kFtSensorFrame = "ft_sensor_link";
constexpr const char* kFtSensorJoint = "ft_sensor_joint";
constexpr std::array<const char*, 3> kContactFrames = {
    "contact_hip_link", "contact_left_hand_link", "contact_right_arm_link"};
constexpr std::array<const char*, 2> kLrfFrames = {"lrf_left_link", "lrf_right_link"};
constexpr std::size_t kMaxFrameNameLength = 31;  // IDL frame_id is string<31>
constexpr const char* kLimitsFileName = "robot_limits.yaml";

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RobotModelError(path + ": cannot open the " + what);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// urdfdom reports its errors through console_bridge only; collect them for the exception.
// One static handler (console_bridge keeps a pointer to the previous handler), used under
// a mutex, so parsing from several threads is safe.
class UrdfdomLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex g_parse_mutex;

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  // XML well-formedness first, for a message with the line and column.
  {
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
      throw RobotModelError(source + ": malformed XML at line " + std::to_string(doc.ErrorRow()) +
                            ", column " + std::to_string(doc.ErrorCol()) + ": " +
                            doc.ErrorDesc());
    }
  }
  std::lock_guard<std::mutex> lock(g_parse_mutex);
  static UrdfdomLog capture;
  capture.messages.clear();
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::useOutputHandler(previous);
  if (!model) {
    std::string why;
    for (const auto& m : capture.messages) why += (why.empty() ? "" : "; ") + m;
    if (!exception_text.empty()) why += (why.empty() ? "" : "; ") + exception_text;
    if (why.empty()) why = "urdfdom refused it without a message";
    throw RobotModelError(source + ": invalid URDF: " + why);
  }
  return model;
}

bool finite3(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p, const std::string& where) {
  const auto& t = p.position;
  const auto& r = p.rotation;
  if (!finite3(t.x, t.y, t.z) || !finite3(r.x, r.y, r.z) || !std::isfinite(r.w)) {
    throw RobotModelError(where + ": origin has non-finite numbers");
  }
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  if (q.norm() < 1e-9) throw RobotModelError(where + ": origin rotation is degenerate");
  q.normalize();
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = q.toRotationMatrix();
  iso.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  return iso;
}

Eigen::Isometry3d nan_isometry() noexcept {
  Eigen::Isometry3d t;
  t.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
  return t;
}

// ---- URDF checks: each throws a RobotModelError "SOURCE: ..." naming the joint, link or
// field at fault.

RobotModelError fail(const std::string& source, const std::string& what) {
  return RobotModelError(source + ": " + what);
}

// The root link is base_link (the mobile base).
urdf::LinkConstSharedPtr check_root(const urdf::ModelInterface& model, const std::string& source) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) throw fail(source, "the URDF has no root link");
  if (root->name != "base_link") {
    throw fail(source, "the root link must be 'base_link' (the mobile base), is '" + root->name + "'");
  }
  return root;
}

// The 7 actuated joints exist with their types (wheels continuous, q1 prismatic, q2..q4
// revolute).
void check_actuated_joints(const urdf::ModelInterface& model, const std::string& source) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const urdf::JointConstSharedPtr joint = model.getJoint(kJointNames[j]);
    if (!joint) throw fail(source, std::string("required joint '") + kJointNames[j] + "' is missing");
    const int expected = j < kQ1 ? urdf::Joint::CONTINUOUS
                         : j == kQ1 ? urdf::Joint::PRISMATIC
                                    : urdf::Joint::REVOLUTE;
    if (joint->type != expected) {
      throw fail(source, std::string("joint '") + kJointNames[j] + "' must be " +
                             type_name(expected) + ", is " + type_name(joint->type));
    }
  }
}

// ft_sensor_joint is fixed, its child ft_sensor_link.
void check_ft_sensor_joint(const urdf::ModelInterface& model, const std::string& source) {
  const urdf::JointConstSharedPtr ft = model.getJoint(kFtSensorJoint);
  if (!ft) throw fail(source, std::string("required joint '") + kFtSensorJoint + "' is missing");
  if (ft->type != urdf::Joint::FIXED) {
    throw fail(source, std::string("joint '") + kFtSensorJoint + "' must be fixed, is " +
                           type_name(ft->type));
  }
  if (ft->child_link_name != kFtSensorFrame) {
    throw fail(source, std::string("joint '") + kFtSensorJoint + "' must have child link '" +
                           kFtSensorFrame + "', has '" + ft->child_link_name + "'");
  }
}

// The contact frames and the LRF frames exist, each attached by a fixed joint.
void check_fixed_frames(const urdf::ModelInterface& model, const std::string& source) {
  std::vector<std::string> fixed_frames(kContactFrames.begin(), kContactFrames.end());
  fixed_frames.insert(fixed_frames.end(), kLrfFrames.begin(), kLrfFrames.end());
  for (const std::string& name : fixed_frames) {
    const urdf::LinkConstSharedPtr link = model.getLink(name);
    if (!link) throw fail(source, "required frame (link) '" + name + "' is missing");
    if (!link->parent_joint || link->parent_joint->type != urdf::Joint::FIXED) {
      throw fail(source, "frame '" + name + "' must be attached by a fixed joint" +
                             (link->parent_joint ? ", joint '" + link->parent_joint->name +
                                                       "' is " + type_name(link->parent_joint->type)
                                                 : std::string()));
    }
  }
}

std::vector<urdf::LinkConstSharedPtr> links_parents_first(const urdf::LinkConstSharedPtr& root) {
  std::vector<urdf::LinkConstSharedPtr> order{root};
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const auto& child : order[i]->child_links) order.push_back(child);
  }
  return order;
}

// A link's name fits the frame_id of the DDS types.
void check_frame_name(const urdf::Link& link, const std::string& where, const std::string& source) {
  if (link.name.size() > kMaxFrameNameLength) {
    throw fail(source, where + ": name longer than " + std::to_string(kMaxFrameNameLength) +
                           " characters (the frame_id of the DDS types)");
  }
}

struct LinkInertia {
  double mass;
  Eigen::Vector3d com;      // in the link frame
  Eigen::Matrix3d inertia;  // about the centre of mass, axes of the link frame
};

// <inertial>: required, positive finite mass, finite, positive definite, triangle inequality.
LinkInertia check_inertial(const urdf::Link& link, const std::string& where,
                           const std::string& source) {
  if (!link.inertial) throw fail(source, where + ": has no <inertial> (every link needs one)");
  const urdf::Inertial& in = *link.inertial;
  if (!std::isfinite(in.mass) || in.mass <= 0.0) {
    throw fail(source, where + ": mass " + num(in.mass) + " must be positive and finite" +
                           (in.mass == 0.0 ? " (missing or unreadable <mass value>?)" : ""));
  }
  if (!finite3(in.ixx, in.iyy, in.izz) || !finite3(in.ixy, in.ixz, in.iyz)) {
    throw fail(source, where + ": inertia has non-finite numbers");
  }
  const Eigen::Isometry3d inertial_origin = to_isometry(in.origin, where + " <inertial>");
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  const Eigen::Vector3d pm = eig.eigenvalues();  // ascending
  if (!(pm(0) > 0.0)) {
    throw fail(source, where + ": inertia is not positive definite (principal moments " +
                           num(pm(0)) + ", " + num(pm(1)) + ", " + num(pm(2)) + ")");
  }
  if (pm(0) + pm(1) < pm(2) * (1.0 - 1e-9)) {
    throw fail(source, where + ": inertia violates the triangle inequality (principal moments " +
                           num(pm(0)) + " + " + num(pm(1)) + " < " + num(pm(2)) + ")");
  }
  LinkInertia out;
  out.mass = in.mass;
  out.com = inertial_origin.translation();
  out.inertia = inertial_origin.linear() * inertia * inertial_origin.linear().transpose();
  return out;
}

// A joint that moves is one of the 7 actuated joints; returns its JointIndex.
std::size_t check_moving_joint(const urdf::Joint& joint, const std::string& jwhere,
                               const std::string& source) {
  const auto named = std::find(kJointNames.begin(), kJointNames.end(), joint.name);
  if (joint.type == urdf::Joint::FLOATING || joint.type == urdf::Joint::PLANAR ||
      joint.type == urdf::Joint::UNKNOWN || named == kJointNames.end()) {
    throw fail(source, jwhere + ": " + type_name(joint.type) +
                           " joint is not one of the 7 actuated joints (wheel_1..3_joint, "
                           "q1..q4_joint); other joints must be fixed");
  }
  return static_cast<std::size_t>(named - kJointNames.begin());
}

// <axis>: finite, non-zero; returns it normalised.
Eigen::Vector3d check_joint_axis(const urdf::Joint& joint, const std::string& jwhere,
                                 const std::string& source) {
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!axis.allFinite() || axis.norm() < 1e-9) {
    throw fail(source, jwhere + ": axis must be a finite non-zero vector");
  }
  return axis.normalized();
}

// <limit>: present; lower < upper, finite (not for a continuous joint); velocity and effort
// positive and finite. The acceleration limit comes from robot_limits.yaml.
JointLimits check_joint_limits(const urdf::Joint& joint, const std::string& jwhere,
                               const std::string& source) {
  if (!joint.limits) throw fail(source, jwhere + ": has no <limit> (position, velocity, effort)");
  const urdf::JointLimits& l = *joint.limits;
  JointLimits out{};
  out.continuous = joint.type == urdf::Joint::CONTINUOUS;
  if (out.continuous) {
    out.lower = -std::numeric_limits<double>::infinity();
    out.upper = std::numeric_limits<double>::infinity();
  } else {
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper)) {
      throw fail(source, jwhere + ": limit lower/upper must be finite");
    }
    if (l.lower > l.upper) {
      throw fail(source, jwhere + ": limit lower (" + num(l.lower) + ") > upper (" +
                             num(l.upper) + ")");
    }
    if (l.lower == l.upper) {
      throw fail(source, jwhere + ": limit lower == upper (" + num(l.lower) +
                             "): no range of motion (missing lower/upper attributes?)");
    }
    out.lower = l.lower;
    out.upper = l.upper;
  }
  if (!std::isfinite(l.velocity) || l.velocity <= 0.0) {
    throw fail(source, jwhere + ": limit velocity " + num(l.velocity) +
                           " must be positive and finite");
  }
  if (!std::isfinite(l.effort) || l.effort <= 0.0) {
    throw fail(source, jwhere + ": limit effort " + num(l.effort) + " must be positive and finite");
  }
  out.max_velocity = l.velocity;
  out.max_effort = l.effort;
  return out;
}

struct WheelCylinder {
  double radius;
  Eigen::Vector3d axis;  // in the wheel's link frame
};

// A wheel's link has a <collision> cylinder with a positive radius (the wheel radius).
WheelCylinder check_wheel_cylinder(const urdf::Link& link, const std::string& source) {
  std::shared_ptr<const urdf::Cylinder> cyl;
  Eigen::Vector3d cyl_axis = Eigen::Vector3d::UnitZ();
  if (link.collision && link.collision->geometry) {
    cyl = std::dynamic_pointer_cast<const urdf::Cylinder>(link.collision->geometry);
    if (cyl) {
      cyl_axis = to_isometry(link.collision->origin, "link '" + link.name + "' <collision>")
                     .linear() *
                 Eigen::Vector3d::UnitZ();
    }
  }
  if (!cyl || !std::isfinite(cyl->radius) || cyl->radius <= 0.0) {
    throw fail(source, "link '" + link.name +
                           "': a wheel needs a <collision> cylinder with a positive radius (the "
                           "wheel radius)");
  }
  return {cyl->radius, cyl_axis};
}

}  // namespace

// ------------------------------------------------------------------------------ loading

RobotModel RobotModel::load(const std::string& urdf_path) {
  const std::filesystem::path dir = std::filesystem::path(urdf_path).parent_path();
  const std::string limits = (dir.empty() ? std::filesystem::path(kLimitsFileName)
                                          : dir / kLimitsFileName)
                                 .string();
  return load(urdf_path, limits);
}

RobotModel RobotModel::load(const std::string& urdf_path, const std::string& limits_path) {
  const std::string xml = read_file(urdf_path, "URDF file");
  const std::string limits = read_file(
      limits_path, "acceleration limits file (URDF has no acceleration limit; see robot.urdf)");
  return build(xml, urdf_path, limits, limits_path);
}

RobotModel RobotModel::from_string(const std::string& xml, const std::string& source_name) {
  const std::string limits_path = default_config_path(kLimitsFileName);
  const std::string limits = read_file(
      limits_path, "acceleration limits file (URDF has no acceleration limit; see robot.urdf)");
  return build(xml, source_name, limits, limits_path);
}

RobotModel RobotModel::from_string(const std::string& xml, const std::string& source_name,
                                   const std::string& limits_yaml,
                                   const std::string& limits_source) {
  return build(xml, source_name, limits_yaml, limits_source);
}

RobotModel RobotModel::build(const std::string& xml, const std::string& source,
                             const std::string& limits_yaml, const std::string& limits_source) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(xml, source);
  RobotModel rm;
  rm.source_ = source;
  rm.robot_name_ = model->getName();

  // ---- required elements and joint types
  const urdf::LinkConstSharedPtr root = check_root(*model, source);
  check_actuated_joints(*model, source);
  check_ft_sensor_joint(*model, source);
  check_fixed_frames(*model, source);

  // ---- the tree, parents first, with per-link and per-joint checks
  const std::vector<urdf::LinkConstSharedPtr> order = links_parents_first(root);
  for (std::size_t i = 0; i < order.size(); ++i) rm.add_frame(*order[i], i == 0, source);
  rm.frames_[0].parent = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) rm.joint_names_[j] = kJointNames[j];

  // ---- structure: what the components assume about the tree
  const JointPositions zero{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    rm.axis_in_base_[j] =
        rm.frame_in_base(rm.joint_child_[j], zero).linear() * rm.frames_[rm.joint_child_[j]].axis;
  }
  rm.check_structure(source);

  // ---- omni wheels
  for (std::size_t w = 0; w < 3; ++w) {
    rm.add_wheel(w, *model->getLink(rm.frames_[rm.joint_child_[w]].name), source);
  }
  rm.check_wheel_kinematics(source);

  for (const Frame& f : rm.frames_) rm.total_mass_ += f.mass;

  // ---- acceleration limits (robot_limits.yaml)
  rm.read_acceleration_limits(limits_yaml, limits_source);
  rm.precompute_fixed_inertia();
  return rm;
}

void RobotModel::add_frame(const urdf::Link& link, bool root, const std::string& source) {
  const std::string where = "link '" + link.name + "'";
  check_frame_name(link, where, source);
  Frame f;
  f.name = link.name;
  f.parent = 0;
  f.origin = Eigen::Isometry3d::Identity();
  f.joint = -1;
  f.prismatic = false;
  f.axis = Eigen::Vector3d::UnitZ();
  f.moved_by = 0;
  const LinkInertia inertia = check_inertial(link, where, source);
  f.mass = inertia.mass;
  f.com = inertia.com;
  f.inertia = inertia.inertia;

  if (!root) {
    const urdf::Joint& joint = *link.parent_joint;
    const std::string jwhere = "joint '" + joint.name + "'";
    const auto parent_it =
        std::find_if(frames_.begin(), frames_.end(),
                     [&](const Frame& p) { return p.name == joint.parent_link_name; });
    f.parent = static_cast<std::size_t>(parent_it - frames_.begin());
    f.joint_name = joint.name;
    f.origin = to_isometry(joint.parent_to_joint_origin_transform, jwhere);
    f.moved_by = frames_[f.parent].moved_by;
    if (joint.type != urdf::Joint::FIXED) {
      const std::size_t j = check_moving_joint(joint, jwhere, source);
      f.joint = static_cast<int>(j);
      f.prismatic = joint.type == urdf::Joint::PRISMATIC;
      f.axis = check_joint_axis(joint, jwhere, source);
      f.moved_by = static_cast<std::uint8_t>(f.moved_by | (1u << j));
      limits_[j] = check_joint_limits(joint, jwhere, source);
      joint_child_[j] = frames_.size();
    }
  }
  frames_.push_back(f);
  frame_names_.push_back(f.name);
}

void RobotModel::check_structure(const std::string& source) const {
  const FrameId ft = *frame_id(kFtSensorFrame);
  for (const char* name : kLrfFrames) {
    if (!is_fixed_to_base(*frame_id(name))) {
      throw fail(source, std::string("frame '") + name +
                             "' must be fixed to base_link (only fixed joints between them): the "
                             "LRFs are on the mobile base");
    }
  }
  for (const char* name : kContactFrames) {
    if (!is_ancestor_or_self(ft, *frame_id(name))) {
      throw fail(source, std::string("frame '") + name + "' must be downstream of '" +
                             kFtSensorFrame + "' (the F/T sensor must measure the contact forces)");
    }
  }
  if (!is_ancestor_or_self(ft, joint_child_[kQ2])) {
    throw fail(source, std::string("joint 'q2_joint' must be downstream of '") + kFtSensorFrame +
                           "' (the F/T sensor is below q2)");
  }
  for (std::size_t j = kQ1; j < kJointCount; ++j) {
    const Eigen::Vector3d& a = axis_in_base_[j];
    if (a.head<2>().norm() > 1e-6) {
      throw fail(source, "joint '" + joint_names_[j] + "': axis must be vertical (base z), is (" +
                             num(a.x()) + ", " + num(a.y()) + ", " + num(a.z()) + ") in base_link");
    }
  }
}

void RobotModel::add_wheel(std::size_t w, const urdf::Link& link, const std::string& source) {
  const std::string jwhere = "joint '" + joint_names_[w] + "'";
  const FrameId wf = joint_child_[w];
  const Frame& frame = frames_[wf];
  if (!is_fixed_to_base(frame.parent)) {
    throw fail(source, jwhere + ": the wheel must be mounted on base_link (fixed to the base)");
  }
  const Eigen::Isometry3d pose = frame_in_base(wf, JointPositions{});
  const Eigen::Vector3d& a = axis_in_base_[w];
  if (std::abs(a.z()) > 1e-6) throw fail(source, jwhere + ": wheel axis must be horizontal");
  const WheelCylinder cyl = check_wheel_cylinder(link, source);
  if (std::abs(cyl.axis.dot(frame.axis)) < 1.0 - 1e-6) {
    throw fail(source,
               "link '" + frame.name + "': the collision cylinder's axis is not the joint axis");
  }
  const Eigen::Vector2d p = pose.translation().head<2>();
  WheelGeometry& g = wheels_[w];
  g.radius = cyl.radius;
  g.distance = p.norm();
  if (g.distance < 1e-3) throw fail(source, jwhere + ": the wheel is at the base centre");
  g.angle = std::atan2(p.y(), p.x());
  if (g.angle < 0.0) g.angle += 2.0 * kPi;
  if (g.angle >= 2.0 * kPi) g.angle = 0.0;
  g.rolling_direction = a.cross(Eigen::Vector3d::UnitZ()).head<2>().normalized();
  const Eigen::Vector2d& d = g.rolling_direction;
  base_to_wheels_.row(static_cast<Eigen::Index>(w))
      << d.x() / g.radius, d.y() / g.radius, (p.x() * d.y() - p.y() * d.x()) / g.radius;
}

void RobotModel::check_wheel_kinematics(const std::string& source) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(base_to_wheels_);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(2) > 1e-6 * s(0))) {
    throw fail(source,
               "the three wheels cannot produce every base twist (vx, vy, wz): the "
               "base-to-wheel matrix is singular; check the wheel joint origins and axes");
  }
  wheels_to_base_ = base_to_wheels_.inverse();
}

void RobotModel::read_acceleration_limits(const std::string& limits_yaml,
                                          const std::string& limits_source) {
  try {
    const ConfigNode cfg = ConfigNode::from_string(limits_yaml, limits_source);
    const ConfigNode acc = cfg.child("max_acceleration");
    const ConfigValidator check(limits_source);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double a = acc.get<double>(kJointNames[j]);
      check.positive(acc.path(kJointNames[j]), a);
      limits_[j].max_acceleration = a;
    }
    cfg.finish();
  } catch (const ConfigError& e) {
    throw RobotModelError(e.what());
  }
}

// ------------------------------------------------------------------------------ frames

bool RobotModel::has_frame(std::string_view name) const noexcept {
  return frame_id(name).has_value();
}

std::optional<RobotModel::FrameId> RobotModel::frame_id(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].name == name) return i;
  }
  return std::nullopt;
}

const std::string& RobotModel::frame_name(FrameId id) const noexcept {
  static const std::string empty;
  return id < frames_.size() ? frames_[id].name : empty;
}

RobotModel::FrameId RobotModel::require_frame(std::string_view name) const {
  if (auto id = frame_id(name)) return *id;
  std::string known;
  for (const auto& f : frames_) known += (known.empty() ? "" : ", ") + f.name;
  throw RobotModelError(source_ + ": unknown frame '" + std::string(name) + "'; frames: " +
                        known);
}

Eigen::Isometry3d RobotModel::local(const Frame& f, const JointPositions& q) const noexcept {
  if (f.joint < 0) return f.origin;
  const double v = q[static_cast<std::size_t>(f.joint)];
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (f.prismatic) {
    motion.translation() = v * f.axis;
  } else {
    motion.linear() = Eigen::AngleAxisd(v, f.axis).toRotationMatrix();
  }
  return f.origin * motion;
}

Eigen::Isometry3d RobotModel::frame_in_base(FrameId id, const JointPositions& q) const noexcept {
  if (id >= frames_.size()) return nan_isometry();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (FrameId i = id; i != kBaseFrame; i = frames_[i].parent) t = local(frames_[i], q) * t;
  return t;
}

void RobotModel::frames_in_base(const FrameId* ids, std::size_t n, const JointPositions& q,
                                Eigen::Isometry3d* out) const noexcept {
  constexpr std::size_t kMemo = 64;
  if (frames_.size() > kMemo) {
    for (std::size_t k = 0; k < n; ++k) out[k] = frame_in_base(ids[k], q);
    return;
  }
  std::array<Eigen::Isometry3d, kMemo> local_of;
  std::array<bool, kMemo> known{};
  for (std::size_t k = 0; k < n; ++k) {
    const FrameId id = ids[k];
    if (id >= frames_.size()) {
      out[k] = nan_isometry();
      continue;
    }
    // As frame_in_base(): t = local(i) * t from the frame up to the base.
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (FrameId i = id; i != kBaseFrame; i = frames_[i].parent) {
      if (!known[i]) {
        local_of[i] = local(frames_[i], q);
        known[i] = true;
      }
      t = local_of[i] * t;
    }
    out[k] = t;
  }
}

Eigen::Isometry3d RobotModel::frame_in_base(std::string_view name,
                                            const JointPositions& q) const {
  return frame_in_base(require_frame(name), q);
}

Eigen::Isometry3d RobotModel::transform(FrameId from_frame, FrameId to_frame,
                                        const JointPositions& q) const noexcept {
  if (from_frame >= frames_.size() || to_frame >= frames_.size()) return nan_isometry();
  return frame_in_base(from_frame, q).inverse(Eigen::Isometry) * frame_in_base(to_frame, q);
}

Eigen::Isometry3d RobotModel::transform(std::string_view from_frame, std::string_view to_frame,
                                        const JointPositions& q) const {
  return transform(require_frame(from_frame), require_frame(to_frame), q);
}

bool RobotModel::is_fixed_to_base(FrameId id) const noexcept {
  return id < frames_.size() && frames_[id].moved_by == 0;
}

bool RobotModel::is_ancestor_or_self(FrameId ancestor, FrameId frame) const noexcept {
  if (frame >= frames_.size()) return false;
  for (FrameId i = frame;; i = frames_[i].parent) {
    if (i == ancestor) return true;
    if (i == kBaseFrame) return false;
  }
}

const Eigen::Vector3d& RobotModel::joint_axis_in_base(std::size_t joint) const noexcept {
  static const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  return joint < kJointCount ? axis_in_base_[joint] : zero;
}

// ------------------------------------------------------------------------------ mass

namespace {

// Every frame in the base at q, each from its parent's: one product per frame, not one per
// frame and ancestor (the controller recomputes Md whenever the arm moves). Up to kFrames on
// the stack, no allocation; a bigger model does not fit (the caller takes the chain per frame).
inline std::uint64_t bits_of(double v) noexcept {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

struct FramesInBaseMemo {
  static constexpr std::size_t kFrames = 64;
};
template <typename Frames, typename Local>
class FramesInBase {
 public:
  FramesInBase(const Frames& frames, Local local) noexcept : frames_(frames), local_(local) {}
  bool fits() const noexcept { return frames_.size() <= FramesInBaseMemo::kFrames; }
  // Precondition: fits().
  Eigen::Isometry3d get(RobotModel::FrameId id) noexcept {
    if (id == RobotModel::kBaseFrame) return Eigen::Isometry3d::Identity();
    if (!known_[id]) {
      // The unknown chain up from id, then down from the first known ancestor (or the base).
      std::array<RobotModel::FrameId, FramesInBaseMemo::kFrames> chain;
      std::size_t n = 0;
      RobotModel::FrameId i = id;
      while (i != RobotModel::kBaseFrame && !known_[i]) {
        chain[n++] = i;
        i = frames_[i].parent;
      }
      Eigen::Isometry3d t = i == RobotModel::kBaseFrame ? Eigen::Isometry3d::Identity() : in_base_[i];
      while (n > 0) {
        const RobotModel::FrameId c = chain[--n];
        t = t * local_(c);
        in_base_[c] = t;
        known_[c] = true;
      }
    }
    return in_base_[id];
  }

 private:
  const Frames& frames_;
  Local local_;
  std::array<Eigen::Isometry3d, FramesInBaseMemo::kFrames> in_base_;
  std::array<bool, FramesInBaseMemo::kFrames> known_{};
};

}  // namespace

Eigen::Matrix<double, 7, 7> RobotModel::motion_space_inertia(
    const JointPositions& q) const noexcept {
  // Every frame in the base at q, each from its parent's (one product per frame, not one
  // per frame and ancestor: the controller recomputes Md whenever the arm moves). Up to
  // kMemoFrames on the stack (no allocation); a bigger model takes the chain per frame.
  FramesInBase in_base(frames_, [&](FrameId c) { return local(frames_[c], q); });
  auto base_of = [&](FrameId id) -> Eigen::Isometry3d {
    return in_base.fits() ? in_base.get(id) : frame_in_base(id, q);
  };
  // Joint frames (= child frames) of q1..q4 in the base at q.
  std::array<Eigen::Vector3d, kJointCount> axis{};
  std::array<Eigen::Vector3d, kJointCount> point{};
  for (std::size_t j = kQ1; j < kJointCount; ++j) {
    const Eigen::Isometry3d t = base_of(joint_child_[j]);
    axis[j] = t.linear() * frames_[joint_child_[j]].axis;
    point[j] = t.translation();
  }
  Eigen::Matrix<double, 7, 7> m = Eigen::Matrix<double, 7, 7>::Zero();
  for (FrameId i = 0; i < frames_.size(); ++i) {
    const Frame& f = frames_[i];
    const Eigen::Isometry3d t = base_of(i);
    const Eigen::Vector3d c = t * f.com;
    const Eigen::Matrix3d inertia = t.linear() * f.inertia * t.linear().transpose();
    Eigen::Matrix<double, 3, 7> jv = Eigen::Matrix<double, 3, 7>::Zero();
    Eigen::Matrix<double, 3, 7> jw = Eigen::Matrix<double, 3, 7>::Zero();
    jv(0, 0) = 1.0;
    jv(1, 1) = 1.0;
    jw(2, 2) = 1.0;
    jv.col(2) = Eigen::Vector3d::UnitZ().cross(c);
    for (std::size_t j = kQ1; j < kJointCount; ++j) {
      if (!(f.moved_by & (1u << j))) continue;
      const auto col = static_cast<Eigen::Index>(j);
      if (frames_[joint_child_[j]].prismatic) {
        jv.col(col) = axis[j];
      } else {
        jw.col(col) = axis[j];
        jv.col(col) = axis[j].cross(c - point[j]);
      }
    }
    m.noalias() += f.mass * jv.transpose() * jv;
    m.noalias() += jw.transpose() * inertia * jw;
  }
  return 0.5 * (m + m.transpose());
}

void RobotModel::diagonal_terms(const Frame& f, const Eigen::Isometry3d& t,
                                const std::array<Eigen::Vector3d, kJointCount>& axis,
                                const std::array<Eigen::Vector3d, kJointCount>& point,
                                std::array<double, 7>& v_out, std::array<double, 7>& w_out) const noexcept {
  const Eigen::Vector3d c = t * f.com;
  const Eigen::Matrix3d inertia = t.linear() * f.inertia * t.linear().transpose();
  Eigen::Matrix<double, 3, 7> jv = Eigen::Matrix<double, 3, 7>::Zero();
  Eigen::Matrix<double, 3, 7> jw = Eigen::Matrix<double, 3, 7>::Zero();
  jv(0, 0) = 1.0;
  jv(1, 1) = 1.0;
  jw(2, 2) = 1.0;
  jv.col(2) = Eigen::Vector3d::UnitZ().cross(c);
  for (std::size_t j = kQ1; j < kJointCount; ++j) {
    if (!(f.moved_by & (1u << j))) continue;
    const auto col = static_cast<Eigen::Index>(j);
    if (frames_[joint_child_[j]].prismatic) {
      jv.col(col) = axis[j];
    } else {
      jw.col(col) = axis[j];
      jv.col(col) = axis[j].cross(c - point[j]);
    }
  }
  // m(i, i) += sum_k (mass jv(k, i)) jv(k, i), then += sum_k (jw^T I)(i, k) jw(k, i), each
  // sum in the order k = 0, 1, 2 as the coefficient-based products of motion_space_inertia.
  for (Eigen::Index a = 0; a < 7; ++a) {
    // A column of q1..q4 that does not move the frame is zero: its terms are +-0, which add
    // nothing to a sum that starts at +0 (a finite q; the caller sums them so).
    if (a >= static_cast<Eigen::Index>(kQ1) && !(f.moved_by & (1u << a))) {
      v_out[static_cast<std::size_t>(a)] = 0.0;
      w_out[static_cast<std::size_t>(a)] = 0.0;
      continue;
    }
    double v = (f.mass * jv(0, a)) * jv(0, a);
    v = v + (f.mass * jv(1, a)) * jv(1, a);
    v = v + (f.mass * jv(2, a)) * jv(2, a);
    v_out[static_cast<std::size_t>(a)] = v;
    double w = 0.0;
    for (Eigen::Index k = 0; k < 3; ++k) {
      double tk = jw(0, a) * inertia(0, k);
      tk = tk + jw(1, a) * inertia(1, k);
      tk = tk + jw(2, a) * inertia(2, k);
      w = k == 0 ? tk * jw(k, a) : w + tk * jw(k, a);
    }
    w_out[static_cast<std::size_t>(a)] = w;
  }
}

void RobotModel::precompute_fixed_inertia() {
  fixed_inertia_.assign(frames_.size(), FixedInertia{});
  const std::array<Eigen::Vector3d, kJointCount> none{};
  for (FrameId i = 0; i < frames_.size(); ++i) {
    if (frames_[i].moved_by != 0) continue;
    FixedInertia& c = fixed_inertia_[i];
    diagonal_terms(frames_[i], frame_in_base(i, JointPositions{}), none, none, c.v, c.w);
    c.fixed = true;
  }
  // The moving frames' terms at q = 0, as motion_space_inertia_diagonal() computes them.
  zero_inertia_.assign(frames_.size(), FixedInertia{});
  if (frames_.size() > FramesInBaseMemo::kFrames) return;
  const JointPositions zero{};
  FramesInBase in_base(frames_, [&](FrameId c) { return local(frames_[c], zero); });
  std::array<Eigen::Vector3d, kJointCount> axis{};
  std::array<Eigen::Vector3d, kJointCount> point{};
  for (std::size_t j = kQ1; j < kJointCount; ++j) {
    const Eigen::Isometry3d t = in_base.get(joint_child_[j]);
    axis[j] = t.linear() * frames_[joint_child_[j]].axis;
    point[j] = t.translation();
  }
  for (FrameId i = 0; i < frames_.size(); ++i) {
    if (frames_[i].moved_by == 0) continue;
    FixedInertia& c = zero_inertia_[i];
    diagonal_terms(frames_[i], in_base.get(i), axis, point, c.v, c.w);
    c.fixed = true;
  }
}

std::array<double, 7> RobotModel::motion_space_inertia_diagonal(const JointPositions& q) const noexcept {
  // The frames in the base as motion_space_inertia() takes them.
  if (frames_.size() > FramesInBaseMemo::kFrames) {
    const Eigen::Matrix<double, 7, 7> m = motion_space_inertia(q);
    std::array<double, 7> d{};
    for (std::size_t i = 0; i < 7; ++i) d[i] = m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
    return d;
  }
  FramesInBase in_base(frames_, [&](FrameId c) { return local(frames_[c], q); });
  auto base_of = [&](FrameId id) -> Eigen::Isometry3d { return in_base.get(id); };
  std::array<Eigen::Vector3d, kJointCount> axis{};
  std::array<Eigen::Vector3d, kJointCount> point{};
  for (std::size_t j = kQ1; j < kJointCount; ++j) {
    const Eigen::Isometry3d t = base_of(joint_child_[j]);
    axis[j] = t.linear() * frames_[joint_child_[j]].axis;
    point[j] = t.translation();
  }
  std::array<double, 7> d{};
  for (FrameId i = 0; i < frames_.size(); ++i) {
    if (i < fixed_inertia_.size() && fixed_inertia_[i].fixed) {
      // A frame no joint moves: its terms do not depend on q (computed once, same arithmetic).
      for (std::size_t a = 0; a < 7; ++a) {
        d[a] += fixed_inertia_[i].v[a];
        d[a] += fixed_inertia_[i].w[a];
      }
      continue;
    }
    bool at_zero = i < zero_inertia_.size() && zero_inertia_[i].fixed;
    for (std::size_t j = 0; j < kJointCount && at_zero; ++j) {
      if (frames_[i].moved_by & (1u << j)) at_zero = bits_of(q[j]) == 0;
    }
    if (at_zero) {
      // The joints that move it at +0.0 (the wheels, which the controller passes as 0): the
      // terms of q = 0, computed once with the same inputs.
      for (std::size_t a = 0; a < 7; ++a) {
        d[a] += zero_inertia_[i].v[a];
        d[a] += zero_inertia_[i].w[a];
      }
      continue;
    }
    FixedInertia c;
    diagonal_terms(frames_[i], base_of(i), axis, point, c.v, c.w);
    for (std::size_t a = 0; a < 7; ++a) {
      d[a] += c.v[a];
      d[a] += c.w[a];
    }
  }
  for (double& v : d) v = 0.5 * (v + v);
  return d;
}

MassAndCom RobotModel::payload_mass_and_com(FrameId frame, const JointPositions& q) const noexcept {
  if (frame >= frames_.size()) {
    return {std::numeric_limits<double>::quiet_NaN(),
            Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  }
  const Eigen::Isometry3d base_to_frame = frame_in_base(frame, q).inverse(Eigen::Isometry);
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (FrameId i = 0; i < frames_.size(); ++i) {
    if (!is_ancestor_or_self(frame, i)) continue;
    const Frame& f = frames_[i];
    mass += f.mass;
    moment += f.mass * (base_to_frame * (frame_in_base(i, q) * f.com));
  }
  return {mass, mass > 0.0 ? Eigen::Vector3d(moment / mass) : Eigen::Vector3d::Zero()};
}

MassAndCom RobotModel::payload_mass_and_com(std::string_view frame,
                                            const JointPositions& q) const {
  return payload_mass_and_com(require_frame(frame), q);
}

MassAndCom RobotModel::centre_of_mass(const JointPositions& q) const noexcept {
  return payload_mass_and_com(kBaseFrame, q);
}

}  // namespace dtr
