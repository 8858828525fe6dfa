// sabci: the experiment console (experimenter window + participant stimulus window).
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QIcon>
#include <QTimer>
#include <cstdio>

#include "sabci/common/log.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"

int main(int argc, char** argv) {
  Q_INIT_RESOURCE(sabci);  // resources/sabci.qrc lives in the static ui library
  QApplication app(argc, argv);
  QApplication::setApplicationName("sabci");
  QApplication::setApplicationVersion(QString::fromStdString(sabci::paths::version()));
  QApplication::setWindowIcon(QIcon(":/sabci/icon.svg"));

  QCommandLineParser cli;
  cli.setApplicationDescription("Experiment console for a semi-autonomous motor-imagery BCI driving a robot arm");
  cli.addHelpOption();
  cli.addVersionOption();
  const QCommandLineOption rig_opt("rig", "Rig file (default: resources/rigs/sim.yaml).", "R.yaml");
  const QCommandLineOption quit_opt("quit-after", "Quit after SECONDS.", "SECONDS");
  const QCommandLineOption shot_opt("screenshot", "Before quitting, save the experimenter window to FILE.png and "
                                                  "the participant window to FILE-participant.png.", "FILE.png");
  cli.addOptions({rig_opt, quit_opt, shot_opt});
  cli.process(app);

  const QString rig = cli.isSet(rig_opt) ? cli.value(rig_opt) : QString::fromStdString(sabci::paths::defaultRig().string());
  sabci::ui::ExperimenterWindow experimenter;
  sabci::ui::ParticipantWindow participant;
  experimenter.show();
  experimenter.loadRig(rig, cli.isSet(quit_opt));
  participant.showOnScreen(experimenter.rig() ? experimenter.rig()->participant_screen : 0);

  const QString shot = cli.value(shot_opt);
  auto saveScreenshots = [&] {
    if (shot.isEmpty()) return true;
    const QFileInfo fi(shot);
    const QString second = fi.path() + "/" + fi.completeBaseName() + "-participant." +
                           (fi.suffix().isEmpty() ? QString("png") : fi.suffix());
    const bool ok = experimenter.grab().save(shot) && participant.grab().save(second);
    if (!ok) std::fprintf(stderr, "sabci: could not write %s\n", qPrintable(shot));
    return ok;
  };
  if (cli.isSet(quit_opt)) {
    bool ok_number = false;
    const double seconds = cli.value(quit_opt).toDouble(&ok_number);
    if (!ok_number || seconds < 0) {
      std::fprintf(stderr, "sabci: --quit-after: '%s' is not a number of seconds\n", qPrintable(cli.value(quit_opt)));
      return 2;
    }
    QTimer::singleShot(static_cast<int>(seconds * 1000), &app, [&] { app.exit(saveScreenshots() ? 0 : 1); });
  } else if (!shot.isEmpty()) {
    QObject::connect(&app, &QApplication::aboutToQuit, [&] { saveScreenshots(); });
  }
  return app.exec();
}
