// The console's views on their own: the scope keeps every sample, the participant window stamps
// onsets after the frame is shown, the training view trains what was clicked, the colour
// calibration saves thresholds that load back, the intent prompt answers.
#include <gtest/gtest.h>

#include "support/vocabulary.hpp"

#include <QElapsedTimer>
#include <QPushButton>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>
#include <atomic>
#include <filesystem>
#include <thread>
#include <fstream>

#include "sabci/common/paths.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/study/geometry_check.hpp"
#include "sabci/study/training.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/study/run.hpp"
#include "sabci/ui/colour_calibration_dialog.hpp"
#include "sabci/ui/decisions_view.hpp"
#include "sabci/ui/geometry_check_dialog.hpp"
#include "sabci/ui/montage_check_dialog.hpp"
#include "sabci/ui/timing_check_dialog.hpp"
#include "sabci/ui/eeg_scope.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/session_setup_form.hpp"
#include "sabci/ui/training_view.hpp"
#include "screenshots.hpp"

using namespace sabci;
using namespace sabci::ui;
namespace fs = std::filesystem;

TEST(EegScope, KeepsEverySampleAcrossChunksAndRedraws) {
  EegScope s;
  s.resize(900, 500);
  s.setStream({"C3", "Cz", "C4"}, 1000);
  std::int64_t at = 0;
  for (int k = 0; k < 400; ++k) {  // 40 s in 100 ms chunks: more than the 30 s ring
    eeg::EegChunk c;
    c.first_index = at;
    c.channels = 3;
    for (int i = 0; i < 100; ++i)
      for (int ch = 0; ch < 3; ++ch) c.data.push_back(static_cast<float>((at + i) % 1000) + 1000.0f * ch);
    s.append(c);
    at += 100;
  }
  EXPECT_EQ(s.samplesReceived(), 40000);
  EXPECT_EQ(s.samplesStored(), 30000);
  EXPECT_EQ(s.lastIndex(), 39999);
  const auto last = s.recent(2, 5);  // raw values, oldest first
  ASSERT_EQ(last.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(last[static_cast<std::size_t>(i)], 2000.0f + 995 + i);
  s.addMarker(39500, "LHIM");
  const int before = s.framesDrawn();
  const QImage img = s.grab().toImage();
  EXPECT_GT(s.framesDrawn(), before);
  EXPECT_FALSE(img.isNull());
}

TEST(ParticipantWindow, StampsEachOnsetAfterItsFrameIsShownAndBeeps) {
  ParticipantWindow p;
  p.showOnScreen(0);
  double session_now = 20.0;
  p.setSessionClock([&] { return session_now; });
  QSignalSpy shown(&p, &ParticipantWindow::displayed);
  const protocol::SessionEvent cross = test::event(7, 19.99, 2.0, "cross", "", 1);
  p.present(cross, 1.0);
  EXPECT_EQ(p.stimulus()->cue(), StimulusView::Cue::kCross);
  ASSERT_TRUE(shown.wait(2000));
  EXPECT_EQ(shown.first().at(0).toLongLong(), 7);
  EXPECT_NEAR(shown.first().at(1).toDouble(), 10.0, 1e-6);  // 20.0 - 19.99 s
  const protocol::SessionEvent beep = test::event(8, 21.0, 0.1, "beep", "", 1);
  p.present(beep, 1.0);
  EXPECT_EQ(p.beeps(), 1);
  session_now = 22.25;
  const protocol::SessionEvent stim = test::event(9, 22.0, 0.3, "stimulus", "RHIM", 1);
  p.present(stim, 1.0);
  EXPECT_EQ(p.stimulus()->cue(), StimulusView::Cue::kArrowRight);
  p.setAxis("y");
  saveScreenshot(&p, "console-participant");  // a process-control stimulus with its axis
  p.setAxis(QString());
  ASSERT_TRUE(shown.wait(2000));
  EXPECT_EQ(shown.last().at(0).toLongLong(), 9);
  // 250 ms late: 15 refreshes missed at 60 Hz
  EXPECT_EQ(p.droppedFrames(), static_cast<int>(250.0 / (1000.0 / p.refreshHz())));
  // the stimulus lasts 0.3 s, then the black rest
  QElapsedTimer t;
  t.start();
  while (p.stimulus()->cue() != StimulusView::Cue::kBlack && t.elapsed() < 2000) QTest::qWait(10);
  EXPECT_EQ(p.stimulus()->cue(), StimulusView::Cue::kBlack);
  p.setAxis("z");
  EXPECT_EQ(p.stimulus()->axis(), "z");
  const protocol::SessionEvent imagine = test::event(10, 30.0, 4.0, "stimulus", "IMAGINE", 2);
  p.present(imagine, 0.0);  // simulated time: shown, neither timed nor stamped
  EXPECT_EQ(p.stimulus()->cue(), StimulusView::Cue::kImagine);
  QTest::qWait(100);
  EXPECT_EQ(shown.count(), 2);
}

TEST(DecisionsView, PromptAnswersTheIntentAndListsVotes) {
  DecisionsView v;
  QSignalSpy given(&v, &DecisionsView::intentGiven);
  protocol::TrialDecision d;
  d.trial = 3;
  constexpr MiClass L = MiClass::kLeftHand, R = MiClass::kRightHand, Rest = MiClass::kRest;
  d.cue = Cue{};  // IMAGINE
  d.intent = R;
  d.decision = Decision{R};
  d.pairs = {{L, Rest, 5, 33, Rest}, {L, R, 30, 33, R}, {Rest, R, 20, 33, R}};
  v.askIntent(3);
  EXPECT_TRUE(v.asking());
  v.findChild<QPushButton*>("intent_RHIM")->click();
  ASSERT_EQ(given.count(), 1);
  EXPECT_EQ(given.first().first().toString(), "RHIM");
  EXPECT_FALSE(v.asking());
  v.addDecision(d);
  EXPECT_EQ(v.cell(0, 5), "hit");  // scored against the stated intent
  EXPECT_TRUE(v.cell(0, 4).contains("LHIM|RHIM 3:30→RHIM")) << v.cell(0, 4).toStdString();
  // issue 31: what the gate rejected and what an adaptive decoder changed, on the trial's row
  protocol::TrialDecision g = d;
  g.trial = 4;
  g.decision = Decision{};
  g.rejected = "potato z 4.2 > 3";
  v.addDecision(g);
  EXPECT_EQ(v.cell(1, 4), "rejected: potato z 4.2 > 3");
  protocol::TrialDecision a = d;
  a.trial = 5;
  a.adapted = "LHIM-RHIM +0 -> -0.05 supervised";
  v.addDecision(a);
  EXPECT_TRUE(v.cell(2, 4).endsWith("· adapted")) << v.cell(2, 4).toStdString();
}

TEST(ColourCalibration, ClickedPixelsGiveThresholdsSavedToTheRig) {
  QTemporaryDir dir;
  const QString rig = dir.filePath("rig.yaml");
  fs::copy_file(paths::defaultRig(), rig.toStdString());
  QImage frame(120, 80, QImage::Format_RGB888);
  frame.fill(QColor(240, 240, 235));
  for (int y = 20; y < 40; ++y)
    for (int x = 30; x < 50; ++x) frame.setPixelColor(x, y, QColor(0, 174, 239));  // print cyan
  ColourCalibrationDialog d(frame, rig);
  d.chooseColour("cyan");
  d.addSample(35, 25);
  d.addSample(44, 33);
  EXPECT_EQ(d.samples("cyan"), 18);
  const auto t = d.thresholds();
  ASSERT_TRUE(t.count("cyan"));
  // cyan (0, 174, 239) is hue 197° = 98 on OpenCV's 0..179 scale
  EXPECT_LE(t.at("cyan").h_lo, 98);
  EXPECT_GE(t.at("cyan").h_hi, 98);
  EXPECT_GT(t.at("cyan").s_min, 100);
  ASSERT_TRUE(d.save()) << d.message().toStdString();
  const auto loaded = rig::loadRig(rig.toStdString());
  ASSERT_TRUE(loaded.colour_thresholds.count("cyan"));
  EXPECT_EQ(loaded.colour_thresholds.at("cyan").h_lo, t.at("cyan").h_lo);
  EXPECT_EQ(loaded.colour_thresholds.at("cyan").v_min, t.at("cyan").v_min);
  EXPECT_TRUE(fs::exists(rig.toStdString() + ".bak"));
}

TEST(TrainingView, TrainsTheClickedFeaturesAndSavesAModelTheDecoderLoads) {
  // two training runs recorded from the console (simulated time); it points the training view at them
  QTemporaryDir root;
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString(paths::defaultRig().string()), true));
  w.setupForm()->selectProtocol("training");
  w.setupForm()->setModelPath(QString());
  w.setupForm()->setDataRoot(root.path());
  w.setupForm()->setRate(0.0);
  for (int run = 1; run <= 2; ++run) {
    QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
    ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
    ASSERT_TRUE(finished.wait(30000) || finished.count() == 1);
    ASSERT_TRUE(finished.first().first().toBool()) << w.lastError().toStdString();
  }
  TrainingView& v = *w.training();
  ASSERT_EQ(v.inputs(), QStringList{root.path() + "/sub-01/ses-1"});
  QSignalSpy loaded(&v, &TrainingView::loaded);
  v.load();
  ASSERT_TRUE(loaded.wait(60000) || loaded.count() == 1);
  ASSERT_TRUE(loaded.first().first().toBool()) << v.status().toStdString();
  const auto& m = v.heatmap(0)->map();
  ASSERT_EQ(m.channels.size(), 19u);
  ASSERT_EQ(m.freqs_hz.size(), 70u);
  // a click on the cell of C3 at 12 Hz chooses C3 10-14 Hz for LHIM vs REST
  const std::size_t c3 =
      static_cast<std::size_t>(std::find(m.channels.begin(), m.channels.end(), "C3") - m.channels.begin());
  const QRect cell = v.heatmap(0)->cellRect(c3, 11);
  QTest::mouseClick(v.heatmap(0), Qt::LeftButton, {}, cell.center());
  ASSERT_EQ(v.heatmap(0)->features().size(), 1u);
  EXPECT_EQ(v.heatmap(0)->features()[0].channel, c3);
  EXPECT_DOUBLE_EQ(v.heatmap(0)->features()[0].lo_hz, 10.0);
  EXPECT_DOUBLE_EQ(v.heatmap(0)->features()[0].hi_hz, 14.0);
  v.heatmap(1)->setFeatures(decode::selectFeatures(v.heatmap(1)->map(), 4));  // auto for one pair
  QSignalSpy trained(&v, &TrainingView::trained);
  v.train();
  ASSERT_TRUE(trained.wait(120000) || trained.count() == 1);
  ASSERT_TRUE(v.cv().has_value());
  EXPECT_GE(v.cv()->mean_accuracy, 0.0);
  EXPECT_LE(v.cv()->mean_accuracy, 1.0);
  int confusion_total = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) confusion_total += v.confusionCell(r, c).toInt();
  EXPECT_EQ(confusion_total, 60 * 10);  // every trial once per repeat
  // the model holds exactly the clicked feature for the first pair
  const auto& model = *v.model();
  ASSERT_EQ(model["pairs"][0]["features"].size(), 1u);
  EXPECT_EQ(model["pairs"][0]["features"][0]["channel"], "C3");
  EXPECT_EQ(model["pairs"][1]["features"].size(), 4u);
  const QString file = root.filePath("model.json");
  ASSERT_TRUE(v.saveModel(file));
  w.tabs()->setCurrentWidget(&v);
  w.resize(1600, 1000);
  saveScreenshot(&v, "view-training");
  std::ifstream in(file.toStdString());
  const auto json = nlohmann::json::parse(in);
  EXPECT_TRUE(decode::OnlineDecoder::fromModel(json, m.channels, 1000).ok());
  TrainingView other;
  ASSERT_TRUE(other.loadModel(file));
  EXPECT_NEAR(other.cv()->mean_accuracy, v.cv()->mean_accuracy, 1e-12);
  EXPECT_EQ(other.trainedPipeline(), "paper");
  // issue 28, item 7: the console trains as `sabci-cli train` does (study::Training): the same
  // provenance, and the same 10 x 5-fold CV
  const auto prov = v.provenance();
  EXPECT_EQ(prov["events"], decode::kDefaultEventMap);
  EXPECT_EQ(prov["window_s"], nlohmann::json::array({0.5, 3.5}));
  EXPECT_EQ(prov["inputs"].size(), 2u) << prov.dump();
  EXPECT_FALSE(prov.contains("tool")) << "no front end of its own";
  EXPECT_EQ(v.cv()->folds, 5);
  EXPECT_EQ(v.cv()->repeats, 10);
  // the paper kept the best classifier of the last training session: every pipeline, the best kept
  v.setPipeline("best");
  ASSERT_EQ(v.pipeline(), "best");
  {
    const auto cli = study::trainingCandidates("best", {}).value();  // what `train --pipeline best` fits
    const auto console = v.candidates();
    ASSERT_EQ(console.size(), cli.size());
    for (std::size_t i = 0; i < cli.size(); ++i) EXPECT_EQ(console[i].label(), cli[i].label());
  }
  // Table III read as one feature set per session: the CLI's --paper-procedure --feature-set per-session
  v.setPipeline("paper-table3-session");
  ASSERT_EQ(v.pipeline(), "paper-table3-session");
  {
    decode::PipelineOptions o;
    o.paper_feature_set = decode::PipelineOptions::FeatureSet::kPerSession;
    const auto cli = study::trainingCandidates("paper", o, true).value();
    const auto console = v.candidates();
    ASSERT_EQ(console.size(), 1u);
    EXPECT_EQ(console[0].label(), cli[0].label());
    EXPECT_EQ(console[0].label(), "paper (Table III procedure, one feature set per session)");
    EXPECT_TRUE(console[0].options.chosen_features.empty()) << "Table III chooses, not the clicked cells";
  }
  v.setPipeline("best");
  QSignalSpy again(&v, &TrainingView::trained);
  v.train();
  ASSERT_TRUE(again.wait(240000) || again.count() == 1);
  const auto& best = *v.model();
  // the artefact gate is on, as sabci-cli train's default, and the model records it
  EXPECT_TRUE(v.artefactGate());
  EXPECT_EQ(best["artefact_gate"]["on"], true);
  EXPECT_NE(v.status().indexOf("Artefact gate: 0 of"), -1) << v.status().toStdString();
  EXPECT_EQ(QString::fromStdString(best["pipeline"].get<std::string>()), v.trainedPipeline());
  EXPECT_EQ(best["training_accuracy"]["runs"].size(), 2u) << "the paper's accuracy per recorded run";
  EXPECT_TRUE(decode::OnlineDecoder::fromModel(best, m.channels, 1000).ok()) << "every pipeline runs live";
  // issue 31, item 1: transfer, as sabci-cli train --transfer: best of all without paper (it does
  // not transfer), the input re-centred, the model says so and re-centres live
  EXPECT_FALSE(v.transfer()) << "off by default, as the CLI";
  EXPECT_FALSE(w.setupForm()->freezeAdaptation()) << "an adaptive model adapts unless the experimenter freezes it";
  v.setTransfer(true);
  for (const auto& c : v.candidates()) EXPECT_NE(c.pipeline, "paper");
  v.setPipeline("mdm");
  QSignalSpy third(&v, &TrainingView::trained);
  v.train();
  ASSERT_TRUE(third.wait(120000) || third.count() == 1);
  ASSERT_TRUE(third.first().first().toBool()) << v.status().toStdString();
  const auto& moved = *v.model();
  EXPECT_EQ(moved["transfer"]["recentre"], true);
  EXPECT_EQ(moved["provenance"]["transfer"]["sessions_with_trials"], 1);
  EXPECT_NE(v.status().indexOf("Transfer: each of the 1 input"), -1) << v.status().toStdString();
  auto live = decode::OnlineDecoder::fromModel(moved, m.channels, 1000);
  ASSERT_TRUE(live.ok()) << live.error().message;
  EXPECT_TRUE(live->model().layout.recentre.on);
  v.setPipeline("paper-table3");
  QSignalSpy refused(&v, &TrainingView::trained);
  v.train();
  ASSERT_TRUE(refused.count() == 1 || refused.wait(30000));
  EXPECT_FALSE(refused.first().first().toBool());
  EXPECT_NE(v.shownStatus().indexOf("does not transfer"), -1) << v.shownStatus().toStdString();
  v.setTransfer(false);
}

