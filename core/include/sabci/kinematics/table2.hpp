#pragma once
// The paper's Table II: joint angles θ0, θ2, θ3 from the joint positions, with CGA lines
// (eqs. 13-16), their directions (eq. 17), the normal of π_e (eq. 18) and the Atan2 angle
// (eqs. 11-12).
#include "sabci/kinematics/arm_model.hpp"

namespace sabci::kinematics {

// The vertical plane π_e = e0 ∧ e3 ∧ x ∧ e∞ (eq. 4) through the z axis and x, as its normal.
Eigen::Vector3d armPlaneNormal(const Eigen::Vector3d& x_mm);

// θ0: from α0 = e2 to β0 = normal of π_e, counter-clockwise about +z.
// θ2: from α2 = (L12·e0)·e∞ to β2 = (L23·e0)·e∞; θ3: from (L23·e0)·e∞ to (L3e·e0)·e∞;
// both counter-clockwise about N̂ = n I3, n = armPlaneNormal(x_e) the normal of π_e. Radians.
ArmAngles table2Angles(const ArmPoints& p, const Eigen::Vector3d& plane_normal);

}  // namespace sabci::kinematics
