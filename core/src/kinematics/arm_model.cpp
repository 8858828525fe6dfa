#include "sabci/kinematics/arm_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <numbers>

#include "common/yaml_file.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/kinematics/table2.hpp"

namespace sabci::kinematics {

double wrapAngle(double rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (!(std::abs(rad) < 8 * kTwoPi)) rad = std::fmod(rad, kTwoPi);  // far out (or NaN): reduce first
  while (rad <= -std::numbers::pi) rad += kTwoPi;
  while (rad > std::numbers::pi) rad -= kTwoPi;
  return rad;
}

namespace {

constexpr double kMmPerM = 1000.0;

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = kMmPerM * Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

Eigen::Isometry3d jointMotion(const ChainJoint& j, double q) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (j.type == ChainJoint::Type::kRevolute) m.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  if (j.type == ChainJoint::Type::kPrismatic) m.translation() = q * kMmPerM * j.axis;
  return m;
}

}  // namespace

ArmModel ArmModel::fromUrdfFile(const std::filesystem::path& file, const std::string& tool_link) {
  return fromUrdfString(YamlFile::readText(file), file.string(), tool_link);
}

ArmModel ArmModel::fromUrdfString(const std::string& xml, const std::string& name, const std::string& tool_link) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) throw LoadError(name, 0, "robot", "not a valid URDF (urdfdom could not parse it)");
  ArmModel m;
  m.name_ = urdf->getName();
  urdf::LinkConstSharedPtr link = urdf->getLink(tool_link);
  if (!link) throw LoadError(name, 0, "link " + tool_link, "the tool-point link is missing");
  m.effector_link_ = tool_link;

  // Walk from the tool link up to the root, then reverse.
  std::vector<ChainJoint> rev;
  while (link->parent_joint) {
    const auto& uj = *link->parent_joint;
    ChainJoint j;
    j.name = uj.name;
    j.child_link = uj.child_link_name;
    j.origin = toIsometry(uj.parent_to_joint_origin_transform);
    j.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: j.type = ChainJoint::Type::kRevolute; break;
      case urdf::Joint::PRISMATIC: j.type = ChainJoint::Type::kPrismatic; break;
      case urdf::Joint::FIXED: j.type = ChainJoint::Type::kFixed; break;
      default: throw LoadError(name, 0, "joint " + uj.name, "joint type not supported (revolute, prismatic or fixed)");
    }
    if (j.type != ChainJoint::Type::kFixed) {
      if (j.axis.norm() < 1e-9) throw LoadError(name, 0, "joint " + uj.name + ".axis", "zero axis");
      j.axis.normalize();
      if (uj.type == urdf::Joint::CONTINUOUS || !uj.limits) {
        j.lower_rad = -std::numbers::pi;
        j.upper_rad = std::numbers::pi;
      } else {
        j.lower_rad = uj.limits->lower;
        j.upper_rad = uj.limits->upper;
        if (!(j.lower_rad < j.upper_rad))
          throw LoadError(name, 0, "joint " + uj.name + ".limit", "lower limit must be below upper");
      }
    }
    rev.push_back(j);
    link = urdf->getLink(uj.parent_link_name);
  }
  m.base_link_ = link->name;
  m.chain_.assign(rev.rbegin(), rev.rend());

  std::vector<int> actuated;
  for (int i = 0; i < static_cast<int>(m.chain_.size()); ++i)
    if (m.chain_[i].type == ChainJoint::Type::kRevolute) actuated.push_back(i);
    else if (m.chain_[i].type == ChainJoint::Type::kPrismatic)
      throw LoadError(name, 0, "joint " + m.chain_[i].name, "a prismatic joint on the arm chain is not supported");
  if (actuated.size() < 3 || actuated.size() > 4)
    throw LoadError(name, 0, "robot", "expected 3 revolute joints (base, shoulder, elbow) and optionally a wrist "
                                      "rotation between the base and '" + tool_link + "', found " +
                                          std::to_string(actuated.size()));
  for (int k = 0; k < 3; ++k) {
    m.solved_[k] = actuated[k];
    m.solved_names_[k] = m.chain_[actuated[k]].name;
  }
  if (actuated.size() == 4) {
    m.wrist_ = actuated[3];
    m.wrist_name_ = m.chain_[actuated[3]].name;
  }
  // The gripper: a revolute/prismatic joint that is a child of a chain link but not on the chain.
  for (const auto& [jname, uj] : urdf->joints_) {
    bool on_chain = false;
    for (const auto& cj : m.chain_) on_chain = on_chain || cj.name == jname;
    if (on_chain || uj->type == urdf::Joint::FIXED) continue;
    m.gripper_name_ = jname;
    m.gripper_lower_ = uj->limits ? uj->limits->lower : 0.0;
    m.gripper_upper_ = uj->limits ? uj->limits->upper : 0.0;
  }
  m.derive(name);
  return m;
}

std::vector<Eigen::Isometry3d> ArmModel::frames(const ArmAngles& q, double wrist) const {
  std::vector<Eigen::Isometry3d> out;
  out.reserve(chain_.size() + 1);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < static_cast<int>(chain_.size()); ++i) {
    t = t * chain_[i].origin;
    out.push_back(t);
    double qi = 0.0;
    for (int k = 0; k < 3; ++k)
      if (solved_[k] == i) qi = q[k];
    if (i == wrist_) qi = wrist;
    t = t * jointMotion(chain_[i], qi);
  }
  out.push_back(t);
  return out;
}

