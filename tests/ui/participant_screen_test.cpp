// The participant's screen as the paper's participants saw it (issue 19, item 1), from rehearsals
// on the simulated rig: process control with the stimulus, the current axis and the robot moving
// (Figure 10), goal selection with the stimulus and the transformed camera image (Figure 11);
// the experimenter's thumbnail of it.
#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QLabel>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <functional>

#include "sabci/common/paths.hpp"
#include "sabci/ui/camera_view.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/robot_view.hpp"
#include "sabci/ui/session_setup_form.hpp"
#include "screenshots.hpp"
#include "wait_for.hpp"

using namespace sabci;
using namespace sabci::ui;
using Pane = protocol::ParticipantPane;

namespace {

void setUp(ExperimenterWindow& w, const QString& protocol, const QString& root) {
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString(paths::defaultRig().string()), true));
  w.setupForm()->selectProtocol(protocol);
  w.setupForm()->setModelPath(QString::fromStdString((paths::resourcesDir() / "models/sim-default.json").string()));
  w.setupForm()->setDataRoot(root);
  w.setupForm()->setRate(8.0);  // 8 x real time: cues are shown and stamped
}

bool arrowShown(const ParticipantWindow* p) {
  const auto c = p->stimulus()->cue();
  return c == StimulusView::Cue::kArrowLeft || c == StimulusView::Cue::kArrowRight;
}

// Share of pixels in `r` of `img` that are not black.
double litShare(const QImage& img, const QRect& r) {
  int lit = 0, n = 0;
  for (int y = r.top(); y <= r.bottom(); y += 2)
    for (int x = r.left(); x <= r.right(); x += 2, ++n) lit += QColor(img.pixel(x, y)).value() > 60;
  return n ? double(lit) / n : 0.0;
}

}  // namespace

TEST(ParticipantScreen, ProcessControlShowsTheStimulusTheAxisAndTheArmMoving) {
  QTemporaryDir root;
  ExperimenterWindow w;
  setUp(w, "process-cued", root.path());
  w.show();
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
  ParticipantWindow* p = w.participant();
  ASSERT_TRUE(waitFor([&] { return p->panes().size() == 3; }, 20000));
  EXPECT_EQ(p->panes(), (std::vector<Pane>{Pane::kStimulus, Pane::kAxis, Pane::kRobot}));
  EXPECT_TRUE(p->axisView()->isVisible());
  EXPECT_TRUE(p->arm()->isVisible());  // the simulated camera does not see the arm: drawn
  EXPECT_FALSE(p->robotCamera()->isVisible());
  EXPECT_FALSE(p->warped()->isVisible());
  EXPECT_TRUE(p->arm()->hasModel());
  // the arm moves on the participant's screen as it does on the experimenter's
  const Eigen::Vector3d home = robot::Arm::homeMm();  // where the run starts the arm
  ASSERT_TRUE(waitFor([&] { return (p->arm()->effector() - home).norm() > 5.0 && arrowShown(p); }, 90000))
      << "the participant's arm never moved";
  saveScreenshot(p, "participant-process-control");
  EXPECT_LT((p->arm()->effector() - w.robot()->drawing()->effector()).norm(), 1e-9);
  // the axis is in its own pane, not on the stimulus, and is the experimenter's
  EXPECT_FALSE(p->axisView()->axis().isEmpty());
  EXPECT_EQ(p->axisView()->axis(), w.robot()->drawing()->axis());
  EXPECT_TRUE(p->stimulus()->axis().isEmpty());
  // the stimulus keeps the left half; the panes the right
  EXPECT_LT(p->stimulus()->geometry().right(), p->width() / 2 + 10);
  EXPECT_GT(p->arm()->mapTo(p, QPoint(0, 0)).x(), p->width() / 2 - 10);
  EXPECT_LT(p->axisView()->geometry().bottom(), p->arm()->geometry().top());
  // the experimenter's thumbnail is what the participant sees: the drawn arm (white) on the
  // right, the stimulus (black with a red arrow) on the left
  QTest::qWait(1100);
  const QImage thumb = w.participantThumbnail()->pixmap().toImage();
  ASSERT_FALSE(thumb.isNull());
  EXPECT_NEAR(double(thumb.width()) / thumb.height(), double(p->width()) / p->height(), 0.05);
  const QImage direct = p->thumbnail(thumb.width());
  EXPECT_GT(litShare(direct, QRect(direct.width() * 3 / 4, direct.height() / 2, direct.width() / 4 - 1, direct.height() / 2 - 1)), 0.5);
  saveScreenshot(&w, "console-process-control");
  w.abortRun();
  ASSERT_TRUE(finished.wait(30000) || finished.count() == 1);
}

TEST(ParticipantScreen, GoalSelectionShowsTheStimulusAndTheTransformedImage) {
  QTemporaryDir root;
  ExperimenterWindow w;
  setUp(w, "goal-cued", root.path());
  w.show();
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
  ParticipantWindow* p = w.participant();
  ASSERT_TRUE(waitFor([&] { return p->panes().size() == 2; }, 20000));
  EXPECT_EQ(p->panes(), (std::vector<Pane>{Pane::kStimulus, Pane::kCamera}));
  EXPECT_TRUE(p->warped()->isVisible());
  EXPECT_FALSE(p->axisView()->isVisible());
  EXPECT_FALSE(p->arm()->isVisible());
  // the warped top view with the disk and both targets found, while an arrow is shown
  ASSERT_TRUE(waitFor(
      [&] {
        const auto& L = p->warped()->snapshot().located;
        return L.ok && L.disk.found && L.red.found && L.green.found && arrowShown(p);
      },
      90000));
  const QImage& top = p->warped()->snapshot().top;
  EXPECT_EQ(top.size(), QSize(400, 400));  // 1 px = 1 mm
  EXPECT_TRUE(p->stimulus()->axis().isEmpty());  // no axis in goal selection
  const QImage direct = p->thumbnail(400);
  // the table (white) fills much of the right half
  EXPECT_GT(litShare(direct, QRect(direct.width() * 5 / 8, direct.height() / 4, direct.width() / 4, direct.height() / 2)), 0.5);
  saveScreenshot(p, "participant-goal-selection");
  w.abortRun();
  ASSERT_TRUE(finished.wait(30000) || finished.count() == 1);
}

TEST(ParticipantScreen, TrainingShowsTheStimulusAloneAndTheRigMayShowTheArmLive) {
  ParticipantWindow p;
  p.showOnScreen(0);
  p.setPanes({Pane::kStimulus}, false);
  EXPECT_FALSE(p.axisView()->isVisible());
  EXPECT_FALSE(p.arm()->isVisible());
  EXPECT_FALSE(p.warped()->isVisible());
  EXPECT_GT(p.stimulus()->width(), p.width() - 10);  // the whole screen
  p.setAxis("x");
  EXPECT_EQ(p.stimulus()->axis(), "x");  // no axis pane: on the stimulus, as before
  // a rig whose camera sees the arm: the robot pane is the live image
  p.setPanes({Pane::kStimulus, Pane::kAxis, Pane::kRobot}, true);
  EXPECT_TRUE(p.robotCamera()->isVisible());
  EXPECT_FALSE(p.arm()->isVisible());
  EXPECT_EQ(p.axisView()->axis(), "x");
  EXPECT_TRUE(p.stimulus()->axis().isEmpty());
  CameraSnapshot s;
  s.raw = QImage(64, 48, QImage::Format_RGB888);
  s.raw.fill(Qt::white);
  p.showSnapshot(s);
  EXPECT_EQ(p.robotCamera()->snapshot().raw.size(), QSize(64, 48));
}
