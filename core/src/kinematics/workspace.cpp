#include "sabci/kinematics/workspace.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace sabci::kinematics {

double WorkspaceGrid::fraction() const {
  std::size_t n = 0;
  for (unsigned char r : reachable) n += r;
  return reachable.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(reachable.size());
}

WorkspaceGrid sampleWorkspace(const CgaIk& ik, double z_mm, double step_mm, double x_min_mm, double x_max_mm,
                              double y_min_mm, double y_max_mm) {
  WorkspaceGrid g{x_min_mm, x_max_mm, y_min_mm, y_max_mm, z_mm, step_mm};
  g.nx = static_cast<int>(std::floor((x_max_mm - x_min_mm) / step_mm + 1e-9)) + 1;
  g.ny = static_cast<int>(std::floor((y_max_mm - y_min_mm) / step_mm + 1e-9)) + 1;
  g.reachable.resize(static_cast<std::size_t>(g.nx) * g.ny);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      g.reachable[static_cast<std::size_t>(iy) * g.nx + ix] =
          ik.solveAny(Eigen::Vector3d(x_min_mm + ix * step_mm, y_min_mm + iy * step_mm, z_mm)).ok();
  return g;
}

std::string workspaceSvg(const WorkspaceGrid& g, const std::string& title) {
  // 1 mm = 1 px, margins for labels; SVG y grows downwards, robot frame y upwards.
  const double m = 40, w = g.x_max_mm - g.x_min_mm, h = g.y_max_mm - g.y_min_mm;
  auto sx = [&](double x) { return m + (x - g.x_min_mm); };
  auto sy = [&](double y) { return m + (g.y_max_mm - y); };
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w + 2 * m << "' height='" << h + 2 * m + 30
     << "' font-family='sans-serif' font-size='11'>\n"
     << "<rect width='100%' height='100%' fill='white'/>\n"
     << "<text x='" << m << "' y='20' font-size='13' font-weight='bold'>" << title << "</text>\n";
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const double x = g.x_min_mm + ix * g.step_mm, y = g.y_min_mm + iy * g.step_mm;
      os << "<rect x='" << sx(x) - g.step_mm / 2 << "' y='" << sy(y) - g.step_mm / 2 << "' width='" << g.step_mm
         << "' height='" << g.step_mm << "' fill='" << (g.at(ix, iy) ? "#8fd19e" : "#f4b6b6") << "'/>\n";
    }
  os << "<rect x='" << sx(g.x_min_mm) << "' y='" << sy(g.y_max_mm) << "' width='" << w << "' height='" << h
     << "' fill='none' stroke='black'/>\n";
  os << "<circle cx='" << sx(0) << "' cy='" << sy(0) << "' r='6' fill='#333'/>\n"
     << "<text x='" << sx(0) + 10 << "' y='" << sy(0) - 6 << "'>robot base (J0)</text>\n";
  os << "<circle cx='" << sx(0) << "' cy='" << sy(300) << "' r='4' fill='none' stroke='#1565c0' stroke-width='2'/>\n"
     << "<text x='" << sx(0) + 8 << "' y='" << sy(300) + 4 << "'>paper target [0, 300, -49]</text>\n";
  for (double x = g.x_min_mm; x <= g.x_max_mm + 1e-9; x += 100)
    os << "<text x='" << sx(x) - 10 << "' y='" << sy(g.y_min_mm) + 16 << "'>" << x << "</text>\n";
  for (double y = g.y_min_mm; y <= g.y_max_mm + 1e-9; y += 100)
    os << "<text x='4' y='" << sy(y) + 4 << "'>" << y << "</text>\n";
  char foot[200];
  std::snprintf(foot, sizeof foot, "z = %.1f mm, grid %.0f mm: %.1f %% reachable (green) by the CGA IK within joint limits",
                g.z_mm, g.step_mm, 100.0 * g.fraction());
  os << "<text x='" << m << "' y='" << h + 2 * m + 16 << "'>" << foot << "</text>\n</svg>\n";
  return os.str();
}

}  // namespace sabci::kinematics