// Issue 19, item 4: the arm geometry check from the console, on the simulated rig's arm.
// Issue 31, item 3: the montage's go/no-go before a session, from the console's File menu, on the
// simulated rig with EOG (a second of EEG, real time): every channel in the table, the HEOG an
// EOG judged good, the go in the status; the console's one job slot holds the check while it reads.
TEST(MontageCheck, TheConsoleChecksTheMontageBeforeASession) {
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString((paths::resourcesDir() / "rigs" / "sim-eog.yaml").string()), true));
  MontageCheckDialog* d = w.checkMontage();
  ASSERT_NE(d, nullptr);
  d->setSeconds(1);
  QSignalSpy checked(d, &MontageCheckDialog::checked);
  d->start();
  EXPECT_TRUE(d->running());
  EXPECT_EQ(w.checkMontage(), nullptr) << "one job at a time";
  ASSERT_TRUE(checked.wait(30000) || checked.count() == 1);
  EXPECT_TRUE(checked.first().first().toBool()) << d->status().toStdString();
  ASSERT_EQ(d->rows(), 21);
  EXPECT_EQ(d->cell(19, MontageCheckDialog::kChannel), "HEOG");
  EXPECT_EQ(d->cell(19, MontageCheckDialog::kType), "EOG");
  EXPECT_EQ(d->cell(4, MontageCheckDialog::kType), "EEG");
  EXPECT_NE(d->status().indexOf("go"), -1) << d->status().toStdString();
  EXPECT_FALSE(d->running());
  saveScreenshot(d, "montage-check");
  d->close();
}

