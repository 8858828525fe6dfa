#pragma once
// The devices a rig names, opened for a session: the EEG source (simulated participant, file
// playback, an LSL stream), the servo bus and arm (simulated AX-18A servos or a Dynamixel bus
// on a serial port), and the camera (simulated over the simulated world, V4L2, or files).
// Everything above this (engine, controllers, recorder) sees only the ports.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "sabci/eeg/eeg_source.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/servo_bus.hpp"
#include "sabci/sim/sim_world.hpp"
#include "sabci/vision/camera.hpp"
#include "sabci/vision/locator.hpp"

namespace sabci::station {

struct StationOptions {
  std::uint64_t seed = 1;
  std::string sim_profile;           // empty: the rig's
  int session = 1;                   // the simulated participant's profile of that session
  bool need_robot = true;            // training runs do not touch the arm or the camera
  bool need_eeg = true;              // the arm's geometry check reads no EEG
  bool need_camera = true;           // (with the robot) nor a camera
  // The Dynamixel bus's reply timeout per attempt (0: the bus's default, 20 ms).
  std::chrono::microseconds reply_timeout{0};
  bool as_fast_as_possible = false;  // file playback pacing (VirtualClock runs)
};

class Station {
 public:
  // Throws LoadError for bad files the rig names (profile, URDF, calibration).
  static Result<std::unique_ptr<Station>> open(const rig::Rig& rig, time::Clock& clock, const StationOptions& o);

  bool hasEeg() const { return eeg_ != nullptr; }
  eeg::EegSource& eeg() { return *eeg_; }
  eeg::SimulatedParticipant* simulatedParticipant() { return participant_; }
  bool hasRobot() const { return arm_ != nullptr; }
  robot::Arm& arm() { return *arm_; }
  robot::ServoBus& bus() { return *bus_; }
  bool hasCamera() const { return camera_ != nullptr; }
  vision::Camera& camera() { return *camera_; }
  sim::SimWorld* world() { return world_.get(); }
  const kinematics::ArmModel& model() const { return *model_; }
  const vision::VisionSettings& visionSettings() const { return vision_; }
  const rig::Rig& rig() const { return rig_; }
  std::string eegDescription() const { return eeg_description_; }
  // Every device a session with these options opens is simulated (so a VirtualClock, or a
  // faster SystemClock, may drive the run): asked before anything is opened.
  static bool fullySimulated(const rig::Rig& rig, bool need_robot);
  // Before anything is opened: why a device the rig names cannot be there (its file or device
  // node does not exist), or nullopt.
  static std::optional<std::string> missing(const rig::DeviceSpec& d);

 private:
  Station() = default;
  rig::Rig rig_;
  std::unique_ptr<eeg::EegSource> eeg_;
  eeg::SimulatedParticipant* participant_ = nullptr;
  std::string eeg_description_;
  std::unique_ptr<kinematics::ArmModel> model_;
  std::unique_ptr<robot::ServoBus> bus_;
  std::unique_ptr<robot::Arm> arm_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<vision::Camera> camera_;
  vision::VisionSettings vision_;
};

}  // namespace sabci::station
