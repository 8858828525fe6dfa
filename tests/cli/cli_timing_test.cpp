// Issue 32, "done when": on the simulated rig with display lag 20 +- 2 ms, audio lag 30 ms and
// amplifier delay 50 ms (resources/rigs/sim-timing.yaml), `timing` reports the stimulus's lag in
// the EEG's time base as 70 ms and the beep's as 80 ms, within 1 ms (mean) and 0.5 ms (SD), with
// no missed or extra onsets over a whole training run; set to other values, it follows them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cmath>
#include <regex>

#include <atomic>
#include <mutex>
#include <random>
#include <thread>

#include "cli_test_util.hpp"
#include "sabci/lsl/config.hpp"
#include "sabci/lsl/inlet.hpp"
#include "sabci/lsl/outlet.hpp"
#include "sabci/rig/rig.hpp"

using nlohmann::json;
namespace lsl = sabci::lsl;

namespace {
const std::string kRig = std::string(SABCI_SOURCE_DIR) + "/resources/rigs/sim-timing.yaml";

std::string eegOf(const CliRun& r) { return json::parse(r.out)["files"]["eeg"]; }

void expectLag(const json& e, double mean, double sd, int n, const std::string& what) {
  SCOPED_TRACE(what + ": " + e.dump());
  EXPECT_EQ(e["missed"], 0);
  EXPECT_EQ(e["extra"], 0);
  EXPECT_EQ(e["lag_ms"]["n"], n);
  EXPECT_NEAR(e["lag_ms"]["mean"].get<double>(), mean, 1.0);
  EXPECT_NEAR(e["lag_ms"]["sd"].get<double>(), sd, 0.5);
}
}  // namespace

