#include <gtest/gtest.h>

#include "sabci/common/load_error.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;

TEST(Rig, TheDefaultSimulatedRigLoads) {
  const rig::Rig r = rig::loadRig(paths::defaultRig());
  EXPECT_EQ(rig::name(r.eeg.kind), "sim");
  EXPECT_EQ(rig::name(r.robot.kind), "sim");
  EXPECT_EQ(rig::name(r.camera.kind), "sim");
  EXPECT_EQ(r.montage, rig::paperMontage());
  EXPECT_EQ(r.montage.size(), 19u);
  EXPECT_TRUE(std::filesystem::exists(r.urdf));
  ASSERT_NE(r.servoForJoint("J0"), nullptr);
  EXPECT_EQ(r.servoForJoint("J0")->id, 1);
  EXPECT_EQ(r.servoForJoint("J5")->id, 5);
}

TEST(Rig, DeviceSpecsAndBaud) {
  const rig::Rig r = rig::parseRig("eeg: lsl:Mobita\nrobot: dynamixel:/dev/ttyUSB0@57600\ncamera: v4l2:0\n", "x.yaml",
                                   paths::resourcesDir() / "rigs");
  EXPECT_EQ(rig::name(r.eeg.kind), "lsl");
  EXPECT_EQ(r.eeg.arg, "Mobita");
  EXPECT_EQ(r.robot.arg, "/dev/ttyUSB0");
  EXPECT_EQ(r.robot_baud, 57600);
  EXPECT_EQ(r.camera.arg, "0");
}

namespace {
std::string errorOf(const std::string& yaml) {
  try {
    rig::parseRig(yaml, "bad.yaml", paths::resourcesDir() / "rigs");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Rig, BadEntriesNameFileLineAndField) {
  EXPECT_EQ(errorOf("name: x\nrobto: sim\n"), "bad.yaml:2: robto: unknown field (known: name, eeg, robot, camera, "
                                              "montage, urdf, servos, participant_screen, sim_profile, seed, vision, record, sensors)");
  EXPECT_EQ(errorOf("name: x\neeg: bluetooth:cap\n"),
            "bad.yaml:2: eeg: unknown device 'bluetooth:cap' (expected one of: sim, file, lsl)");
  EXPECT_EQ(errorOf("servos:\n  J0: {id: 1}\n  J2: {id: 1}\n"), "bad.yaml:3: servos.J2.id: ID 1 used twice");
  EXPECT_EQ(errorOf("servos:\n  J0: {id: 1, direction: 2}\n"), "bad.yaml:2: servos.J0.direction: must be 1 or -1");
  EXPECT_EQ(errorOf("seed: abc\n"), "bad.yaml:1: seed: expected an integer, got 'abc'");
  EXPECT_EQ(errorOf("montage: [C3, C3]\n"), "bad.yaml:1: montage[1]: channel 'C3' listed twice");
  EXPECT_EQ(errorOf("robot: [1, 2\n").rfind("bad.yaml:", 0), 0u);  // not YAML at all
  EXPECT_EQ(errorOf("urdf: nowhere.urdf\n"), "bad.yaml:1: urdf: file not found: nowhere.urdf");
  EXPECT_EQ(errorOf("record:\n  - lsl:type=Markers\n  - file:x.xdf\n"),
            "bad.yaml:3: record[1]: 'file:x.xdf' is not an LSL stream (lsl:NAME or lsl:type=TYPE)");
  EXPECT_EQ(errorOf("record: lsl:x\n"), "bad.yaml:1: record: expected a list of LSL streams, e.g. [lsl:type=Markers]");
}

TEST(Rig, RecordListsOtherLslStreamsForTheXdf) {
  const rig::Rig r = rig::parseRig("record: [lsl:type=Markers, lsl:Glove]\n", "x.yaml", paths::resourcesDir() / "rigs");
  ASSERT_EQ(r.record.size(), 2u);
  EXPECT_EQ(r.record[0].arg, "type=Markers");
  EXPECT_EQ(r.record[1].arg, "Glove");
}

TEST(Rig, SensorsNameMontageChannelsAndTheSimulatedLags) {
  const rig::Rig r = rig::loadRig(paths::resourcesDir() / "rigs" / "sim-timing.yaml");
  ASSERT_TRUE(r.sensors.photodiode && r.sensors.audio);
  EXPECT_EQ(r.sensors.photodiode->channel, "AUX1");
  EXPECT_EQ(r.sensors.audio->channel, "AUX2");
  EXPECT_EQ(r.sensors.patch.frames, 3);
  EXPECT_EQ(r.sensors.patch.corner, rig::Corner::kBottomLeft);
  EXPECT_EQ(r.sensors.simulated.display_lag_ms, 20);
  EXPECT_EQ(r.sensors.simulated.amplifier_delay_ms, 50);
  EXPECT_FALSE(rig::loadRig(paths::resourcesDir() / "rigs" / "sim.yaml").sensors.any());
  const std::string m = "montage: [C3, C4, AUX1, AUX2]\n";
  EXPECT_EQ(errorOf(m + "sensors:\n  photodiode: {channel: AUX3}\n"),
            "bad.yaml:3: sensors.photodiode.channel: 'AUX3' is not a montage channel");
  EXPECT_EQ(errorOf(m + "sensors:\n  photodiode: {channel: AUX1}\n  audio: {channel: AUX1}\n"),
            "bad.yaml:4: sensors.audio.channel: 'AUX1' is the other sensor's");
  EXPECT_EQ(errorOf(m + "sensors:\n  photodiode: {channel: AUX1, polarity: up}\n"),
            "bad.yaml:3: sensors.photodiode.polarity: positive or negative");
  EXPECT_EQ(errorOf(m + "sensors:\n  photodiode: {channel: AUX1}\n  patch: {corner: middle}\n"),
            "bad.yaml:4: sensors.patch.corner: top-left, top-right, bottom-left or bottom-right");
  EXPECT_EQ(errorOf(m + "sensors:\n  photodiode: {channel: AUX1}\n  simulated: {display_lag_ms: -3}\n"),
            "bad.yaml:4: sensors.simulated.display_lag_ms: 0..500");
  EXPECT_EQ(errorOf(m + "sensors: {}\n"), "bad.yaml:2: sensors: names neither a photodiode nor an audio channel");
}
