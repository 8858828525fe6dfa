#include "sabci/kinematics/table2.hpp"

#include "sabci/cga/entities.hpp"

namespace sabci::kinematics {

using namespace sabci::cga;

Eigen::Vector3d armPlaneNormal(const Eigen::Vector3d& x_mm) {
  const auto pi_e = wedge(wedge(wedge(e0, e3), point(x_mm)), eInf);  // eq. (4)
  return planeNormal(pi_e);                                          // eq. (18)
}

ArmAngles table2Angles(const ArmPoints& p, const Eigen::Vector3d& plane_normal) {
  const Eigen::Vector3d n = plane_normal.normalized();
  const Point j1 = point(p.j1), j2 = point(p.j2), j3 = point(p.j3), je = point(p.e);
  const Eigen::Vector3d d12 = lineDirection(line(j1, j2));  // eqs. (14), (17)
  const Eigen::Vector3d d23 = lineDirection(line(j2, j3));  // eqs. (15), (17)
  const Eigen::Vector3d d3e = lineDirection(line(j3, je));  // eqs. (16), (17)
  return {angle(Eigen::Vector3d::UnitY(), n, Eigen::Vector3d::UnitZ()), angle(d12, d23, n), angle(d23, d3e, n)};
}

}  // namespace sabci::kinematics
