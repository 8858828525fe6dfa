#include "sabci/station/station.hpp"

#include <filesystem>

#include "sabci/eeg/file_playback.hpp"
#include "sabci/eeg/lsl_source.hpp"
#include "sabci/eeg/participant_profile.hpp"
#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/serial_port.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/vision/rig_vision.hpp"

namespace sabci::station {

bool Station::fullySimulated(const rig::Rig& rig, bool need_robot) {
  return rig.eeg.isSimulated() && (!need_robot || (rig.robot.isSimulated() && rig.camera.isSimulated()));
}

std::optional<std::string> Station::missing(const rig::DeviceSpec& d) {
  const std::string path = d.path();
  std::error_code ec;
  if (path.empty() || std::filesystem::exists(path, ec)) return std::nullopt;
  return path + " not found";
}

Result<std::unique_ptr<Station>> Station::open(const rig::Rig& rig, time::Clock& clock, const StationOptions& o) {
  std::unique_ptr<Station> st(new Station());
  st->rig_ = rig;
  // EEG
  if (!o.need_eeg) {
  } else if (rig.eeg.kind == rig::DeviceKind::kSim) {
    const std::string name = o.sim_profile.empty() ? rig.sim_profile : o.sim_profile;
    // a profile's name (resources/participants/NAME.yaml) or a profile file (simulate-dataset's)
    const bool file = name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0;
    const eeg::ParticipantProfile profile = file ? eeg::loadProfile(name) : eeg::loadProfileByName(name);
    auto p = std::make_unique<eeg::SimulatedParticipant>(profile.forSession(o.session), rig.montage, 1000.0, o.seed);
    st->participant_ = p.get();
    st->eeg_description_ = "simulated participant (profile " + name + ")";
    st->eeg_ = std::move(p);
  } else if (rig.eeg.kind == rig::DeviceKind::kFile) {
    auto p = eeg::FilePlayback::open(rig.eeg.arg, o.as_fast_as_possible ? eeg::FilePlayback::Pacing::kAsFastAsPossible
                                                                        : eeg::FilePlayback::Pacing::kRealTime);
    if (!p) return p.error();
    st->eeg_description_ = "file playback of " + rig.eeg.arg;
    st->eeg_ = std::move(*p);
  } else {
    auto l = eeg::LslSource::open(rig.eeg.arg);
    if (!l) return makeError(l.error().code, "rig " + rig.name + ": eeg: " + rig.eeg.text + ": " + l.error().message);
    st->eeg_description_ = "LSL stream " + (*l)->stream().name + " from " + (*l)->stream().hostname;
    st->eeg_ = std::move(*l);
  }
  if (!o.need_robot) return st;

  // Robot
  st->model_ = std::make_unique<kinematics::ArmModel>(kinematics::ArmModel::fromUrdfFile(rig.urdf));
  if (rig.robot.kind == rig::DeviceKind::kSim) {
    std::vector<std::uint8_t> ids;
    for (const auto& s : rig.servos) ids.push_back(static_cast<std::uint8_t>(s.id));
    st->bus_ = std::make_unique<robot::SimulatedServoBus>(clock, ids);
  } else {
    auto serial = robot::SerialPort::open(rig.robot.arg, rig.robot_baud);
    if (!serial) return serial.error();
    robot::BusTiming timing;
    if (o.reply_timeout.count() > 0) timing.reply_timeout = o.reply_timeout;
    st->bus_ = std::make_unique<robot::DynamixelBus>(std::move(serial.value()), timing);
  }
  st->arm_ = std::make_unique<robot::Arm>(*st->bus_, *st->model_, st->rig_, clock);
  if (auto s = st->arm_->connect(); !s) return s.error();
  if (auto s = st->arm_->setTorque(true); !s) return s.error();
  if (!o.need_camera) return st;

  // Camera, and the simulated world only for a simulated camera to film; it follows the arm
  // only when that is simulated too (a real arm's commands are not what a real disk does).
  st->vision_ = vision::settingsFromRig(rig);
  std::function<vision::TableItems()> items;
  if (rig.camera.isSimulated()) {
    st->world_ = std::make_unique<sim::SimWorld>(*st->model_);
    if (rig.robot.isSimulated()) st->world_->watch(*st->arm_);
    sim::SimWorld* world = st->world_.get();
    items = [world] { return world->items(); };
  }
  auto cam = vision::openCamera(rig, items);
  if (!cam) return cam.error();
  st->camera_ = std::move(*cam);
  return st;
}

}  // namespace sabci::station
