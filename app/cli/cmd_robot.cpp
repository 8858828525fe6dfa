// sabci-cli robot scan | move | home | pick-place | check-geometry | sim-bus (CLI.md, "Robot and kinematics").
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "arm_setup.hpp"
#include "cli.hpp"
#include "sabci/common/format.hpp"
#include "interrupt_watcher.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/ax18a.hpp"
#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/geometry_check.hpp"
#include "sabci/robot/pick_place.hpp"
#include "sabci/robot/pty_server.hpp"
#include "sabci/robot/serial_port.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/study/geometry_check.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;
using namespace sabci::robot;
constexpr double kDeg = 180.0 / std::numbers::pi;

std::vector<std::uint8_t> servoIds(const rig::Rig& r) {
  std::vector<std::uint8_t> ids;
  for (const auto& s : r.servos) ids.push_back(static_cast<std::uint8_t>(s.id));
  return ids;
}

// --port DEV (a serial device), --port sim (in-process simulated servos), else the rig's robot.
std::unique_ptr<ServoBus> openBus(const Args& a, const rig::Rig& r, time::Clock& clock) {
  std::string port = a.get("port", r.robot.kind == rig::DeviceKind::kDynamixel ? r.robot.arg : "sim");
  const int baud = static_cast<int>(a.number("baud", r.robot_baud));
  if (port == "sim") return std::make_unique<SimulatedServoBus>(clock, servoIds(r));
  auto serial = SerialPort::open(port, baud);
  if (!serial) throw std::runtime_error(serial.error().message);
  BusTiming timing;
  timing.reply_timeout = std::chrono::microseconds(static_cast<long>(a.number("timeout", 20) * 1000));
  if (timing.reply_timeout.count() <= 0) throw UsageError("--timeout must be positive");
  return std::make_unique<DynamixelBus>(std::move(serial.value()), timing);
}

const std::vector<Option> kBusOptions = {
    {"port", "DEV", "serial device of the servo bus, or 'sim' (default: the rig's robot)"},
    {"baud", "B", "baud rate (default 1000000)", Check::kCount},
    {"timeout", "MS", "reply timeout per attempt (default 20 ms; 2 retries)", Check::kNumber},
    {"rig", "R.yaml", "rig file: servo IDs and directions (default: resources/rigs/sim.yaml)", Check::kInput},
    {"urdf", "F", "arm model (default: the rig's URDF)", Check::kInput},
    {"json", "", "JSON output"}};

int report(const Args& a, const Status& s, json j) {
  j["ok"] = s.ok();
  if (!s.ok()) j["error"] = s.error().message;
  if (a.json()) std::cout << j.dump(2) << "\n";
  if (!s.ok()) {
    return fail(a, s.error());
  }
  if (!a.json()) std::cout << "ok\n";
  return kOk;
}

int runScan(const Args& a) {
  const ArmSetup setup = loadArmSetup(a);
  time::SystemClock clock;
  auto bus = openBus(a, setup.rig, clock);
  json found = json::array();
  const int max_id = static_cast<int>(a.number("max-id", 20));
  for (int id = 0; id <= std::min(max_id, 253); ++id) {
    const auto pong = bus->ping(static_cast<std::uint8_t>(id));
    if (!pong) {
      // a servo whose replies all fail their checksum is there, answering corruptly: listed so
      if (pong.error().code == ErrorCode::kProtocol)
        found.push_back({{"id", id}, {"model", nullptr}, {"position", nullptr}, {"error", pong.error().message}});
      continue;
    }
    const auto model = bus->read(static_cast<std::uint8_t>(id), ax18a::kModelNumberAddr, 2);
    const auto pos = bus->read(static_cast<std::uint8_t>(id), ax18a::kPresentPosition, 2);
    json s{{"id", id},
           {"model", model ? json(protocol1::word(model->params)) : json(nullptr)},
           {"position", pos ? json(protocol1::word(pos->params)) : json(nullptr)}};
    if (pong->error) s["error"] = protocol1::describeErrors(pong->error);
    found.push_back(s);
  }
  if (a.json()) {
    std::cout << found.dump(2) << "\n";
  } else {
    for (const auto& s : found)
      std::printf("id %3d  model %s  position %s%s\n", s["id"].get<int>(), s["model"].dump().c_str(),
                  s["position"].dump().c_str(), s.contains("error") ? ("  " + s["error"].get<std::string>()).c_str() : "");
    std::printf("%zu servo(s) on %s\n", found.size(), bus->describe().c_str());
  }
  return found.empty() ? kRuntime : kOk;
}

