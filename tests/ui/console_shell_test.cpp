#include <gtest/gtest.h>

#include <QElapsedTimer>

#include <QApplication>
#include <QImage>
#include <QTemporaryDir>
#include <fstream>

#include "sabci/common/paths.hpp"
#include "sabci/ui/device_status_panel.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/session_setup_form.hpp"

using namespace sabci;
using namespace sabci::ui;

TEST(ExperimenterWindow, SimulatedRigFillsTheDevicePanel) {
  ExperimenterWindow w;
  ASSERT_TRUE(w.loadRig(QString::fromStdString(sabci::paths::defaultRig().string()), true));
  EXPECT_EQ(w.devices()->state("Rig"), DeviceState::kOk);
  EXPECT_EQ(w.devices()->state("Arm model"), DeviceState::kOk);
  EXPECT_TRUE(w.devices()->detail("Arm model").contains("reach 460 mm"));
  EXPECT_TRUE(w.devices()->detail("EEG").contains("19 channels"));
  EXPECT_EQ(w.devices()->state("Robot"), DeviceState::kIdle);
  const QStringList protocols = w.setupForm()->protocolNames();
  for (const char* p : {"training", "process-cued", "process-uncued", "goal-cued", "goal-uncued"})
    EXPECT_TRUE(protocols.contains(p)) << p;
}

TEST(ExperimenterWindow, BadRigIsAReadableErrorAndChangesNothing) {
  QTemporaryDir dir;
  const QString bad = dir.filePath("bad.yaml");
  std::ofstream(bad.toStdString()) << "name: broken\nrobot: telepathy\n";
  ExperimenterWindow w;
  ASSERT_TRUE(w.loadRig(QString::fromStdString(sabci::paths::defaultRig().string()), true));
  EXPECT_FALSE(w.loadRig(bad, true));
  EXPECT_TRUE(w.lastError().endsWith("bad.yaml:2: robot: unknown device 'telepathy' (expected one of: sim, dynamixel)"))
      << w.lastError().toStdString();
  ASSERT_TRUE(w.rig().has_value());
  EXPECT_EQ(w.rig()->name, "Simulated rig");  // the rig in use stays
}

TEST(ExperimenterWindow, MissingDeviceIsShownRed) {
  QTemporaryDir dir;
  const QString rig = dir.filePath("real.yaml");
  std::ofstream(rig.toStdString()) << "name: lab\nrobot: dynamixel:/dev/ttyUSB_sabci_absent@1000000\n";
  ExperimenterWindow w;
  ASSERT_TRUE(w.loadRig(rig, true));
  EXPECT_EQ(w.devices()->state("Robot"), DeviceState::kError);
  EXPECT_TRUE(w.devices()->detail("Robot").contains("not found"));
}

namespace {
QColor centreOf(StimulusView& v, int dx = 0) {
  v.resize(400, 300);
  const QImage img = v.grab().toImage();
  return img.pixelColor(img.width() / 2 + dx, img.height() / 2);
}
}  // namespace

TEST(StimulusView, DrawsTheCuesOfThePaper) {
  StimulusView v;
  v.setCue(StimulusView::Cue::kCross);
  const QColor cross = centreOf(v);
  EXPECT_GT(cross.green(), 150);
  EXPECT_LT(cross.red(), 50);
  v.setCue(StimulusView::Cue::kBlack);
  EXPECT_EQ(centreOf(v), QColor(Qt::black));
  v.setCue(StimulusView::Cue::kArrowRight);
  const QColor right_tip = centreOf(v, 60), left_tail = centreOf(v, -60);
  EXPECT_GT(right_tip.red(), 150);
  EXPECT_GT(left_tail.red(), 150);  // the shaft
  v.setCue(StimulusView::Cue::kArrowLeft);
  EXPECT_GT(centreOf(v, -60).red(), 150);
  // above the shaft, only the head is red: right of centre for the right arrow, left for the left
  v.resize(400, 300);
  const QImage left = v.grab().toImage();
  v.setCue(StimulusView::Cue::kArrowRight);
  const QImage right = v.grab().toImage();
  EXPECT_GT(right.pixelColor(200 + 25, 150 - 25).red(), 150);
  EXPECT_LT(right.pixelColor(200 - 25, 150 - 25).red(), 50);
  EXPECT_GT(left.pixelColor(200 - 25, 150 - 25).red(), 150);
}

