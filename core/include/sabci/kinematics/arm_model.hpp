#pragma once
// The arm's kinematic model, read from its URDF (urdfdom): the joint chain from the base to
// the tool-point link, forward kinematics (Eigen), joint limits, and the lengths of the
// paper's CGA model (section 2.2: J1, L_a, L_b, L_2, L_3, L_4) derived from the chain, so that
// nothing about the arm's geometry is written anywhere but in the URDF.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace sabci::kinematics {

struct ChainJoint {
  enum class Type { kFixed, kRevolute, kPrismatic };
  std::string name;
  std::string child_link;
  Type type = Type::kFixed;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link -> joint frame, mm
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();            // in the joint frame
  double lower_rad = 0.0;
  double upper_rad = 0.0;
};

// The paper's three solved joints, in order J0 (base yaw), J2 (shoulder pitch), J3 (elbow pitch).
enum JointIndex { kJ0 = 0, kJ2 = 1, kJ3 = 2 };
using ArmAngles = std::array<double, 3>;  // radians

struct ArmPoints {  // mm, robot frame
  Eigen::Vector3d j1, j2, j3, e;
};

// The CGA model's parameters (paper section 2.2) and how its Table II angles map to URDF joints.
struct CgaParameters {
  Eigen::Vector3d x1_mm;  // J1, fixed
  double la_mm = 0;       // horizontal distance J0 -> J2
  double lb_mm = 0;       // vertical distance J0 -> J2
  double l2_mm = 0;       // |J1 J2|
  double l3_mm = 0;       // |J2 J3|
  double l4_mm = 0;       // |J3 E|, straight (wrist rotation and gripper ignored, as in the paper)
  // urdf_q[k] = sign[k] * (theta[k] - theta_ref[k]), theta the Table II angle.
  ArmAngles theta_ref{};
  ArmAngles sign{1, 1, 1};
};

class ArmModel {
 public:
  // Throws LoadError naming the file and what is wrong with the model.
  static ArmModel fromUrdfFile(const std::filesystem::path& file, const std::string& tool_link = "tool_point");
  static ArmModel fromUrdfString(const std::string& xml, const std::string& name,
                                 const std::string& tool_link = "tool_point");

  const std::string& name() const { return name_; }
  const std::vector<ChainJoint>& chain() const { return chain_; }
  const std::string& effectorLink() const { return effector_link_; }
  const std::string& baseLink() const { return base_link_; }
  // URDF names of J0, J2, J3, the wrist rotation (may be empty) and the gripper (may be empty).
  const std::string& jointName(JointIndex k) const { return solved_names_[k]; }
  const std::string& wristJoint() const { return wrist_name_; }
  const std::string& gripperJoint() const { return gripper_name_; }
  const ChainJoint& solvedJoint(JointIndex k) const { return chain_[solved_[k]]; }
  double gripperLower() const { return gripper_lower_; }
  double gripperUpper() const { return gripper_upper_; }

  const CgaParameters& cga() const { return cga_; }

  // Forward kinematics over the URDF chain with J0, J2, J3 given (wrist rotation at `wrist`).
  ArmPoints points(const ArmAngles& urdf_q, double wrist = 0.0) const;
  Eigen::Vector3d effector(const ArmAngles& urdf_q, double wrist = 0.0) const { return points(urdf_q, wrist).e; }
  // Frames of every chain joint and the tool link (for drawing), mm.
  std::vector<Eigen::Isometry3d> frames(const ArmAngles& urdf_q, double wrist = 0.0) const;

  bool withinLimits(const ArmAngles& urdf_q) const;
  // Table II angle <-> URDF joint value, wrapped to (-pi, pi].
  ArmAngles toUrdf(const ArmAngles& theta) const;
  ArmAngles toTable2(const ArmAngles& urdf_q) const;

 private:
  void derive(const std::string& file);  // fills cga_ and checks the geometry fits the paper's model

  std::string name_;
  std::string base_link_;
  std::string effector_link_;
  std::vector<ChainJoint> chain_;
  std::array<int, 3> solved_{-1, -1, -1};  // chain indices of J0, J2, J3
  int wrist_ = -1;
  std::array<std::string, 3> solved_names_;
  std::string wrist_name_;
  std::string gripper_name_;
  double gripper_lower_ = 0, gripper_upper_ = 0;
  CgaParameters cga_;
};

double wrapAngle(double rad);  // to (-pi, pi]

}  // namespace sabci::kinematics