TEST(CliTiming, TheSimulatedRigsLagsAreMeasuredAsSet) {
  const std::string dir = "/tmp/sabci_cli_timing_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const std::string aux = dir + "_files";  // beside the dataset: the validator reads all of dir
  std::filesystem::remove_all(aux);
  std::filesystem::create_directories(aux);
  const CliRun training = runCli("run --protocol training --participant T1 --session 1 --rig " + kRig + " --seed 4 --out " + dir + " --json");
  ASSERT_EQ(training.status, 0) << training.err;
  const CliRun t = runCli("timing " + eegOf(training) + " --json --png " + aux + "/timing.png");
  ASSERT_EQ(t.status, 0) << t.err;
  const json j = json::parse(t.out);
  EXPECT_EQ(j["events"]["stimulus"]["lag_from"], "displayed_onset");
  expectLag(j["events"]["stimulus"], 70.0, 2.0, 30, "training: display 20 + amplifier 50");
  // from the software onset the frame's wait is added: up to a frame (16.7 ms) more
  const double from_onset = j["events"]["stimulus"]["onset_lag_ms"]["mean"];
  EXPECT_GT(from_onset, 70.5);
  EXPECT_LT(from_onset, 70 + 16.7);
  EXPECT_FALSE(j["events"].contains("beep")) << "a training run has no beep";
  EXPECT_TRUE(std::filesystem::exists(aux + "/timing.png"));
  // the run timed itself: its measurement as a derivative, and the EEG JSON's notes
  const json tr = json::parse(training.out);
  ASSERT_TRUE(tr["files"]["timing"].is_string()) << training.out;
  const json derivative = json::parse(slurp(tr["files"]["timing"].get<std::string>()));
  EXPECT_EQ(derivative["events"]["stimulus"]["lag_ms"], j["events"]["stimulus"]["lag_ms"]);
  const std::string sidecar = std::regex_replace(eegOf(training), std::regex("_eeg\\.bdf$"), "_events.json");
  const std::string notes = json::parse(slurp(sidecar))["onset"]["Description"];
  EXPECT_NE(notes.find("Measured by sabci-cli timing: stimulus 7"), std::string::npos) << notes;
  EXPECT_NE(notes.find("from displayed_onset to photodiode AUX1 in the EEG's time base."), std::string::npos) << notes;
  EXPECT_TRUE(json::parse(slurp(sidecar)).contains("displayed_onset")) << "every other field kept";
  std::filesystem::remove(tr["files"]["timing"].get<std::string>());
  ASSERT_EQ(runCli("timing " + eegOf(training) + " --write").status, 0);
  EXPECT_TRUE(std::filesystem::exists(tr["files"]["timing"].get<std::string>())) << "--write writes it again";
  const std::string again = json::parse(slurp(sidecar))["onset"]["Description"];
  EXPECT_EQ(again, notes) << "the notes replaced, not appended";
  // the sensors are no EEG: not in a model, MISC in channels.tsv
  const std::string channels = slurp(std::regex_replace(eegOf(training), std::regex("_eeg\\.bdf$"), "_channels.tsv"));
  EXPECT_NE(channels.find("AUX1\tMISC"), std::string::npos) << channels;
  ASSERT_EQ(runCli("train " + eegOf(training) + " --pipeline csp --repeats 1 --quiet --out " + aux + "/m.json").status, 0);
  const json model = json::parse(slurp(aux + "/m.json"));
  for (const auto& c : model["channels"]) EXPECT_EQ(c.get<std::string>().rfind("AUX", 0), std::string::npos) << c;
  // a goal-selection run beeps: the sound 30 + 50 ms after it was sent
  const CliRun goal = runCli("run --protocol goal-cued --participant T1 --session 1 --rig " + kRig + " --seed 4 --model " + aux +
                             "/m.json --out " + dir + " --json");
  ASSERT_EQ(goal.status, 0) << goal.err;
  const json g = json::parse(runCli("timing " + eegOf(goal) + " --json").out);
  expectLag(g["events"]["beep"], 80.0, 0.0, 15, "goal-cued: audio 30 + amplifier 50");
  expectLag(g["events"]["stimulus"], 70.0, 2.0, 15, "goal-cued stimulus");

  // other lags: the report follows them
  std::string rig = slurp(kRig);
  rig = std::regex_replace(rig, std::regex("display_lag_ms: 20"), "display_lag_ms: 35");
  rig = std::regex_replace(rig, std::regex("display_jitter_ms: 2"), "display_jitter_ms: 4");
  rig = std::regex_replace(rig, std::regex("amplifier_delay_ms: 50"), "amplifier_delay_ms: 12");
  rig = std::regex_replace(rig, std::regex("urdf: robot/"), "urdf: " + std::string(SABCI_SOURCE_DIR) + "/resources/robot/");
  rig = std::regex_replace(rig, std::regex("calibration: vision/"), "calibration: " + std::string(SABCI_SOURCE_DIR) + "/resources/vision/");
  std::ofstream(aux + "/other.yaml") << rig;
  const CliRun other = runCli("run --protocol training --participant T1 --session 2 --rig " + aux + "/other.yaml --seed 4 --out " + dir + " --json");
  ASSERT_EQ(other.status, 0) << other.err;
  const json o = json::parse(runCli("timing " + eegOf(other) + " --json").out);
  expectLag(o["events"]["stimulus"], 47.0, 4.0, 30, "display 35 + amplifier 12");
  // the dataset, timing derivative and AUX channels included, passes the BIDS validator
  const std::string validator = SABCI_BIDS_VALIDATOR;
  ASSERT_TRUE(std::filesystem::exists(validator)) << "scripts/setup-deps installs bids-validator";
  const CliRun v = runShell("cd /tmp && " + validator + " " + dir + " --json");
  json vj;
  ASSERT_NO_THROW(vj = json::parse(v.out)) << v.out.substr(0, 2000) << v.err;
  std::string issues;
  for (const auto& e : vj["issues"]["errors"]) issues += e["key"].get<std::string>() + " ";
  EXPECT_EQ(vj["issues"]["errors"].size(), 0u) << issues;
  for (const auto& w : vj["issues"]["warnings"]) std::printf("bids-validator warning: %s\n", w["key"].get<std::string>().c_str());
  std::filesystem::remove_all(dir);
}

