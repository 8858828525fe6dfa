#pragma once
// Inverse kinematics of the arm with conformal geometric algebra, exactly as in the paper's
// section 2.2 (after Kleppe & Egeland 2016):
//   planes π_e (eq. 4) and π_b (eq. 5);
//   J2: s0 (origin, L_a) ∩ π_e = c0 (eq. 8), c0 ∩ π_b = Pp0 (eq. 9) -> x_h (eq. 10);
//       s1 (J1, L_2) ∩ s_h (x_h, L_b) = c2 (eq. 7), c2 ∩ π_e = Pp2 (eq. 9) -> J2 (eq. 10);
//   J3: s2 (J2, L_3) ∩ s_e (x_e, L_4) = c3 (eq. 7), c3 ∩ π_e = Pp3 (eq. 9) -> J3 (eq. 10);
//   θ0, θ2, θ3 from Table II (eqs. 11-18).
// The choice between the two points of each point pair is explicit (see solve()). A solve
// does not allocate on success; a refused target comes back as an Error with the reason.
#include <Eigen/Core>

#include "sabci/common/result.hpp"
#include "sabci/kinematics/arm_model.hpp"

namespace sabci::kinematics {

enum class Elbow { kUp, kDown };
// The paper's construction faces the target: x_h on the target's side of the base axis. The
// turned-away branch is the same construction with the base turned by π (θ0 + π): x_h on the
// other side, the arm plane's orientation reversed, the shoulder reaching over the top.
enum class Base { kFacing, kTurnedAway };

struct IkSolution {
  Eigen::Vector3d target_mm;
  ArmAngles theta{};   // Table II angles θ0, θ2, θ3, radians
  ArmAngles urdf_q{};  // the same as URDF joint values of J0, J2, J3, radians
  ArmPoints points;    // J1, J2, J3, E (mm)
  Elbow elbow = Elbow::kUp;
  Base base = Base::kFacing;
};

class CgaIk {
 public:
  explicit CgaIk(const ArmModel& model) : model_(&model) {}

  // Point-pair choices: x_h is the point of Pp0 on the target's side of the base axis; J2 is the
  // point of Pp2 with the greater z (the top of s_h, straight above x_h); J3 is, for Elbow::kUp,
  // the point of Pp3 on the upper side of the line J2 -> x_e (rotated +90° in the arm plane
  // from J2 -> x_e), for kDown the other one.
  // Refused (ErrorCode::kUnreachable / kRefused): non-finite target, target on the z axis
  // (π_e undefined), out of reach (Pp3 imaginary), or a joint outside its limits.
  Result<IkSolution> solve(const Eigen::Vector3d& target_mm, Elbow elbow = Elbow::kUp, Base base = Base::kFacing) const;
  // Facing elbow up if it is within limits, else facing elbow down; only if neither exists, the
  // turned-away branch (elbow up, then down). The refusal is the facing one's.
  Result<IkSolution> solveAny(const Eigen::Vector3d& target_mm) const;

  const ArmModel& model() const { return *model_; }

 private:
  Result<IkSolution> solveImpl(const Eigen::Vector3d& target_mm, Elbow elbow, Base base, bool other_elbow_allowed) const;
  const ArmModel* model_;
};

}  // namespace sabci::kinematics