struct Session {
  ArmSetup setup;
  time::SystemClock clock;
  std::unique_ptr<ServoBus> bus;
  std::unique_ptr<Arm> arm;
  explicit Session(const Args& a) : setup(loadArmSetup(a)) {
    bus = openBus(a, setup.rig, clock);
    arm = std::make_unique<Arm>(*bus, setup.model, setup.rig, clock);
  }
};

// Ctrl-C during a move: the handler may only touch an atomic (no bus I/O, no locks), so it
// engages the stop; once the wait returns, the arm is held where it is.
std::atomic<Arm*> g_arm{nullptr};
extern "C" void stopArm(int) {
  if (Arm* arm = g_arm.load()) arm->requestStop();
}

Status stoppable(Arm& arm, const std::function<Status()>& motion) {
  g_arm.store(&arm);
  std::signal(SIGINT, stopArm);
  Status st = motion();
  std::signal(SIGINT, SIG_DFL);
  g_arm.store(nullptr);
  if (arm.stopEngaged()) arm.emergencyStop();
  return st;
}

// --speed DEG_S: the AX-18A's range (0 < speed <= 582 °/s, 97 rpm with no load); absent: the arm's default.
double speedOption(const Args& a) {
  if (!a.has("speed")) return 0.0;
  const double v = a.number("speed", 0.0);
  if (!(v > 0 && v <= robot::ax18a::kMaxSpeedDps))
    throw UsageError("--speed " + decimal(v) + ": the AX-18A's joint speed is 0 < DEG_S <= " +
                     decimal(robot::ax18a::kMaxSpeedDps) + " (97 rpm with no load)");
  return v;
}

int runMove(const Args& a) {
  const double speed = speedOption(a);  // checked before any device is opened
  if (a.positional().size() != 3) throw UsageError("expected X Y Z (mm)");
  const Eigen::Vector3d t(parseNumber(a.positional()[0], "X"), parseNumber(a.positional()[1], "Y"),
                          parseNumber(a.positional()[2], "Z"));
  Session s(a);
  const kinematics::CgaIk ik(s.setup.model);
  const auto sol = ik.solveAny(t);
  json j{{"target_mm", json::array({t.x(), t.y(), t.z()})}};
  if (!sol) return report(a, sol.error(), j);  // refused before the bus is touched
  j["joints_deg"] = json{{"J0", sol->theta[0] * kDeg}, {"J2", sol->theta[1] * kDeg}, {"J3", sol->theta[2] * kDeg}};
  Status st = s.arm->connect();
  if (st) st = s.arm->setTorque(true);
  if (st) st = s.arm->moveJoints(sol->urdf_q, 0.0, speed);
  if (st && !a.has("no-wait")) st = stoppable(*s.arm, [&] { return robot::waitUntilReached(*s.arm); });
  return report(a, st, j);
}

int runHome(const Args& a) {
  const double speed = speedOption(a);  // checked before any device is opened
  Session s(a);
  Status st = s.arm->connect();
  if (st) st = s.arm->setTorque(true);
  if (st) st = s.arm->home(speed);
  if (st) st = robot::waitUntilReached(*s.arm);
  return report(a, st, json{{"target_mm", json::array({0.0, 155.5, 284.3})}});
}

int runPickPlace(const Args& a) {
  const double speed = speedOption(a);  // checked before any device is opened
  const auto from = parseList(a.get("from", ""), "--from", 2), to = parseList(a.get("to", ""), "--to", 2);
  Session s(a);
  const kinematics::CgaIk ik(s.setup.model);
  const auto plan = planPickPlace(ik, *s.arm, Arm::homeMm(), {from[0], from[1]}, {to[0], to[1]});
  json j{{"from_mm", from}, {"to_mm", to}};
  if (!plan) return report(a, plan.error(), j);  // checked whole before the first command
  j["waypoints"] = plan->moves();
  Status st = s.arm->connect();
  if (st) st = s.arm->setTorque(true);
  if (st) st = s.arm->home();
  if (st) st = robot::waitUntilReached(*s.arm);
  if (st) st = stoppable(*s.arm, [&] { return executePlan(*s.arm, *plan, speed); });
  return report(a, st, j);
}

