// study::Run (issue 17): one run as one object, driven from other threads as the console and
// the CLI drive it. The intent question does not stop the session; the one emergency stop holds
// the arm and pauses; an abort leaves a consistent event log.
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
#include "sabci/study/run.hpp"

namespace fs = std::filesystem;
using namespace sabci;
using namespace std::chrono_literals;

namespace {

using test::scratch;
fs::path rigWithEeg(const fs::path& file, const std::string& eeg) { return test::simRigWithEeg(file, eeg); }

// A BDF recorded from the simulated participant (at simulated speed), to play back as a
// participant sabci does not simulate: one who must be asked.
fs::path recordedEeg(const fs::path& root) {
  study::RunConfig c;
  c.protocol_file = paths::protocolsDir() / "training.yaml";
  c.rig_file = paths::defaultRig();
  c.root = root / "recorded";
  auto run = study::Run::open(c);
  EXPECT_TRUE(run.ok());
  auto out = (*run)->start();
  EXPECT_TRUE(out.ok());
  return out->files.eeg;
}

fs::path askProtocol(const fs::path& dir, int stimuli) {
  const fs::path p = dir / "ask.yaml";
  std::ofstream(p) << "name: ask\nbci: any\nbaseline_s: 2\nstimuli:\n  total: " << stimuli
                   << "\n  classes: {IMAGINE: " << stimuli
                   << "}\npre_stimulus: {cross_s: 0.5}\nstimulus_s: 3.5\ninter_stimulus_s: [0.5, 0.5]\n"
                      "classify: true\nask_intent: true\n";
  return p;
}

// Answers each intent question `delay` later from its own thread (the experimenter typing),
// counting the EEG the run delivered while the question was open.
struct LateAnswer final : study::RunObserver {
  study::Run* run = nullptr;
  std::chrono::milliseconds delay{0};
  MiClass answer = MiClass::kRightHand;
  std::atomic<bool> open{false};
  std::atomic<std::int64_t> samples_while_open{0};
  std::vector<std::thread> answering;
  std::vector<protocol::SessionEvent> events;  // the run's thread only
  void onIntentRequested(int trial) override {
    open = true;
    answering.emplace_back([this, trial] {
      std::this_thread::sleep_for(delay);
      open = false;
      run->answerIntent(trial, answer);
    });
  }
  void onEeg(const eeg::EegChunk& c) override {
    if (open.load()) samples_while_open += static_cast<std::int64_t>(c.samples());
  }
  void onEvent(const protocol::SessionEvent& e) override { events.push_back(e); }
  ~LateAnswer() override {
    for (auto& t : answering) t.join();
  }
};

}  // namespace

TEST(Run, AnIntentAnsweredLateLeavesNoGap) {
  const fs::path dir = scratch("late");
  study::RunConfig c;
  c.protocol_file = askProtocol(dir, 1);
  c.rig_file = rigWithEeg(dir / "playback.yaml", "file:" + recordedEeg(dir).string());
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = dir / "data";
  c.speed = study::Speed::kRealTime;
  c.answers_intents = true;
  auto opened = study::Run::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  study::Run& run = **opened;
  LateAnswer late;
  late.run = &run;
  late.delay = 20s;
  run.addObserver(&late);
  auto out = run.start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_FALSE(out->aborted);
  // the scope kept moving: about 20 s of EEG arrived while the question was open
  EXPECT_GT(late.samples_while_open.load(), 19 * 1000);
  // the BDF is as long as the run's wall time (the recording ends on the next whole second)
  auto rec = eeg::loadRecording(out->files.eeg);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  const double recorded_s = static_cast<double>(rec->samples) / rec->info.sampling_rate_hz;
  EXPECT_GE(recorded_s, out->wall_s - 0.5);
  EXPECT_LE(recorded_s, out->wall_s + 1.5);
  EXPECT_GT(recorded_s, 24.0);
  // the intent event follows the decision by the 20 s the answer took
  double decision_s = -1, intent_s = -1;
  for (const auto& e : late.events) {
    if (e.type == EventType::kDecision) decision_s = e.onset_s;
    if (e.type == EventType::kIntent) {
      intent_s = e.onset_s;
      EXPECT_EQ(e.value, "RHIM");
    }
    EXPECT_NE(e.type, EventType::kEegGap);
  }
  EXPECT_NEAR(intent_s - decision_s, 20.0, 0.5);
  ASSERT_EQ(out->decisions.size(), 1u);
  EXPECT_EQ(out->decisions[0].intent, MiClass::kRightHand);
  fs::remove_all(dir);
}

