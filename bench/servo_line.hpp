#pragma once
// The arm on one of the two lines the robot benchmarks compare: the in-process simulated bus, or
// a serial line (a pty with simulated AX-18A servos behind it: the same bytes as a USB2Dynamixel),
// on the wall clock, connected with torque on. `servos` is the chain behind either line (to tap
// what the servos took, or to inject a fault).
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/pty_server.hpp"
#include "sabci/robot/serial_port.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"

namespace sabci::bench {

enum class Line { kSimulated, kPty };

struct ServoLine {
  time::SystemClock clock;
  rig::Rig rig = rig::loadRig(paths::defaultRig());
  kinematics::ArmModel model = kinematics::ArmModel::fromUrdfFile(paths::resourcesDir() / "robot" / "ax18a_arm.urdf");
  std::unique_ptr<robot::SimulatedServoBus> sim;
  std::unique_ptr<robot::SimulatedServoChain> chain;
  std::unique_ptr<robot::PtyServoServer> server;
  std::thread serving;
  std::unique_ptr<robot::DynamixelBus> pty;
  std::unique_ptr<robot::Arm> arm;
  robot::SimulatedServoChain* servos = nullptr;

  // `sim_timing`: the simulated bus's reply timing (its own default: 2 ms a reply)
  ServoLine(Line line, robot::ArmSettings settings,
            robot::BusTiming sim_timing = {std::chrono::microseconds(2000), 2}) {
    std::vector<std::uint8_t> ids;
    for (const auto& s : rig.servos) ids.push_back(static_cast<std::uint8_t>(s.id));
    robot::ServoBus* bus = nullptr;
    if (line == Line::kSimulated) {
      sim = std::make_unique<robot::SimulatedServoBus>(clock, ids, 512, sim_timing);
      bus = sim.get();
      servos = &sim->servos();
    } else {
      chain = std::make_unique<robot::SimulatedServoChain>(clock, ids);
      server = robot::PtyServoServer::open(*chain).value();
      serving = std::thread([this] { server->serve(); });
      pty = std::make_unique<robot::DynamixelBus>(robot::SerialPort::open(server->path(), 1000000).value());
      bus = pty.get();
      servos = chain.get();
    }
    arm = std::make_unique<robot::Arm>(*bus, model, rig, clock, settings);
    if (!arm->connect()) throw std::runtime_error("the arm does not answer");
    (void)arm->setTorque(true);
  }
  ~ServoLine() {
    servos->onInstruction({});
    arm.reset();
    if (server) {
      server->stop();
      serving.join();
    }
  }
  ServoLine(const ServoLine&) = delete;
  ServoLine& operator=(const ServoLine&) = delete;
};

}  // namespace sabci::bench