// The rig with the bus the options name: --port DEV (a serial device) or --port sim, --baud.
rig::Rig rigWithPort(const Args& a, rig::Rig r) {
  if (const auto port = a.get("port")) {
    if (*port == "sim")
      r.robot = rig::DeviceSpec::sim();
    else
      r.robot = rig::DeviceSpec::of(rig::DeviceKind::kDynamixel, *port);
  }
  r.robot_baud = static_cast<int>(a.number("baud", r.robot_baud));
  return r;
}

int runCheckGeometry(const Args& a) {
  const double speed = speedOption(a);  // checked before any device is opened
  study::GeometryCheckConfig c;
  c.rig = rigWithPort(a, loadArmSetup(a).rig);
  c.reply_timeout = std::chrono::microseconds(static_cast<long>(a.number("timeout", 20) * 1000));
  if (c.reply_timeout.count() <= 0) throw UsageError("--timeout must be positive");
  c.speed_dps = speed;
  c.clearance_mm = a.number("clearance", 20.0);
  // On a terminal the arm waits at each pose until Enter, so that the tool point can be measured
  // there; --no-wait (or --json, or no terminal) visits them all, then prints the table.
  c.step = !a.has("no-wait") && !a.json() && ::isatty(STDIN_FILENO) && ::isatty(STDOUT_FILENO);
  json j{{"urdf", c.rig.urdf.string()}};
  auto job = study::GeometryCheck::open(c);
  if (!job) return report(a, job.error(), j);  // a pose it cannot reach: refused before the bus is touched
  struct AtEachPose final : study::GeometryObserver {
    study::GeometryCheck* job = nullptr;
    void onPose(const GeometryReading& g, std::size_t i, std::size_t n) override {
      std::printf("%zu/%zu %-18s target %.1f, %.1f, %.1f mm; predicted (measure here) %.1f, %.1f, %.1f mm; tracking "
                  "%.1f mm\n",
                  i + 1, n, g.pose.name.c_str(), g.pose.target_mm.x(), g.pose.target_mm.y(), g.pose.target_mm.z(),
                  g.predicted_mm.x(), g.predicted_mm.y(), g.predicted_mm.z(), g.tracking_mm);
      std::printf("    measure the tool point, then Enter for the next pose (Ctrl-C holds the arm)... ");
      std::fflush(stdout);
      std::string line;
      std::getline(std::cin, line);
      job->next();
    }
  } at_each;
  at_each.job = job->get();
  if (c.step) (*job)->addObserver(&at_each);
  Result<std::vector<GeometryReading>> r = std::vector<GeometryReading>{};
  {
    InterruptWatcher watcher(**job, "robot check-geometry");
    r = (*job)->start();
  }
  if (!r) return report(a, r.error(), j);
  auto deg = [](const kinematics::ArmAngles& q) { return json{{"J0", q[0] * kDeg}, {"J2", q[1] * kDeg}, {"J3", q[2] * kDeg}}; };
  auto mm = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json out = json::array();
  for (const auto& g : *r)
    out.push_back({{"name", g.pose.name},
                   {"target_mm", mm(g.pose.target_mm)},
                   {"commanded_deg", deg(g.commanded)},
                   {"read_deg", deg(g.read)},
                   {"predicted_mm", mm(g.predicted_mm)},
                   {"tracking_mm", g.tracking_mm}});
  j["poses"] = out;
  if (!a.json()) {
    std::printf("%-18s %-24s %-24s %s\n", "pose", "target mm", "predicted mm (measure)", "tracking");
    for (const auto& g : *r) {
      char t[64], p[64];
      std::snprintf(t, sizeof t, "%.1f, %.1f, %.1f", g.pose.target_mm.x(), g.pose.target_mm.y(), g.pose.target_mm.z());
      std::snprintf(p, sizeof p, "%.1f, %.1f, %.1f", g.predicted_mm.x(), g.predicted_mm.y(), g.predicted_mm.z());
      std::printf("%-18s %-24s %-24s %.1f mm\n", g.pose.name.c_str(), t, p, g.tracking_mm);
    }
    std::printf("Measure the tool point at each pose (mm, robot frame: origin at J0, z up, y ahead); a difference from\n"
                "'predicted' beyond a few mm means the URDF's lengths are not this arm's (HACKING.md, Measuring the arm).\n");
  }
  return report(a, Status{}, j);
}

PtyServoServer* g_server = nullptr;
extern "C" void stopServer(int) {
  if (g_server) g_server->stop();
}

