#pragma once
// The reachable part of a horizontal square (the table, by default), sampled on a grid
// through the CGA IK: what an experimenter needs to know before placing items.
#include <string>
#include <vector>

#include "sabci/kinematics/cga_ik.hpp"

namespace sabci::kinematics {

struct WorkspaceGrid {
  double x_min_mm, x_max_mm, y_min_mm, y_max_mm, z_mm, step_mm;
  int nx = 0, ny = 0;
  std::vector<unsigned char> reachable;  // row-major, y rows from y_min
  double fraction() const;
  bool at(int ix, int iy) const { return reachable[static_cast<std::size_t>(iy) * nx + ix] != 0; }
};

// Defaults: the paper's 400 x 400 mm square (robot frame x in [-200, 200], y in [0, 400]) at
// the table surface z = -49 mm.
WorkspaceGrid sampleWorkspace(const CgaIk& ik, double z_mm = -49.0, double step_mm = 5.0, double x_min_mm = -200,
                              double x_max_mm = 200, double y_min_mm = 0, double y_max_mm = 400);

// A standalone SVG figure of the grid (top view, robot at the bottom centre).
std::string workspaceSvg(const WorkspaceGrid& grid, const std::string& title);

}  // namespace sabci::kinematics