// Issue 32, item 4: the timing self-test from the console's File menu, on the simulated rig with
// sensors: the flashes and beeps measured (70 and 80 ms), pass, the histograms drawn, the verdict
// in the data folder; the console's one job slot holds it while it runs.
TEST(TimingCheck, TheConsoleChecksTheTimingBeforeAStudy) {
  QTemporaryDir root;
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString((paths::resourcesDir() / "rigs" / "sim-timing.yaml").string()), true));
  w.setupForm()->setDataRoot(root.path());
  TimingCheckDialog* d = w.checkTiming();
  ASSERT_NE(d, nullptr);
  d->setFlashes(10);
  QSignalSpy checked(d, &TimingCheckDialog::checked);
  d->start();
  EXPECT_TRUE(d->running() || checked.count() == 1);
  ASSERT_TRUE(checked.wait(30000) || checked.count() == 1);
  EXPECT_TRUE(checked.first().first().toBool()) << d->status().toStdString();
  ASSERT_EQ(d->rows(), 2);
  EXPECT_EQ(d->cell(0, TimingCheckDialog::kEvent), "stimulus");
  EXPECT_NEAR(d->cell(0, TimingCheckDialog::kMean).section(' ', 0, 0).toDouble(), 70.0, 2.0);
  EXPECT_EQ(d->cell(1, TimingCheckDialog::kEvent), "beep");
  EXPECT_NEAR(d->cell(1, TimingCheckDialog::kMean).section(' ', 0, 0).toDouble(), 80.0, 1.0);
  EXPECT_NE(d->status().indexOf("PASS"), -1) << d->status().toStdString();
  EXPECT_TRUE(study::passedTimingCheckToday(root.path().toStdString(), w.rig()->name));
  saveScreenshot(d, "timing-check");
  // any recording measured in the same view: the check's own
  std::string bdf;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root.path().toStdString()))
    if (e.path().string().ends_with("_eeg.bdf")) bdf = e.path().string();
  ASSERT_FALSE(bdf.empty());
  EXPECT_TRUE(d->measure(QString::fromStdString(bdf))) << d->status().toStdString();
  EXPECT_EQ(d->rows(), 2);
  EXPECT_FALSE(d->measure("/nowhere/sub-x_ses-1_task-t_run-1_eeg.bdf"));
  EXPECT_NE(d->status().indexOf("Not measured"), -1) << d->status().toStdString();
  d->close();
}