int runSimBus(const Args& a) {
  if (!a.has("pty")) throw UsageError("only --pty is supported: serve the simulated servos on a pseudo-terminal");
  const ArmSetup setup = loadArmSetup(a);
  time::SystemClock clock;
  SimulatedServoChain chain(clock, servoIds(setup.rig));
  if (const auto f = a.get("fault")) {  // ID:KIND, e.g. 3:silent
    const auto colon = f->find(':');
    if (colon == std::string::npos) throw UsageError("--fault: expected ID:KIND");
    const int id = static_cast<int>(parseNumber(f->substr(0, colon), "--fault ID"));
    const std::string kind = f->substr(colon + 1);
    const ServoFault fault = kind == "silent"     ? ServoFault::kSilent
                             : kind == "checksum" ? ServoFault::kCorruptChecksum
                             : kind == "overload" ? ServoFault::kOverload
                             : kind == "overheat" ? ServoFault::kOverheat
                                                  : throw UsageError("--fault: KIND is silent, checksum, overload or overheat");
    chain.setFault(static_cast<std::uint8_t>(id), fault);
  }
  auto server = PtyServoServer::open(chain);
  if (!server) {
    return fail(a, server.error());
  }
  std::cout << server.value()->path() << std::endl;  // first line: the pty path
  std::cerr << "serving " << chain.ids().size() << " simulated AX-18A servos on " << server.value()->path()
            << " (Ctrl-C to stop)\n";
  g_server = server.value().get();
  std::signal(SIGINT, stopServer);
  std::signal(SIGTERM, stopServer);
  server.value()->serve();
  g_server = nullptr;
  return kOk;
}

Command leaf(std::string name, std::string summary, std::string usage, std::vector<Option> extra,
             std::function<int(const Args&)> run, int min_pos = 0, int max_pos = 0) {
  Command c;
  c.name = std::move(name);
  c.summary = std::move(summary);
  c.usage = std::move(usage);
  c.options = std::move(extra);
  c.options.insert(c.options.end(), kBusOptions.begin(), kBusOptions.end());
  c.run = std::move(run);
  c.minPositional = min_pos;
  c.maxPositional = max_pos;
  return c;
}

}  // namespace

Command robotCommands() {
  Command c;
  c.name = "robot";
  c.summary = "the AX-18A arm on a Dynamixel Protocol 1.0 bus (real, or simulated)";
  c.subcommands = {
      leaf("scan", "find the servos on the bus", "--port DEV [--baud 1000000] [--json]",
           {{"max-id", "N", "highest ID to ping (default 20)", Check::kOrdinal}}, runScan),
      leaf("move", "move the effector to X Y Z mm (CGA IK, then one SYNC_WRITE)",
           "X Y Z --port DEV [--speed S] [--json]",
           {{"speed", "DEG_S", "speed of the joint that moves furthest (default 60 °/s)", Check::kNumber},
            {"no-wait", "", "return once the goal is sent"}},
           runMove, 3, 3),
      leaf("home", "move to the paper's home [0, 155.5, 284.3] mm", "--port DEV",
           {{"speed", "DEG_S", "joint speed (default 60 °/s)", Check::kNumber}}, runHome),
      leaf("pick-place", "pick the disk at --from and place it at --to (checked whole first)",
           "--from X,Y --to X,Y --port DEV",
           {{"from", "X,Y", "disk position, mm"}, {"to", "X,Y", "target position, mm"},
            {"speed", "DEG_S", "joint speed (default 60 °/s)", Check::kNumber}},
           runPickPlace),
      leaf("check-geometry",
           "move to known poses (home, the paper's target, the table corners reached) and report where FK of the "
           "read-back angles puts the effector, to measure against",
           "--port PORT [--no-wait] [--json]",
           {{"speed", "DEG_S", "joint speed (default 60 °/s)", Check::kNumber},
            {"no-wait", "", "on a terminal too: visit every pose without waiting for Enter at each"},
            {"clearance", "MM", "height of the table poses above the table (default 20)", Check::kNumber}},
           runCheckGeometry),
      leaf("sim-bus", "serve simulated AX-18A servos on a pseudo-terminal (first stdout line: its path)", "--pty",
           {{"pty", "", "serve on a new pseudo-terminal"}, {"fault", "ID:KIND", "inject silent|checksum|overload|overheat"}},
           runSimBus),
  };
  return c;
}

}  // namespace sabci::cli