TEST(Run, AnAbortWhileTheQuestionIsOpenEndsTheLog) {
  const fs::path dir = scratch("abort");
  study::RunConfig c;
  c.protocol_file = askProtocol(dir, 3);
  c.rig_file = rigWithEeg(dir / "playback.yaml", "file:" + recordedEeg(dir).string());
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = dir / "data";
  c.speed = study::Speed::kRealTime;
  c.answers_intents = true;
  auto opened = study::Run::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  study::Run& run = **opened;
  struct AbortOnQuestion final : study::RunObserver {
    study::Run* run = nullptr;
    std::thread aborter;
    void onIntentRequested(int) override {
      aborter = std::thread([this] {
        std::this_thread::sleep_for(500ms);
        run->abort();
        run->answerIntent(1, MiClass::kLeftHand);  // too late: ignored
      });
    }
    ~AbortOnQuestion() override {
      if (aborter.joinable()) aborter.join();
    }
  } aborting;
  aborting.run = &run;
  run.addObserver(&aborting);
  auto out = run.start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_TRUE(out->aborted);
  EXPECT_TRUE(out->decisions.empty());  // the question was never answered
  const auto events = analysis::readTsv(out->files.events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().at("trial_type"), "abort");
  for (const auto& e : events) {
    EXPECT_NE(e.at("trial_type"), "intent");
    EXPECT_NE(e.at("trial_type"), "action");
  }
  fs::remove_all(dir);
}

TEST(Run, TheOneEmergencyStopHoldsTheArmAndPausesUntilReleased) {
  const fs::path dir = scratch("estop");
  study::RunConfig c;
  c.protocol_file = paths::protocolsDir() / "process-cued.yaml";
  c.rig_file = paths::defaultRig();
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = dir / "data";
  c.monitor.period_s = 0.5;  // simulated time: the controls still come from another thread
  auto opened = study::Run::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  study::Run& run = **opened;
  struct Watch final : study::RunObserver {
    std::atomic<int> decisions{0}, snapshots{0}, held_snapshots{0};
    std::atomic<bool> paused{false}, stop_seen{false};
    void onDecision(const protocol::TrialDecision&) override { ++decisions; }
    void onEvent(const protocol::SessionEvent& e) override {
      if (e.type == EventType::kPause) paused = true;
    }
    void onStopChanged(bool engaged) override { stop_seen = stop_seen || engaged; }
    void onDevices(const study::DeviceSnapshot& s) override {
      ++snapshots;
      if (s.stop_engaged) ++held_snapshots;
    }
  } watch;
  run.addObserver(&watch);
  std::thread experimenter([&] {
    while (watch.decisions.load() < 3) std::this_thread::sleep_for(5ms);
    run.emergencyStop();
    EXPECT_TRUE(run.stopEngaged());
    EXPECT_FALSE(run.resume().ok());  // not while the arm is held
    while (!watch.paused.load()) {
      const study::Progress p = run.progress();  // from another thread, as the console reads it
      EXPECT_LE(p.trial, p.trials);
      std::this_thread::sleep_for(5ms);
    }
    run.releaseStop();
    EXPECT_TRUE(run.resume().ok());
  });
  auto out = run.start();
  experimenter.join();
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_FALSE(out->aborted);
  EXPECT_TRUE(watch.stop_seen.load());
  EXPECT_GT(watch.snapshots.load(), 10);
  EXPECT_GT(watch.held_snapshots.load(), 0);
  const auto events = analysis::readTsv(out->files.events);
  int pauses = 0, resumes = 0;
  for (const auto& e : events) {
    pauses += e.at("trial_type") == "pause";
    resumes += e.at("trial_type") == "resume";
  }
  EXPECT_EQ(pauses, 1);
  EXPECT_EQ(resumes, 1);
  EXPECT_EQ(out->decisions.size(), 15u);  // every stimulus after the resume
  // the stop is in the robot log, with its session time inside the run
  const auto robot = analysis::readTsv(out->files.robot);
  bool logged = false;
  for (const auto& r : robot)
    if (r.at("what") == "emergency stop") {
      logged = true;
      EXPECT_GT(std::stod(r.at("time_s")), 15.0);  // after the baseline
      EXPECT_LT(std::stod(r.at("time_s")), out->virtual_s);
    }
  EXPECT_TRUE(logged);
  fs::remove_all(dir);
}

TEST(Run, AnAbortDuringARobotTaskIsTheLastEvent) {
  const fs::path dir = scratch("abort_move");
  study::RunConfig c;
  c.protocol_file = paths::protocolsDir() / "goal-cued.yaml";
  c.rig_file = paths::defaultRig();
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = dir / "data";
  auto opened = study::Run::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  study::Run& run = **opened;
  // The experimenter aborts as the arm starts a pick-and-place: the abort runs while the task
  // is under way (the arm's wait runs the clock).
  struct AbortAtATask final : study::RunObserver {
    study::Run* run = nullptr;
    int trial = 0;
    void onDecision(const protocol::TrialDecision& d) override {
      if (trial == 0 && (d.decision == MiClass::kLeftHand || d.decision == MiClass::kRightHand)) {
        trial = d.trial;
        run->abort();
      }
    }
  } aborting;
  aborting.run = &run;
  run.addObserver(&aborting);
  auto out = run.start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_GT(aborting.trial, 0);
  EXPECT_TRUE(out->aborted);
  const auto events = analysis::readTsv(out->files.events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().at("trial_type"), "abort");
  for (const auto& a : out->actions) EXPECT_LT(a.trial, aborting.trial);  // the interrupted task is not reported
  fs::remove_all(dir);
}