// The console's one stop ends the montage check too (Esc in the dialog, the window's STOP): it
// judges the seconds read so far, and the dialog stays open.
TEST(MontageCheck, EscInTheDialogAndTheWindowsStopEndTheReading) {
  for (int how = 0; how < 2; ++how) {
    SCOPED_TRACE(how == 0 ? "Esc in the dialog" : "the window's emergency stop");
    ExperimenterWindow w;
    w.setQuiet(true);
    ASSERT_TRUE(w.loadRig(QString::fromStdString(paths::defaultRig().string()), true));
    MontageCheckDialog* d = w.checkMontage();
    ASSERT_NE(d, nullptr);
    d->show();
    d->setSeconds(60);
    QSignalSpy checked(d, &MontageCheckDialog::checked);
    d->start();
    QTest::qWait(1500);  // more than the second the check needs to judge
    QElapsedTimer t;
    t.start();
    if (how == 0)
      QTest::keyClick(d, Qt::Key_Escape);
    else
      w.stopButton()->click();
    ASSERT_TRUE(checked.wait(5000) || checked.count() == 1);
    EXPECT_LT(t.elapsed(), 2000) << "the reading ends at the stop, not after 60 s";
    EXPECT_TRUE(d->isVisible()) << "Esc ends the reading, it does not close the dialog";
    EXPECT_EQ(d->rows(), 19) << d->status().toStdString();
    EXPECT_FALSE(d->running());
    d->close();
  }
}

