// The console driving whole runs on the simulated rig (issue 10, must show 1): a goal-cued run
// started, followed and finished from the window with its results shown; the emergency stop
// halting the simulated arm in the middle of a move; bad files shown as readable errors.
#include <gtest/gtest.h>

#include "support/sim_rig.hpp"

#include <QElapsedTimer>
#include <QPushButton>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "sabci/analysis/performance.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/study/run.hpp"
#include "sabci/vision/camera.hpp"
#include "sabci/ui/camera_view.hpp"
#include "sabci/ui/decisions_view.hpp"
#include "sabci/ui/device_status_panel.hpp"
#include "sabci/ui/eeg_scope.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/results_view.hpp"
#include "sabci/ui/robot_view.hpp"
#include "sabci/ui/session_setup_form.hpp"
#include "screenshots.hpp"
#include "wait_for.hpp"

using namespace sabci;
using namespace sabci::ui;
namespace fs = std::filesystem;

namespace {

QString defaultRig() { return QString::fromStdString(paths::defaultRig().string()); }
QString simModel() { return QString::fromStdString((paths::resourcesDir() / "models/sim-default.json").string()); }

QString simRigWithEeg(const QString& file, const std::string& eeg) {
  test::simRigWithEeg(file.toStdString(), eeg);
  return file;
}

void setUp(ExperimenterWindow& w, const QString& protocol, const QString& root, double rate) {
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(defaultRig(), true));
  w.setupForm()->selectProtocol(protocol);
  w.setupForm()->setModelPath(simModel());
  w.setupForm()->setDataRoot(root);
  w.setupForm()->setRate(rate);
}

}  // namespace

TEST(ConsoleRun, WholeGoalCuedRunDrivenFromTheWindow) {
  QTemporaryDir root;
  ExperimenterWindow w;
  setUp(w, "goal-cued", root.path(), 0.0);  // simulated time
  w.show();
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  QSignalSpy analysed(w.results(), &ResultsView::analysed);
  QTest::mouseClick(w.startButton(), Qt::LeftButton);
  EXPECT_FALSE(w.startButton()->isEnabled());  // running
  // progress while it runs
  EXPECT_TRUE(waitFor([&] { return w.progressText().startsWith("trial"); }, 20000));
  ASSERT_TRUE(finished.wait(120000) || finished.count() == 1);
  EXPECT_TRUE(finished.first().first().toBool()) << w.lastError().toStdString();
  EXPECT_TRUE(w.progressText().startsWith("finished: 15 stimuli")) << w.progressText().toStdString();
  EXPECT_TRUE(w.startButton()->isEnabled());

  // every decision listed, each hit/miss agreeing with the recorded files
  ASSERT_EQ(w.decisions()->rows(), 15);
  int hits = 0;
  for (int r = 0; r < 15; ++r) hits += w.decisions()->cell(r, 5) == "hit";
  const fs::path ses = fs::path(root.path().toStdString()) / "sub-01" / "ses-1";
  const auto protocol = protocol::loadProtocol(paths::protocolsDir() / "goal-cued.yaml");
  const auto perf =
      analysis::performanceFromFiles(protocol, ses / "eeg" / "sub-01_ses-1_task-goalcued_run-1_events.tsv",
                                     ses / "beh" / "sub-01_ses-1_task-goalcued_run-1_beh.tsv");
  EXPECT_EQ(perf.stimuli, 15);
  EXPECT_EQ(hits, perf.hits);
  EXPECT_TRUE(w.results()->runText().contains(QString("%1 of 15 stimuli").arg(perf.hits)))
      << w.results()->runText().toStdString();
  // the robot acted on each decision and the views saw the devices
  int robot_rows = 0;
  for (int r = 0; r < 15; ++r) robot_rows += !w.decisions()->cell(r, 6).isEmpty();
  EXPECT_EQ(robot_rows, 15);
  EXPECT_EQ(w.robot()->servoRows(), 5);
  EXPECT_GT(w.camera()->snapshots(), 0);
  // the scope got every sample of the recording, none lost
  EXPECT_EQ(w.scope()->samplesReceived(), w.scope()->lastIndex() + 1);
  EXPECT_GE(w.scope()->samplesReceived(), 542000);
  // results: the study analysed, the performance chart drawn
  ASSERT_TRUE(analysed.wait(60000) || analysed.count() == 1);
  EXPECT_TRUE(analysed.first().first().toBool()) << w.results()->analysisText().toStdString();
  EXPECT_EQ(w.results()->performanceBars(), 1);  // session 1, cued
  EXPECT_TRUE(fs::exists(fs::path(w.results()->reportIndex().toStdString())));
  for (auto [view, name] :
       {std::pair{w.view("Decisions"), "view-decisions"}, std::pair{w.view("Results"), "view-results"}}) {
    w.tabs()->setCurrentWidget(view);
    QTest::qWait(50);
    saveScreenshot(view, name);
  }
}

