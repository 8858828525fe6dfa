// sabci-cli ik / fk (CLI.md, "Robot and kinematics").
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "arm_setup.hpp"
#include "cli.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/kinematics/servo_ticks.hpp"
#include "sabci/kinematics/workspace.hpp"
#include <fstream>

namespace sabci::cli {
namespace {

using nlohmann::json;
using namespace sabci::kinematics;
constexpr double kDeg = 180.0 / std::numbers::pi;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pointsJson(const ArmPoints& p) {
  return json{{"J1", vec(p.j1)}, {"J2", vec(p.j2)}, {"J3", vec(p.j3)}, {"E", vec(p.e)}};
}

json urdfJoints(const ArmModel& m, const ArmAngles& q) {
  json j = json::object();
  for (int k = 0; k < 3; ++k) j[m.jointName(static_cast<JointIndex>(k))] = q[k];
  if (!m.wristJoint().empty()) j[m.wristJoint()] = 0.0;
  return j;
}

json ticksJson(const ArmSetup& s, const ArmAngles& q) {
  json t = json::object();
  for (const auto& servo : s.rig.servos) {
    double angle = 0.0;
    bool arm_joint = servo.joint == s.model.wristJoint();
    for (int k = 0; k < 3; ++k)
      if (servo.joint == s.model.jointName(static_cast<JointIndex>(k))) {
        angle = q[k];
        arm_joint = true;
      }
    if (!arm_joint) continue;
    const auto ticks = angleToTicks(angle, servo);
    t[std::to_string(servo.id)] = ticks ? json(*ticks) : json(nullptr);
  }
  return t;
}

Elbow elbowOption(const Args& a) {
  const std::string e = a.get("elbow", "up");
  if (e == "up") return Elbow::kUp;
  if (e == "down") return Elbow::kDown;
  throw UsageError("--elbow: expected up or down, got '" + e + "'");
}

json ikJson(const ArmSetup& s, const Eigen::Vector3d& target, const Result<IkSolution>& r) {
  json j{{"target_mm", vec(target)}, {"reachable", r.ok()}, {"effector_link", s.model.effectorLink()}};
  if (!r.ok()) {
    j["reason"] = r.error().message;
    return j;
  }
  const IkSolution& sol = r.value();
  j["joints_deg"] = json{{"J0", sol.theta[0] * kDeg}, {"J2", sol.theta[1] * kDeg}, {"J3", sol.theta[2] * kDeg}};
  j["points_mm"] = pointsJson(sol.points);
  j["urdf_joints_rad"] = urdfJoints(s.model, sol.urdf_q);
  j["ticks"] = ticksJson(s, sol.urdf_q);
  j["elbow"] = sol.elbow == Elbow::kUp ? "up" : "down";
  j["base"] = sol.base == Base::kFacing ? "facing" : "turned-away";  // turned away: θ0 + π, over the top
  return j;
}

void printIkText(const Args& a, const Eigen::Vector3d& target, const Result<IkSolution>& r) {
  if (!r.ok()) {
    fail(a, kRefused, "unreachable: " + r.error().message);
    return;
  }
  const auto& s = r.value();
  std::printf("target   [%.3f, %.3f, %.3f] mm\n", target.x(), target.y(), target.z());
  std::printf("joints   J0 %.4f°  J2 %.4f°  J3 %.4f°  (Table II angles)\n", s.theta[0] * kDeg, s.theta[1] * kDeg,
              s.theta[2] * kDeg);
  std::printf("urdf     %.6f %.6f %.6f rad\n", s.urdf_q[0], s.urdf_q[1], s.urdf_q[2]);
  for (const auto& [label, p] : {std::pair{"J1", s.points.j1}, std::pair{"J2", s.points.j2},
                                 std::pair{"J3", s.points.j3}, std::pair{"E ", s.points.e}})
    std::printf("%s       [%.3f, %.3f, %.3f] mm\n", label, p.x(), p.y(), p.z());
}

int runIk(const Args& a) {
  const ArmSetup setup = loadArmSetup(a);
  const CgaIk ik(setup.model);
  const Elbow elbow = elbowOption(a);
  auto solveOne = [&](const Eigen::Vector3d& t) {
    return a.has("elbow") ? ik.solve(t, elbow) : ik.solveAny(t);
  };
  if (a.has("batch")) {
    if (!a.positional().empty()) throw UsageError("--batch reads targets from standard input, not arguments");
    std::string line;
    int n = 0, status = kOk;
    while (std::getline(std::cin, line)) {
      ++n;
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
      std::istringstream ls(line);
      double x, y, z;
      std::string extra;
      if (!(ls >> x >> y >> z) || (ls >> extra)) {
        status = fail(a, kUsage, "stdin:" + std::to_string(n) + ": target: expected three numbers \"X Y Z\"");
        continue;
      }
      const Eigen::Vector3d t(x, y, z);
      const auto r = solveOne(t);
      if (!r.ok() && status == kOk) status = kRefused;
      if (a.json()) std::cout << ikJson(setup, t, r).dump() << "\n";
      else printIkText(a, t, r);
    }
    return status;
  }
  if (a.positional().size() != 3) throw UsageError("expected X Y Z (mm), or --batch");
  const Eigen::Vector3d t(parseNumber(a.positional()[0], "X"), parseNumber(a.positional()[1], "Y"),
                          parseNumber(a.positional()[2], "Z"));
  const auto r = solveOne(t);
  if (a.json()) std::cout << ikJson(setup, t, r).dump(2) << "\n";
  else printIkText(a, t, r);
  if (!r.ok() && a.json()) fail(a, kRefused, "unreachable: " + r.error().message);
  return r.ok() ? kOk : kRefused;
}

int runFk(const Args& a) {
  const ArmSetup setup = loadArmSetup(a);
  const ArmAngles theta{parseNumber(a.positional()[0], "J0") / kDeg, parseNumber(a.positional()[1], "J2") / kDeg,
                        parseNumber(a.positional()[2], "J3") / kDeg};
  const ArmAngles q = setup.model.toUrdf(theta);
  const ArmPoints p = setup.model.points(q);
  const bool ok = setup.model.withinLimits(q);
  if (a.json()) {
    json j{{"effector_mm", vec(p.e)},       {"points_mm", pointsJson(p)},
           {"urdf_joints_rad", urdfJoints(setup.model, q)}, {"effector_link", setup.model.effectorLink()},
           {"within_limits", ok}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("effector [%.3f, %.3f, %.3f] mm%s\n", p.e.x(), p.e.y(), p.e.z(), ok ? "" : "  (outside joint limits)");
  }
  return kOk;
}

int runWorkspace(const Args& a) {
  const ArmSetup setup = loadArmSetup(a);
  const CgaIk ik(setup.model);
  const double step = a.number("step", 5.0);
  if (!(step > 0)) throw UsageError("--step must be positive");
  const WorkspaceGrid g = sampleWorkspace(ik, a.number("z", -49.0), step);
  if (const auto svg = a.get("svg")) {
    std::ofstream out(*svg);
    out << workspaceSvg(g, "Reachable part of the table square (" + setup.model.name() + ")");
    if (!out) return fail(a, kRuntime, "cannot write " + *svg);
  }
  if (a.json()) {
    std::cout << json{{"z_mm", g.z_mm}, {"step_mm", g.step_mm}, {"nx", g.nx}, {"ny", g.ny},
                      {"reachable_fraction", g.fraction()}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("%.1f %% of the %gx%g mm square at z = %g mm is reachable (%dx%d grid)\n", 100 * g.fraction(),
                g.x_max_mm - g.x_min_mm, g.y_max_mm - g.y_min_mm, g.z_mm, g.nx, g.ny);
  }
  return kOk;
}

}  // namespace

Command kinematicsWorkspace() {
  Command c;
  c.name = "workspace";
  c.summary = "which part of the 400 x 400 mm table square the arm reaches (IK on a grid)";
  c.usage = "[--z MM] [--step MM] [--svg OUT.svg] [--json]";
  c.options = {{"z", "MM", "height of the square (default -49, the table)", Check::kNumber},
               {"step", "MM", "grid step (default 5)", Check::kNumber},
               {"svg", "OUT.svg", "write a top-view figure"},
               {"urdf", "F", "arm model (default: the rig's URDF)", Check::kInput},
               {"rig", "R.yaml", "rig file (default: resources/rigs/sim.yaml)", Check::kInput},
               {"json", "", "JSON output"}};
  c.run = runWorkspace;
  return c;
}

Command kinematicsIk() {
  Command c;
  c.name = "ik";
  c.summary = "inverse kinematics (CGA, paper section 2.2) of a target in the robot frame";
  c.usage = "X Y Z [--urdf F] [--json] | --batch [--json] < lines of \"X Y Z\"";
  c.options = {{"urdf", "F", "arm model (default: the rig's URDF)", Check::kInput},
               {"rig", "R.yaml", "rig file for the servo map (default: resources/rigs/sim.yaml)", Check::kInput},
               {"elbow", "up|down", "force one elbow configuration (default: up, else down)"},
               {"batch", "", "read one target per line from standard input"},
               {"json", "", "JSON output (one object per line with --batch)"}};
  c.minPositional = 0;
  c.maxPositional = 3;
  c.run = runIk;
  return c;
}

Command kinematicsFk() {
  Command c;
  c.name = "fk";
  c.summary = "forward kinematics from the paper's Table II angles (degrees)";
  c.usage = "J0 J2 J3 [--urdf F] [--json]";
  c.options = {{"urdf", "F", "arm model (default: the rig's URDF)", Check::kInput},
               {"rig", "R.yaml", "rig file (default: resources/rigs/sim.yaml)", Check::kInput},
               {"json", "", "JSON output"}};
  c.minPositional = 3;
  c.maxPositional = 3;
  c.run = runFk;
  return c;
}

}  // namespace sabci::cli