TEST(ParticipantWindow, IsItsOwnTopLevelWindowBlackWhenIdle) {
  ParticipantWindow p;
  p.showOnScreen(0);
  EXPECT_TRUE(p.isWindow());
  EXPECT_TRUE(p.isVisible());
  EXPECT_EQ(p.stimulus()->cue(), StimulusView::Cue::kBlack);
}

TEST(ParticipantWindow, DrawsThePhotodiodePatchWhiteOnAStimulusOnsetThenBlack) {
  ParticipantWindow p;
  p.resize(640, 400);
  p.showOnScreen(0);
  EXPECT_EQ(p.photodiodePatch(), nullptr) << "no photodiode in the rig: no patch";
  rig::PhotodiodePatch spec;
  spec.size_px = 40;
  spec.corner = rig::Corner::kBottomRight;
  spec.frames = 2;
  p.setPhotodiodePatch(spec);
  ASSERT_NE(p.photodiodePatch(), nullptr);
  QCoreApplication::processEvents();
  EXPECT_EQ(p.photodiodePatch()->geometry(), QRect(p.width() - 40, p.height() - 40, 40, 40));
  const auto patchColour = [&p] {
    const QImage img = p.grab().toImage();
    return img.pixelColor(p.width() - 20, p.height() - 20).lightness();
  };
  EXPECT_LT(patchColour(), 20) << "black between stimuli";
  protocol::SessionEvent cross;
  cross.type = EventType::kCross;
  cross.id = 1;
  p.present(cross, 1.0);
  EXPECT_FALSE(p.patchLit()) << "only a stimulus onset lights it";
  protocol::SessionEvent stim;
  stim.type = EventType::kStimulus;
  stim.id = 2;
  stim.cue = MiClass::kLeftHand;
  stim.duration_s = 4;
  p.present(stim, 1.0);
  EXPECT_TRUE(p.patchLit());
  EXPECT_GT(patchColour(), 235) << "white on the onset's frame";
  QElapsedTimer t;
  t.start();
  while (p.patchLit() && t.elapsed() < 2000) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
  EXPECT_FALSE(p.patchLit()) << "black after its frames";
  EXPECT_LT(t.elapsed(), 500);
  EXPECT_LT(patchColour(), 20);
  p.setPhotodiodePatch(std::nullopt);
  EXPECT_FALSE(p.photodiodePatch()->isVisible());
}

TEST(SessionSetupForm, ShowsWhatTheProtocolHolds) {
  SessionSetupForm form;
  form.selectProtocol("training");
  EXPECT_TRUE(form.protocolValid());
  EXPECT_TRUE(form.protocolSummary().startsWith("30 stimuli (LHIM 10, RHIM 10, REST 10), 5 runs per session"))
      << form.protocolSummary().toStdString();
  form.selectProtocol("goal-uncued");
  EXPECT_TRUE(form.protocolSummary().contains("IMAGINE 15"));
  EXPECT_TRUE(form.protocolSummary().contains("goal selection"));
}

TEST(SessionSetupForm, AProtocolOrSpeedNotOnTheListIsRefusedAndChangesNothing) {
  ExperimenterWindow w;
  ASSERT_TRUE(w.loadRig(QString::fromStdString(sabci::paths::defaultRig().string()), true));
  SessionSetupForm* f = w.setupForm();
  ASSERT_TRUE(f->selectProtocol("goal-cued"));
  ASSERT_TRUE(f->setRate(5.0));
  const QString summary = f->protocolSummary();
  EXPECT_FALSE(f->selectProtocol("nothere"));
  EXPECT_FALSE(f->setRate(3.0));  // 1, 2, 5, 10 or as fast as possible
  EXPECT_EQ(f->protocolSummary(), summary);
  EXPECT_TRUE(f->setRate(0.0));
}