TEST(ConsoleRun, EmergencyStopHaltsTheSimulatedArmMidMove) {
  QTemporaryDir root;
  ExperimenterWindow w;
  setUp(w, "goal-cued", root.path(), 5.0);  // 5 x real time on the wall clock
  w.show();
  // press the stop (Esc) in the middle of the first pick-and-place: at its 6th joint move, when
  // the arm is on its way to the disk
  bool decided = false, pressed = false, stop_sent = false;
  int moves = 0, moves_after_stop = 0;
  QObject::connect(w.runner(), &SessionRunner::decision, &w, [&] { decided = true; });
  QObject::connect(w.runner(), &SessionRunner::armCommand, &w, [&](const robot::ArmCommand& c) {
    if (c.kind == ArmCommandKind::kEmergencyStop) stop_sent = true;
    if (c.kind != ArmCommandKind::kMove) return;
    if (stop_sent) ++moves_after_stop;
    if (decided && ++moves == 6 && !pressed) {
      pressed = true;
      QTest::keyClick(&w, Qt::Key_Escape);
    }
  });
  std::vector<std::vector<robot::ServoState>> states;
  QObject::connect(w.runner(), &SessionRunner::servoStates, &w,
                   [&](const std::vector<robot::ServoState>& s, const robot::BusCounters&, bool stop) {
                     if (stop) states.push_back(s);
                   });
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
  ASSERT_TRUE(waitFor([&] { return pressed; }, 60000));
  ASSERT_TRUE(waitFor([&] { return w.runner()->stopEngaged() && stop_sent; }, 5000));
  // polled while stopped (5 polls a second, 1 s of session each): held, no longer moving
  ASSERT_TRUE(waitFor([&] { return states.size() >= 4; }, 10000));
  const auto& first = states[1];  // the first poll may predate the hold
  const auto& last = states.back();
  ASSERT_EQ(first.size(), last.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].position, last[i].position) << "servo " << first[i].id << " moved while stopped";
    EXPECT_FALSE(last[i].moving) << "servo " << last[i].id;
    EXPECT_LE(std::abs(last[i].goal - last[i].position), 4) << "servo " << last[i].id << " not held";
  }
  EXPECT_EQ(moves_after_stop, 0) << "the rest of the pick-and-place was sent after the stop";
  // stopped on the way: neither home nor at the disk
  const Eigen::Vector3d e = w.robot()->drawing()->effector();
  EXPECT_GT((e - robot::Arm::homeMm()).norm(), 20.0) << e.transpose();
  EXPECT_TRUE(w.devices()->detail("Robot").contains("EMERGENCY STOP")) << w.devices()->detail("Robot").toStdString();
  // resuming needs the stop released; then abort ends the run and keeps what was recorded
  w.togglePause();
  EXPECT_TRUE(w.lastError().contains("Release the emergency stop")) << w.lastError().toStdString();
  w.releaseStop();
  EXPECT_FALSE(w.runner()->stopEngaged());
  w.abortRun();
  ASSERT_TRUE(finished.wait(30000) || finished.count() == 1);
  const fs::path ses = fs::path(root.path().toStdString()) / "sub-01" / "ses-1";
  const auto events = analysis::readTsv(ses / "eeg" / "sub-01_ses-1_task-goalcued_run-1_events.tsv");
  bool abort_row = false, displayed = false;
  for (const auto& e : events) {
    abort_row |= e.at("trial_type") == "abort";
    if (e.at("trial_type") == "stimulus" && e.at("displayed_onset") != "n/a") {
      displayed = true;
      // the frame is shown after the software onset, within a second of the session clock
      const double lag = std::stod(e.at("displayed_onset")) - std::stod(e.at("onset"));
      EXPECT_GE(lag, 0.0);
      EXPECT_LT(lag, 1.0);
    }
  }
  EXPECT_TRUE(abort_row);
  EXPECT_TRUE(displayed) << "no stimulus onset was stamped by the participant window";
  const auto robot_log = analysis::readTsv(fs::path(root.path().toStdString()) / "sourcedata" / "sub-01" / "ses-1" /
                                           "sub-01_ses-1_task-goalcued_run-1_robot.tsv");
  bool stop_logged = false;
  for (const auto& r : robot_log)
    for (const auto& [k, v] : r) stop_logged |= v == "emergency stop";
  EXPECT_TRUE(stop_logged) << "the robot log has no stop command";
}