TEST(GeometryCheck, TheConsoleVisitsThePosesAndComparesWhatIsMeasured) {
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString(paths::defaultRig().string()), true));
  GeometryCheckDialog* d = w.checkGeometry();
  ASSERT_NE(d, nullptr);
  QSignalSpy checked(d, &GeometryCheckDialog::checked);
  d->start();
  ASSERT_TRUE(checked.wait(120000) || checked.count() == 1);
  ASSERT_TRUE(checked.first().first().toBool()) << d->status().toStdString();
  ASSERT_GE(d->rows(), 3);
  EXPECT_EQ(d->cell(0, GeometryCheckDialog::kPose), "home");
  EXPECT_EQ(d->cell(1, GeometryCheckDialog::kPose), "target");
  // a measurement equal to the prediction differs by 0; a malformed one says how to write it
  d->setMeasured(0, d->cell(0, GeometryCheckDialog::kPredicted));
  EXPECT_EQ(d->cell(0, GeometryCheckDialog::kDifference), "0.0");
  d->setMeasured(1, "0, 300");
  EXPECT_EQ(d->cell(1, GeometryCheckDialog::kDifference), "x, y, z in mm");
  d->resize(900, 380);
  saveScreenshot(d, "geometry-check");
  d->close();
}

// Issue 28, item 1: Esc in the geometry dialog, and the window's Stop button, hold the arm where
// it is while the check moves it (the dialog's job is the console's current job).
namespace {
struct HeldProbe final : study::GeometryObserver {
  std::atomic<int> max_goal_error{-1};
  std::atomic<double> max_drift{-1};
  void onClosing(station::Station& st) override {
    auto& chain = dynamic_cast<robot::SimulatedServoBus&>(st.bus()).servos();
    std::vector<double> before;
    int goal_error = 0;
    for (auto id : chain.ids())
      chain.withServo(id, [&](robot::SimulatedServo& s) {
        goal_error = std::max(goal_error, std::abs(s.goalTicks() - static_cast<int>(std::lround(s.positionTicks()))));
        before.push_back(s.positionTicks());
        return 0;
      });
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    double drift = 0;
    std::size_t k = 0;
    for (auto id : chain.ids())
      chain.withServo(id, [&](robot::SimulatedServo& s) {
        drift = std::max(drift, std::abs(s.positionTicks() - before[k++]));
        return 0;
      });
    max_goal_error = goal_error;
    max_drift = drift;
  }
};
}  // namespace