ArmPoints ArmModel::points(const ArmAngles& q, double wrist) const {
  // Allocation-free walk down the chain, recording the joint origins the CGA model uses.
  ArmPoints p;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < static_cast<int>(chain_.size()); ++i) {
    if (i == solved_[kJ2]) p.j1 = t.translation();  // J1: the frame J2 hangs from
    t = t * chain_[i].origin;
    if (i == solved_[kJ2]) p.j2 = t.translation();
    if (i == solved_[kJ3]) p.j3 = t.translation();
    double qi = 0.0;
    for (int k = 0; k < 3; ++k)
      if (solved_[k] == i) qi = q[k];
    if (i == wrist_) qi = wrist;
    if (chain_[i].type != ChainJoint::Type::kFixed) t = t * jointMotion(chain_[i], qi);
  }
  p.e = t.translation();
  return p;
}

bool ArmModel::withinLimits(const ArmAngles& q) const {
  for (int k = 0; k < 3; ++k) {
    const auto& j = chain_[solved_[k]];
    if (!(q[k] >= j.lower_rad - 1e-12 && q[k] <= j.upper_rad + 1e-12)) return false;
  }
  return true;
}

ArmAngles ArmModel::toUrdf(const ArmAngles& theta) const {
  ArmAngles q;
  for (int k = 0; k < 3; ++k) q[k] = cga_.sign[k] * wrapAngle(theta[k] - cga_.theta_ref[k]);
  return q;
}

ArmAngles ArmModel::toTable2(const ArmAngles& q) const {
  ArmAngles th;
  for (int k = 0; k < 3; ++k) th[k] = wrapAngle(cga_.theta_ref[k] + cga_.sign[k] * q[k]);
  return th;
}

void ArmModel::derive(const std::string& file) {
  auto fail = [&](const std::string& field, const std::string& problem) { throw LoadError(file, 0, field, problem); };
  const std::vector<Eigen::Isometry3d> f = frames({0, 0, 0});
  auto worldAxis = [&](int chain_index) { return (f[chain_index].linear() * chain_[chain_index].axis).normalized(); };

  const Eigen::Vector3d a0 = worldAxis(solved_[kJ0]);
  const Eigen::Vector3d a2 = worldAxis(solved_[kJ2]);
  const Eigen::Vector3d a3 = worldAxis(solved_[kJ3]);
  if (std::abs(std::abs(a0.z()) - 1.0) > 1e-9 || f[solved_[kJ0]].translation().head<2>().norm() > 1e-6)
    fail("joint " + solved_names_[kJ0], "the base joint must rotate about the vertical axis through the origin");
  if (std::abs(a2.z()) > 1e-9 || a2.cross(a3).norm() > 1e-9)
    fail("joint " + solved_names_[kJ2], "the shoulder and elbow axes must be horizontal and parallel");

  const ArmPoints p = points({0, 0, 0});
  const Eigen::Vector2d h2 = p.j2.head<2>();
  cga_.x1_mm = p.j1;
  cga_.la_mm = h2.norm();
  cga_.lb_mm = p.j2.z();
  cga_.l2_mm = (p.j2 - p.j1).norm();
  cga_.l3_mm = (p.j3 - p.j2).norm();
  cga_.l4_mm = (p.e - p.j3).norm();
  if (p.j1.head<2>().norm() > 1e-6) fail("joint " + solved_names_[kJ2], "J1 must lie on the base axis");
  if (cga_.la_mm < 1e-3)
    fail("joint " + solved_names_[kJ2], "J2 must sit a little ahead of the base axis (L_a > 0) for the "
                                        "paper's construction of x_h");
  if (cga_.l3_mm < 1e-3 || cga_.l4_mm < 1e-3) fail("robot", "zero-length upper arm or forearm");
  // The arm must be planar: J3 and the tool point in the vertical plane through J2.
  for (const auto& [label, x] : {std::pair{"J3", p.j3}, std::pair{"tool point", p.e}})
    if (std::abs((x - p.j2).dot(a2)) > 1e-6)
      fail("robot", std::string(label) + " is out of the arm's plane; the CGA model needs a planar arm");
  if (wrist_ >= 0) {
    const Eigen::Vector3d aw = worldAxis(wrist_);
    const Eigen::Vector3d off = p.e - f[wrist_].translation();
    if (off.cross(aw).norm() > 1e-6)
      fail("joint " + wrist_name_, "the wrist rotation axis must pass through the tool point");
  }

  // Reference Table II angles at the zero pose, with π_e through J2 (the arm's forward side).
  const Eigen::Vector3d n = armPlaneNormal(p.j2);
  cga_.theta_ref = table2Angles(p, n);
  cga_.sign = {a0.z() > 0 ? 1.0 : -1.0, a2.dot(n) > 0 ? 1.0 : -1.0, a3.dot(n) > 0 ? 1.0 : -1.0};
}

}  // namespace sabci::kinematics
