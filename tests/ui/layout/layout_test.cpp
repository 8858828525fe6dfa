// The console fits the screen it is on (issue 29, item 1): run with SABCI_TEST_SCREEN=1366x768
// and 1920x1080 (tests/ui/CMakeLists.txt). During a run on the simulated rig the window is inside
// the screen, the emergency stop and the run controls are on screen and nothing covers them, the
// participant's preview window (one screen) is not over them, and no label of the device panel
// is cut without its whole text in a tooltip.
#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTextDocument>

#include "../screenshots.hpp"
#include "../wait_for.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/ui/device_status_panel.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/session_setup_form.hpp"

using namespace sabci;
using namespace sabci::ui;

namespace {

// The widget's rectangle on the screen, and whether all of it is drawn (not clipped by a scroll
// area or the window's edge, not covered by a sibling).
QRect onScreen(const QWidget* w) { return QRect(w->mapToGlobal(QPoint(0, 0)), w->size()); }
bool wholeAndUncovered(const QWidget* w) { return w->isVisible() && w->visibleRegion() == QRegion(w->rect()); }

std::string text(const QRect& r) {
  return std::to_string(r.x()) + "," + std::to_string(r.y()) + " " + std::to_string(r.width()) + "x" +
         std::to_string(r.height());
}

}  // namespace

TEST(Layout, TheStopAndTheRunControlsAreOnScreenAndUncoveredDuringARun) {
  const QScreen* screen = QGuiApplication::primaryScreen();
  ASSERT_NE(screen, nullptr);
  const QRect avail = screen->availableGeometry();
  const QByteArray size = qgetenv("SABCI_TEST_SCREEN");
  ASSERT_FALSE(size.isEmpty()) << "run with SABCI_TEST_SCREEN=WIDTHxHEIGHT";
  EXPECT_EQ(QString::number(screen->geometry().width()) + "x" + QString::number(screen->geometry().height()),
            QString::fromLatin1(size));

  QTemporaryDir root;
  ExperimenterWindow w;
  w.setQuiet(true);
  ASSERT_TRUE(w.loadRig(QString::fromStdString(paths::defaultRig().string()), true));
  w.setupForm()->selectProtocol("goal-cued");
  w.setupForm()->setModelPath(QString::fromStdString((paths::resourcesDir() / "models" / "sim-default.json").string()));
  w.setupForm()->setDataRoot(root.path());
  w.setupForm()->setRate(5.0);
  w.show();
  w.participant()->showOnScreen(0);
  QSignalSpy finished(&w, &ExperimenterWindow::runFinished);
  ASSERT_TRUE(w.startRun()) << w.lastError().toStdString();
  ASSERT_TRUE(waitFor([&] { return w.devices()->state("Camera") == DeviceState::kOk; }, 30000));
  QTest::qWait(300);

  EXPECT_TRUE(avail.contains(w.frameGeometry())) << "window " << text(w.frameGeometry()) << " on " << text(avail);
  for (const QWidget* b : {static_cast<const QWidget*>(w.stopButton()), static_cast<const QWidget*>(w.startButton())}) {
    EXPECT_TRUE(avail.contains(onScreen(b))) << text(onScreen(b)) << " on " << text(avail);
    EXPECT_TRUE(wholeAndUncovered(b)) << text(onScreen(b));
  }
  EXPECT_GE(w.stopButton()->height(), 60) << "a stop one can hit";
  // one screen: the participant's preview is beside the controls, not over them
  const QRect participant = w.participant()->frameGeometry();
  EXPECT_FALSE(participant.intersects(onScreen(w.stopButton()))) << text(participant);
  EXPECT_FALSE(participant.intersects(onScreen(w.startButton()))) << text(participant);
  // the device panel: every label whole, or its whole text in the tooltip
  for (const QLabel* l : w.devices()->findChildren<QLabel*>()) {
    if (!l->isVisible() || l->text().isEmpty() || !l->pixmap().isNull()) continue;
    const bool cut = l->wordWrap() ? l->heightForWidth(l->width()) > l->height() : l->sizeHint().width() > l->width();
    if (!cut) continue;
    QTextDocument plain;
    plain.setHtml(l->text());
    EXPECT_EQ(l->toolTip(), plain.toPlainText()) << "cut without a tooltip: " << l->text().toStdString();
  }
  saveScreenshot(&w, "console-" + QString::fromLatin1(size));
  w.abortRun();
  ASSERT_TRUE(finished.wait(30000) || finished.count() == 1);
}