TEST(ConsoleErrors, BadRigIsShownAndStartIsRefused) {
  QTemporaryDir dir;
  const QString bad = dir.filePath("bad.yaml");
  std::ofstream(bad.toStdString()) << "name: broken\neeg: sim\nservos: {J0: {id: 300}}\n";
  ExperimenterWindow w;
  w.setQuiet(true);
  EXPECT_FALSE(w.loadRig(bad, true));
  EXPECT_TRUE(w.lastError().contains("bad.yaml:3:")) << w.lastError().toStdString();
  EXPECT_EQ(w.devices()->state("Rig"), DeviceState::kError);
  EXPECT_TRUE(w.devices()->detail("Rig").contains("bad.yaml:3:"));
  w.setupForm()->setDataRoot(dir.filePath("data"));
  EXPECT_FALSE(w.startRun());
  EXPECT_TRUE(w.lastError().startsWith("No rig loaded: ")) << w.lastError().toStdString();
  EXPECT_TRUE(w.lastError().contains("bad.yaml:3:"));
  EXPECT_FALSE(fs::exists(dir.filePath("data").toStdString()));  // nothing created
}

TEST(ConsoleErrors, BadProtocolIsShownAndStartIsRefused) {
  QTemporaryDir dir;
  const QString bad = dir.filePath("broken.yaml");
  std::ofstream(bad.toStdString()) << "name: broken\nbci: any\nbaseline_s: -3\n";
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(defaultRig(), true));
  w.setupForm()->addProtocolFile(bad);
  EXPECT_FALSE(w.setupForm()->protocolValid());
  EXPECT_TRUE(w.setupForm()->protocolSummary().contains("broken.yaml:3: baseline_s"))
      << w.setupForm()->protocolSummary().toStdString();
  w.setupForm()->setDataRoot(dir.filePath("data"));
  EXPECT_FALSE(w.startRun());
  EXPECT_TRUE(w.lastError().contains("broken.yaml:3: baseline_s")) << w.lastError().toStdString();
  EXPECT_FALSE(fs::exists(dir.filePath("data").toStdString()));
  EXPECT_FALSE(w.runner()->running());
}

TEST(ConsoleErrors, ModelMissingForAClassifyingProtocolIsAReadableRunError) {
  QTemporaryDir root;
  ExperimenterWindow w;
  setUp(w, "goal-cued", root.path(), 0.0);
  w.setupForm()->setModelPath(QString());
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun());
  ASSERT_TRUE(finished.wait(20000) || finished.count() == 1);
  EXPECT_FALSE(finished.first().first().toBool());
  EXPECT_TRUE(w.lastError().contains("give --model") || w.lastError().contains("model")) << w.lastError().toStdString();
  EXPECT_TRUE(w.startButton()->isEnabled());
}

