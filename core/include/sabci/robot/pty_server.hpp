#pragma once
// Simulated servos behind a pseudo-terminal: a program that opens the pty's slave path with
// SerialPort/DynamixelBus talks Protocol 1.0 bytes to them exactly as to a real USB2Dynamixel.
#include <atomic>
#include <memory>
#include <string>

#include "sabci/common/result.hpp"
#include "sabci/robot/simulated_servos.hpp"

namespace sabci::robot {

class PtyServoServer {
 public:
  static Result<std::unique_ptr<PtyServoServer>> open(SimulatedServoChain& chain);
  ~PtyServoServer();
  const std::string& path() const { return path_; }
  void serve();  // answers until stop(); call on its own thread or as the main loop
  void stop();   // thread-safe, async-signal-safe

 private:
  PtyServoServer(SimulatedServoChain& chain, int master, int slave, int wake_read, int wake_write, std::string path);
  SimulatedServoChain& chain_;
  int master_, slave_, wake_read_, wake_write_;
  std::string path_;
  std::atomic<bool> stopping_{false};
};

}  // namespace sabci::robot
