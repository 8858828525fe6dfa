#pragma once
// The rig file (resources/rigs/*.yaml): which EEG source, robot and camera a session uses,
// the montage, the arm model and servo map, and the participant's screen.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sabci::rig {

// The kinds of device a rig names (one definition of their names: name(), parseDeviceKind()).
enum class DeviceKind : std::uint8_t { kSim, kFile, kLsl, kDynamixel, kV4l2 };
std::string_view name(DeviceKind k);                            // "sim", "file", "lsl", "dynamixel", "v4l2"
std::optional<DeviceKind> parseDeviceKind(std::string_view s);  // exactly those names

// "sim", "file:PATH", "lsl:NAME", "dynamixel:/dev/ttyUSB0@1000000", "v4l2:0".
struct DeviceSpec {
  DeviceKind kind = DeviceKind::kSim;
  std::string arg;   // what follows "kind:" (empty for sim)
  std::string text;  // as written in the file
  bool isSimulated() const { return kind == DeviceKind::kSim; }
  // The file or device node it names (file:, dynamixel:, v4l2:/dev/...), or empty.
  std::string path() const;
  static DeviceSpec sim() { return {DeviceKind::kSim, "", "sim"}; }
  static DeviceSpec of(DeviceKind k, const std::string& arg) { return {k, arg, std::string(name(k)) + ":" + arg}; }
};

// One servo of the arm: which URDF joint it drives and how its ticks relate to the joint angle:
// ticks = 512 + direction * (angle_deg + offset_deg) / (300 / 1024).
struct Servo {
  std::string joint;  // URDF joint name
  int id = 0;         // Dynamixel ID
  int direction = 1;  // +1 or -1
  double offset_deg = 0.0;
};

// HSV thresholds of one colour (OpenCV scale: H 0..179; h_lo > h_hi wraps around red).
struct HsvThreshold {
  int h_lo = 0, h_hi = 179, s_min = 0, v_min = 0;
};

// Timing sensors on the amplifier's AUX inputs (rig `sensors:`; docs/timing.md): a photodiode
// on the participant screen's patch and the sound card's output, each a montage channel.
struct Sensor {
  std::string channel;  // a montage label
  int polarity = 1;     // +1: the signal rises at an onset (light on, sound), -1: it falls
};
enum class Corner : std::uint8_t { kTopLeft, kTopRight, kBottomLeft, kBottomRight };
std::string_view name(Corner c);  // "top-left", ...
struct PhotodiodePatch {
  int size_px = 48;                    // a square
  Corner corner = Corner::kBottomLeft;
  int frames = 3;                      // white for this many frames from each stimulus onset, then black
};
// The simulated rig's lags (`sensors.simulated:`), so that what `timing` reports can be checked
// against what was set: a light at the flip + display_lag (+ N(0, display_jitter) per flash),
// the beep's sound at its output + audio_lag, and every channel of the amplifier late by
// amplifier_delay. The simulated display flips at refresh_hz.
struct SimulatedTiming {
  double display_lag_ms = 0, display_jitter_ms = 0, audio_lag_ms = 0, amplifier_delay_ms = 0;
  double refresh_hz = 60;
};
// The timing self-test's limits (`sensors.check:`; sabci-cli timing check, the console's Timing
// check): the stimulus lag's SD at most display_jitter_ms (default one frame of refresh_hz), the
// beep's at most audio_jitter_ms; `required`: a protocol run on this rig is refused without a
// passed check of it from the same day in the run's data folder.
struct TimingCheckLimits {
  std::optional<double> display_jitter_ms;  // none: one frame, 1000 / simulated.refresh_hz
  double audio_jitter_ms = 2.0;
  int flashes = 20;
  bool required = false;
};
struct Sensors {
  std::optional<Sensor> photodiode, audio;
  PhotodiodePatch patch;
  SimulatedTiming simulated;
  TimingCheckLimits check;
  bool any() const { return photodiode || audio; }
};

struct Rig {
  std::filesystem::path file;  // where it was loaded from (empty for defaults)
  std::string name;
  DeviceSpec eeg = DeviceSpec::sim();
  DeviceSpec robot = DeviceSpec::sim();
  DeviceSpec camera = DeviceSpec::sim();
  int robot_baud = 1000000;          // from "dynamixel:DEV@BAUD"
  // Other LSL streams recorded into the run's XDF with their clock offsets (`record:` list of
  // "lsl:NAME" / "lsl:type=Markers"): another device, an external marker source.
  std::vector<DeviceSpec> record;
  std::vector<std::string> montage;  // channel labels in recording order
  std::filesystem::path urdf;        // resolved path of the arm's URDF
  std::vector<Servo> servos;
  int participant_screen = 0;           // screen index for the stimulus window
  std::string sim_profile = "default";  // resources/participants/NAME.yaml
  std::uint64_t seed = 1;
  // vision: the camera's calibration (OpenCV YAML), the simulated camera's pose preset, and
  // colour thresholds overriding the defaults (cyan, orange, magenta, yellow, disk, red, green).
  std::filesystem::path camera_calibration;
  std::string sim_camera = "paper";
  // `vision.sees_robot`: the camera has the arm in view, so the participant's robot pane shows
  // the live camera image; otherwise the arm drawn from the URDF at the angles read back.
  bool camera_sees_robot = false;
  std::map<std::string, HsvThreshold> colour_thresholds;
  Sensors sensors;

  const Servo* servoForJoint(const std::string& joint) const;
};

// The paper's 19-channel cap (section 3.2), the default montage.
const std::vector<std::string>& paperMontage();

// Throws LoadError "file:line: field: problem" on any bad entry; nothing half-loaded escapes.
Rig loadRig(const std::filesystem::path& file);
Rig parseRig(const std::string& yaml_text, const std::string& name, const std::filesystem::path& base_dir);
// A spec as written; an unknown kind is nullopt.
std::optional<DeviceSpec> parseDeviceSpec(const std::string& text);

// Writes `thresholds` as the rig's `vision.thresholds` (the colour-calibration dialog), keeping
// every other line and comment of the file: the old `thresholds:` entry of `vision:` is replaced
// (or a `vision:` block added). The new text is checked by parsing it before the file is
// replaced (atomically), and the previous file is kept as FILE.bak. Throws LoadError if the
// result would not load; the file is then unchanged.
void saveColourThresholds(const std::filesystem::path& file, const std::map<std::string, HsvThreshold>& thresholds);
// The YAML text of one `vision.thresholds` value, e.g. {red: {h: [172, 7], s_min: 120, v_min: 60}}.
std::string thresholdsYaml(const std::map<std::string, HsvThreshold>& thresholds);

}  // namespace sabci::rig