TEST(CliTiming, ARecordingWithoutSensorsIsRefusedWithTheReason) {
  const std::string dir = "/tmp/sabci_cli_timing_none_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const CliRun run = runCli("run --protocol training --participant T1 --session 1 --seed 4 --out " + dir + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const CliRun t = runCli("timing " + eegOf(run));
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("no sensor channel"), std::string::npos) << t.err;
  // a channel named that holds no onsets: refused, not measured as nothing
  const CliRun c3 = runCli("timing " + eegOf(run) + " --photodiode C3");
  EXPECT_EQ(c3.status, 2);
  EXPECT_NE(c3.err.find("one level, not two"), std::string::npos) << c3.err;
  EXPECT_EQ(runCli("timing " + eegOf(run) + " --photodiode C3:sideways").status, 2);
  EXPECT_NE(runCli("timing " + eegOf(run) + " --photodiode NOPE").err.find("not in the recording"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A recording from a real LSL stream: an amplifier of our own (an LSL outlet of the paper's cap
// and AUX1) whose AUX1 is a photodiode's square wave, 37 ms after each stimulus marker the run
// publishes (it listens to sabci-markers and writes the edge at the marker's timestamp + 37 ms in
// its own sample stream, as a photodiode on a screen 37 ms late would). A real-time run records
// it through `eeg: lsl:timing-amp`; `timing` finds 37 ms from the software onset (no window, so
// no displayed onset), no onset missed or extra.
TEST(CliTiming, ARealLslStreamsPhotodiodeIsMeasuredTheSameWay) {
  const std::string dir = machineLocalLsl("/tmp/sabci_lsl_timing_" + std::to_string(::getpid()), 27371, 24);
  std::string rig = slurp(kRig);
  rig = std::regex_replace(rig, std::regex("eeg: sim "), "eeg: lsl:timing-amp ");
  std::ofstream(dir + "/rig.yaml") << rig;
  std::ofstream(dir + "/flashes.yaml") << "name: flashes\nbci: any\nbaseline_s: 2\nstimuli:\n  total: 8\n"
                                          "  classes: {LHIM: 4, RHIM: 4}\npre_stimulus: {cross_s: 0.5}\n"
                                          "stimulus_s: 0.6\ninter_stimulus_s: [0.4, 0.4]\nclassify: false\n";
  const std::vector<std::string> labels = sabci::rig::loadRig(dir + "/rig.yaml").montage;
  ASSERT_EQ(labels.back(), "AUX2");
  lsl::StreamInfo info;
  info.name = "timing-amp";
  info.type = "EEG";
  info.channel_count = static_cast<int>(labels.size());
  info.nominal_srate = 1000;
  info.source_id = "timing-amp-test";
  info.channel_labels = labels;
  info.channel_units.assign(labels.size(), "microvolts");
  auto outlet = lsl::Outlet::open(info);
  ASSERT_TRUE(outlet.ok()) << outlet.error().message;
  std::atomic<bool> stop{false};
  std::mutex m;
  std::vector<double> edges;  // LSL times the light goes on
  std::thread amplifier([&] {  // 1000 Hz in 10 ms chunks on the LSL clock
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0, 10);
    const double t0 = lsl::lslClock();
    std::int64_t k = 0;
    const std::size_t aux = labels.size() - 2;
    while (!stop) {
      const double now = lsl::lslClock();
      for (; t0 + static_cast<double>(k) / 1000 <= now; ++k) {
        const double t = t0 + static_cast<double>(k) / 1000;
        std::vector<double> v(labels.size());
        for (auto& x : v) x = noise(rng);
        bool lit = false;
        {
          std::lock_guard lock(m);
          for (double e : edges) lit = lit || (t >= e && t < e + 0.05);
        }
        v[aux] = (lit ? 2000.0 : 0.0) + 0.5 * noise(rng);
        (*outlet)->push(v, t);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  std::thread photodiode([&] {  // the run's stimulus markers -> edges 37 ms later
    std::unique_ptr<lsl::Inlet> inlet;
    for (int i = 0; i < 100 && !stop && !inlet; ++i) {
      const auto found = lsl::resolve("name='sabci-markers'", 0.2);
      if (!found.empty())
        if (auto in = lsl::Inlet::open(found[0]); in.ok()) inlet = std::move(*in);
    }
    if (!inlet) return;
    std::vector<lsl::Sample> got;
    while (!stop) {
      inlet->wait(0.05);
      got.clear();
      inlet->pull(got);
      for (const auto& s : got)
        if (!s.strings.empty() && s.strings[0].rfind("stimulus", 0) == 0) {
          std::lock_guard lock(m);
          edges.push_back(s.timestamp + inlet->lastTimeCorrection() + 0.037);
        }
    }
  });
  const CliRun run = runCli("run --protocol " + dir + "/flashes.yaml --rig " + dir + "/rig.yaml --participant 01 --speed 1 "
                            "--lsl-markers --out " + dir + "/data --json");
  stop = true;
  amplifier.join();
  photodiode.join();
  ASSERT_EQ(run.status, 0) << run.err;
  const CliRun t = runCli("timing " + eegOf(run) + " --json");
  ASSERT_EQ(t.status, 0) << t.err;
  const json st = json::parse(t.out)["events"]["stimulus"];
  std::printf("LSL photodiode: %s\n", st["lag_ms"].dump().c_str());
  EXPECT_EQ(st["lag_from"], "onset");
  expectLag(st, 37.0, 0.0, 8, "an LSL amplifier's photodiode 37 ms after each marker");
  std::filesystem::remove_all(dir);
  ::unsetenv("LSLAPICFG");
}

// The timing self-test: pass on the rig's own lags, fail (exit 3) over the limits, and a rig that
// requires a passed check today refuses a run without one.
TEST(CliTiming, TheSelfTestPassesFailsAndARigCanRequireIt) {
  const std::string dir = "/tmp/sabci_cli_timing_check_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const CliRun ok = runCli("timing check --rig " + kRig + " --flashes 12 --out " + dir + "/a --json");
  ASSERT_EQ(ok.status, 0) << ok.err << ok.out;
  const json j = json::parse(ok.out);
  EXPECT_EQ(j["passed"], true);
  EXPECT_NEAR(j["limits"]["display_jitter_ms"].get<double>(), 1000.0 / 60, 1e-9) << "one frame";
  // 12 flashes of SD 2 ms: the mean within 3 standard errors (3 x 2 / sqrt 12 = 1.7 ms), the SD
  // within 3 of its own (3 x 2 / sqrt 22 = 1.3 ms); the beep has no jitter
  const json& flash = j["events"]["stimulus"];
  EXPECT_EQ(flash["lag_ms"]["n"], 12);
  EXPECT_EQ(flash["missed"], 0);
  EXPECT_EQ(flash["extra"], 0);
  EXPECT_NEAR(flash["lag_ms"]["mean"].get<double>(), 70.0, 3 * 2 / std::sqrt(12.0));
  EXPECT_NEAR(flash["lag_ms"]["sd"].get<double>(), 2.0, 3 * 2 / std::sqrt(22.0));
  expectLag(j["events"]["beep"], 80.0, 0.0, 12, "the check's beeps");
  EXPECT_TRUE(std::filesystem::exists(j["verdict_file"].get<std::string>()));
  EXPECT_NE(j["verdict_file"].get<std::string>().find("/a/derivatives/sabci-timing/checks/"), std::string::npos);

  const auto rigWith = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string rig = std::regex_replace(slurp(kRig), std::regex(from), to);
    rig = std::regex_replace(rig, std::regex("display_lag_ms: 20 "), "display_lag_ms: 80 ");  // jitter without a floor at 0
    rig = std::regex_replace(rig, std::regex("urdf: robot/"), "urdf: " + std::string(SABCI_SOURCE_DIR) + "/resources/robot/");
    rig = std::regex_replace(rig, std::regex("calibration: vision/"), "calibration: " + std::string(SABCI_SOURCE_DIR) + "/resources/vision/");
    std::ofstream(dir + "/" + name) << rig;
    return dir + "/" + name;
  };
  // a display that jitters 30 ms: over one frame
  const std::string jittery = rigWith("jittery.yaml", "display_jitter_ms: 2 ", "display_jitter_ms: 30 ");
  const CliRun bad = runCli("timing check --rig " + jittery + " --flashes 12 --out " + dir + "/b");
  EXPECT_EQ(bad.status, 3) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("FAIL"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("stimulus jitter"), std::string::npos) << bad.out;

  // a rig that requires a check today: refused without one, runs after one passed
  const std::string strict = rigWith("strict.yaml", "  simulated:", "  check: {required: true}\n  simulated:");
  const CliRun refused = runCli("run --protocol training --rig " + strict + " --participant 01 --session 1 --out " + dir + "/c");
  EXPECT_EQ(refused.status, 3) << refused.err;
  EXPECT_NE(refused.err.find("requires a passed timing check from today"), std::string::npos) << refused.err;
  EXPECT_EQ(runCli("timing check --rig " + strict + " --flashes 8 --out " + dir + "/c").status, 0);
  const CliRun allowed = runCli("run --protocol training --rig " + strict + " --participant 01 --session 1 --out " + dir + "/c");
  EXPECT_EQ(allowed.status, 0) << allowed.err;
  // a failed check does not count: the jittery rig, required
  const std::string strict_bad = rigWith("strict-bad.yaml", "display_jitter_ms: 2 ", "display_jitter_ms: 30 ");
  {
    std::string text = slurp(strict_bad);
    text = std::regex_replace(text, std::regex("  simulated:"), "  check: {required: true}\n  simulated:");
    text = std::regex_replace(text, std::regex("name: Simulated rig with timing sensors"), "name: Jittery rig");
    std::ofstream(strict_bad) << text;
  }
  EXPECT_EQ(runCli("timing check --rig " + strict_bad + " --flashes 8 --out " + dir + "/d").status, 3);
  EXPECT_EQ(runCli("run --protocol training --rig " + strict_bad + " --participant 01 --session 1 --out " + dir + "/d").status, 3);

  // nothing to measure, or no window to flash: refused with the reason
  const CliRun none = runCli("timing check --rig " + std::string(SABCI_SOURCE_DIR) + "/resources/rigs/sim.yaml --out " + dir + "/e");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("names no photodiode or audio channel"), std::string::npos) << none.err;
  const std::string real = rigWith("real.yaml", "eeg: sim ", "eeg: lsl:nowhere ");
  const CliRun window = runCli("timing check --rig " + real + " --out " + dir + "/f");
  EXPECT_EQ(window.status, 2);
  EXPECT_NE(window.err.find("run the check from the console"), std::string::npos) << window.err;
  EXPECT_EQ(runCli("timing check --rig " + kRig + " --flashes 7 --out " + dir + "/g").status, 2) << "an even number";
  std::filesystem::remove_all(dir);
}