TEST(GeometryCheck, EscInTheDialogAndTheWindowsStopHoldTheArm) {
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString(paths::defaultRig().string()), true));
  GeometryCheckDialog* d = w.checkGeometry();
  ASSERT_NE(d, nullptr);
  d->show();
  HeldProbe probe;
  d->addObserverForTesting(&probe);
  for (int how = 0; how < 2; ++how) {
    SCOPED_TRACE(how == 0 ? "Esc in the dialog" : "the window's emergency stop");
    probe.max_goal_error = -1;
    QSignalSpy checked(d, &GeometryCheckDialog::checked);
    d->start();
    ASSERT_TRUE(d->running());
    ASSERT_EQ(w.jobs()->current().get(), d->job().get()) << "the console's current job";
    // the arm is on its way home (60 °/s): stop it in the middle of the move
    QElapsedTimer t;
    t.start();
    while (d->job() && d->job()->jobProgress().step != "moving home" && t.elapsed() < 10000) QTest::qWait(5);
    QTest::qWait(300);
    ASSERT_TRUE(d->running()) << "still moving";
    if (how == 0)
      QTest::keyClick(d, Qt::Key_Escape);
    else
      w.stopButton()->click();
    ASSERT_TRUE(checked.wait(20000) || checked.count() == 1);
    EXPECT_FALSE(checked.first().first().toBool());
    EXPECT_TRUE(d->isVisible()) << "Esc stops the arm, it does not close the dialog";
    EXPECT_NE(d->status().indexOf("held"), -1) << d->status().toStdString();
    EXPECT_GE(probe.max_goal_error.load(), 0) << "the check's servos were inspected";
    EXPECT_LE(probe.max_goal_error.load(), 1) << "each servo's goal is where it is";
    EXPECT_LE(probe.max_drift.load(), 1.0) << "the arm is still";
    EXPECT_FALSE(w.jobs()->busy()) << "the slot is free again";
  }
  d->close();
}