TEST(ConsoleRun, IntentPromptAnswersAnUncuedRunWithARecordedParticipant) {
  // a participant who is not simulated (EEG played back from a recording) must be asked
  QTemporaryDir root;
  study::RunConfig rec;
  rec.protocol_file = paths::protocolsDir() / "training.yaml";
  rec.rig_file = paths::defaultRig();
  rec.root = root.filePath("recorded").toStdString();
  auto opened = study::Run::open(rec);
  ASSERT_TRUE(opened.ok());
  auto recorded = (*opened)->start();
  ASSERT_TRUE(recorded.ok());
  const QString rig_file = simRigWithEeg(root.filePath("playback.yaml"), "file:" + recorded->files.eeg.string());
  const QString protocol_file = root.filePath("ask.yaml");
  std::ofstream(protocol_file.toStdString())
      << "name: ask\nbci: any\nbaseline_s: 2\nstimuli:\n  total: 2\n  classes: {IMAGINE: 2}\n"
         "pre_stimulus: {cross_s: 0.5}\nstimulus_s: 3.5\ninter_stimulus_s: [0.5, 0.5]\nclassify: true\nask_intent: "
         "true\n";
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(rig_file, true)) << w.lastError().toStdString();
  w.setupForm()->addProtocolFile(protocol_file);
  ASSERT_TRUE(w.setupForm()->protocolValid()) << w.setupForm()->protocolSummary().toStdString();
  w.setupForm()->setModelPath(simModel());
  w.setupForm()->setDataRoot(root.filePath("data"));
  w.setupForm()->setRate(1.0);
  const QStringList answers{"RHIM", "LHIM"};
  int asked = 0;
  QObject::connect(w.runner(), &SessionRunner::intentRequested, &w, [&](int) {
    // the experimenter reads the prompt and clicks the class the participant names
    QTimer::singleShot(50, &w, [&w, &answers, &asked] {
      ASSERT_TRUE(w.decisions()->asking());
      w.decisions()->findChild<QPushButton*>("intent_" + answers[asked++ % 2])->click();
    });
  });
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
  ASSERT_TRUE(finished.wait(60000) || finished.count() == 1);
  ASSERT_TRUE(finished.first().first().toBool()) << w.lastError().toStdString();
  EXPECT_EQ(asked, 2);
  ASSERT_EQ(w.decisions()->rows(), 2);
  EXPECT_EQ(w.decisions()->cell(0, 2), "RHIM");
  EXPECT_EQ(w.decisions()->cell(1, 2), "LHIM");
  const auto rows = analysis::readTsv(fs::path(root.filePath("data").toStdString()) / "sub-01" / "ses-1" / "beh" /
                                      "sub-01_ses-1_task-ask_run-1_beh.tsv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("intent"), "RHIM");
  EXPECT_EQ(rows[1].at("intent"), "LHIM");
}

TEST(ConsoleErrors, AFasterRehearsalIsRefusedOnARigWithRealDevices) {
  QTemporaryDir root;
  const QString bdf = root.filePath("any.bdf");
  std::ofstream(bdf.toStdString()) << "not read: the run is refused before the devices are used";
  const QString rig_file = simRigWithEeg(root.filePath("real.yaml"), "file:" + bdf.toStdString());
  ExperimenterWindow w;
  setUp(w, "goal-cued", root.filePath("data"), 5.0);
  ASSERT_TRUE(w.loadRig(rig_file, true)) << w.lastError().toStdString();
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun());
  ASSERT_TRUE(finished.wait(20000) || finished.count() == 1);
  EXPECT_FALSE(finished.first().first().toBool());
  EXPECT_TRUE(w.lastError().contains("simulated devices only")) << w.lastError().toStdString();
}

// Issue 28, item 3: the lights are the device monitor's verdicts with their reasons. A lamp that
// goes out hides the markers: the camera's light turns amber and says so; a servo whose cable
// comes off is not read: the robot's light turns red and names the failed read.
TEST(ConsoleRun, TheLightsAreTheMonitorsVerdictsWithTheirReasons) {
  QTemporaryDir root;
  ExperimenterWindow w;
  setUp(w, "goal-cued", root.path(), 5.0);
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
  ASSERT_TRUE(waitFor([&] { return w.devices()->state("Camera") == DeviceState::kOk; }, 30000))
      << w.devices()->detail("Camera").toStdString();
  EXPECT_EQ(w.devices()->state("Robot"), DeviceState::kOk) << w.devices()->detail("Robot").toStdString();
  std::shared_ptr<study::Run> run = w.runner()->runForTesting();
  ASSERT_TRUE(run);
  auto* camera = dynamic_cast<vision::SimulatedCamera*>(&run->devicesForTesting().camera());
  ASSERT_NE(camera, nullptr);
  camera->setRoomLight(0.05);
  ASSERT_TRUE(waitFor([&] { return w.devices()->state("Camera") == DeviceState::kWarning; }, 10000))
      << w.devices()->detail("Camera").toStdString();
  EXPECT_TRUE(w.devices()->detail("Camera").contains("not found")) << w.devices()->detail("Camera").toStdString();
  camera->setRoomLight(1.0);
  auto* bus = dynamic_cast<robot::SimulatedServoBus*>(&run->devicesForTesting().bus());
  ASSERT_NE(bus, nullptr);
  bus->servos().setFault(3, robot::ServoFault::kSilent);
  ASSERT_TRUE(waitFor([&] { return w.devices()->state("Robot") == DeviceState::kError; }, 10000))
      << w.devices()->detail("Robot").toStdString();
  EXPECT_TRUE(w.devices()->detail("Robot").contains("servos not read")) << w.devices()->detail("Robot").toStdString();
  run.reset();
  w.abortRun();
  ASSERT_TRUE(finished.wait(30000) || finished.count() == 1);
}
