// The failure policy (docs/failure-policy.md) with fault-injecting simulators: a servo that goes
// silent holds the arm and pauses the session with what to do; an EEG stream that stops pauses
// it with the gap recorded, and the session goes on by itself when the data returns.
#include <gtest/gtest.h>

#include "support/sim_rig.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "sabci/analysis/performance.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/lsl/outlet.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/study/run.hpp"

namespace fs = std::filesystem;
using namespace sabci;
using namespace std::chrono_literals;

namespace {

using test::scratch;

std::vector<std::string> column(const std::vector<std::map<std::string, std::string>>& rows, const char* key) {
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(r.at(key));
  return out;
}

}  // namespace

TEST(FailurePolicy, ASilentServoHoldsTheArmAndPausesTheSessionWithWhatToDo) {
  const fs::path dir = scratch("servo");
  study::RunConfig c;
  c.protocol_file = paths::protocolsDir() / "process-cued.yaml";
  c.rig_file = paths::defaultRig();
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = dir / "data";
  auto opened = study::Run::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  study::Run& run = **opened;
  auto* bus = dynamic_cast<robot::SimulatedServoBus*>(&run.devicesForTesting().bus());
  ASSERT_NE(bus, nullptr);
  struct Inject final : study::RunObserver {
    study::Run* run = nullptr;
    robot::SimulatedServoBus* bus = nullptr;
    bool faulted = false;
    void onDecision(const protocol::TrialDecision& d) override {
      if (d.trial == 2) bus->servos().setFault(3, robot::ServoFault::kSilent);  // the elbow's cable comes off
    }
    void onEvent(const protocol::SessionEvent& e) override {
      if (e.type == EventType::kDeviceFault) faulted = true;
      if (e.type == EventType::kPause && faulted) run->abort();  // the experimenter ends the run
    }
  } inject;
  inject.run = &run;
  inject.bus = bus;
  run.addObserver(&inject);
  auto out = run.start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_TRUE(out->aborted);
  EXPECT_GE(run.faults(), 1);
  const auto events = analysis::readTsv(out->files.events);
  const auto types = column(events, "trial_type");
  const auto fault = std::find(types.begin(), types.end(), "device_fault");
  ASSERT_NE(fault, types.end());
  const std::string what = events[static_cast<std::size_t>(fault - types.begin())].at("value");
  EXPECT_NE(what.find("robot: "), std::string::npos) << what;
  EXPECT_NE(what.find("servo 3"), std::string::npos) << what;
  EXPECT_NE(what.find("check the servo cables and power, then resume"), std::string::npos) << what;
  // the session paused after the fault, and nothing but the abort followed the pause
  const auto pause = std::find(fault, types.end(), "pause");
  ASSERT_NE(pause, types.end());
  EXPECT_EQ(types.back(), "abort");
  for (auto it = pause + 1; it != types.end(); ++it) EXPECT_TRUE(*it == "abort") << *it;
  // the arm failed safe: the hold is in the robot log; no move after it
  const auto robot = column(analysis::readTsv(out->files.robot), "what");
  const auto hold = std::find(robot.begin(), robot.end(), "hold (fault)");
  ASSERT_NE(hold, robot.end());
  for (auto it = hold + 1; it != robot.end(); ++it) EXPECT_NE(*it, "move");
  fs::remove_all(dir);
}

TEST(FailurePolicy, AnEegStreamThatStopsPausesAndTheSessionGoesOnWhenItReturns) {
  const fs::path dir = scratch("eeg");
  std::ofstream(dir / "lsl_api.cfg") << "[ports]\nMulticastPort = 27271\nBasePort = 27272\nPortRange = 16\n"
                                        "[multicast]\nResolveScope = machine\n";
  ::setenv("LSLAPICFG", (dir / "lsl_api.cfg").c_str(), 1);
  lsl::StreamInfo info;
  info.name = "sabci-stalling-eeg";
  info.type = "EEG";
  info.channel_count = 19;
  info.nominal_srate = 1000;
  info.source_id = "sabci-test-stall";
  for (int k = 0; k < 19; ++k) info.channel_labels.push_back("ch" + std::to_string(k + 1));
  auto outlet = lsl::Outlet::open(info, lsl::loadConfig());
  ASSERT_TRUE(outlet.ok()) << outlet.error().message;
  // An amplifier app: blocks of 20 samples every 20 ms; from 5 s to 8 s after the first
  // sample it sends nothing (the cable is pulled), then goes on.
  std::atomic<bool> stop{false};
  std::thread amplifier([&] {
    std::vector<double> v(19, 1.0);
    const double t0 = lsl::lslClock();
    std::int64_t sent = 0;
    while (!stop.load()) {
      const double now = lsl::lslClock() - t0;
      const std::int64_t due = static_cast<std::int64_t>(now * 1000);
      for (; sent < due; ++sent) {
        const double t = static_cast<double>(sent) / 1000.0;
        if (t >= 5.0 && t < 8.0) continue;
        (*outlet)->push(v, t0 + t);
      }
      std::this_thread::sleep_for(20ms);
    }
  });
  std::ifstream in(paths::defaultRig());
  std::stringstream text;
  text << in.rdbuf();
  std::string rig = text.str();
  rig.replace(rig.find("eeg: sim"), 8, "eeg: lsl:sabci-stalling-eeg");
  std::ofstream(dir / "rig.yaml") << rig;
  std::ofstream(dir / "short.yaml") << "name: short\nbci: any\nbaseline_s: 2\nstimuli:\n  total: 6\n"
                                       "  classes: {LHIM: 3, RHIM: 3}\npre_stimulus: {cross_s: 0.5}\n"
                                       "stimulus_s: 1\ninter_stimulus_s: [0.5, 0.5]\nclassify: false\n";
  study::RunConfig c;
  c.protocol_file = dir / "short.yaml";
  c.rig_file = dir / "rig.yaml";
  c.root = dir / "data";
  c.speed = study::Speed::kRealTime;
  auto opened = study::Run::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  auto out = (*opened)->start();
  stop = true;
  amplifier.join();
  ::unsetenv("LSLAPICFG");
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_FALSE(out->aborted);
  const auto events = analysis::readTsv(out->files.events);
  const auto types = column(events, "trial_type");
  auto at = [&](const char* type) { return std::find(types.begin(), types.end(), type); };
  ASSERT_NE(at("device_fault"), types.end());
  EXPECT_NE(events[static_cast<std::size_t>(at("device_fault") - types.begin())].at("value").find("eeg: no samples"),
            std::string::npos);
  ASSERT_NE(at("eeg_gap"), types.end());
  ASSERT_NE(at("device_recovered"), types.end());
  EXPECT_LT(at("device_fault"), at("eeg_gap"));
  EXPECT_LT(at("eeg_gap"), at("device_recovered"));
  // the gap is recorded as what it is: its length, the samples after it at their time
  const double gap = std::stod(events[static_cast<std::size_t>(at("eeg_gap") - types.begin())].at("duration"));
  EXPECT_NEAR(gap, 3.0, 0.1);
  EXPECT_EQ(std::count(types.begin(), types.end(), "pause"), std::count(types.begin(), types.end(), "resume"));
  EXPECT_EQ(std::count(types.begin(), types.end(), "stimulus"), 6);
  auto rec = eeg::loadRecording(out->files.eeg);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  EXPECT_NEAR(static_cast<double>(rec->samples) / 1000.0, out->virtual_s, 1.0);
  fs::remove_all(dir);
}
