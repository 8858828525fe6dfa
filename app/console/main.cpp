// sabci: the experiment console (experimenter window + participant stimulus window).
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QIcon>
#include <QTabWidget>
#include <QTimer>
#include <cstdio>

#include "sabci/common/log.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/ui/camera_view.hpp"
#include "sabci/ui/colour_calibration_dialog.hpp"
#include "sabci/ui/experimenter_window.hpp"
#include "sabci/ui/participant_window.hpp"
#include "sabci/ui/results_view.hpp"
#include "sabci/ui/session_setup_form.hpp"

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
  const QCommandLineOption protocol_opt("protocol", "Protocol to select (a name in protocols/).", "NAME");
  const QCommandLineOption model_opt("model", "Model file for the runs.", "M.json");
  const QCommandLineOption out_opt("out", "Data folder (BIDS root) of the recordings.", "DIR");
  const QCommandLineOption participant_opt("participant", "Participant label.", "ID");
  const QCommandLineOption speed_opt("speed", "1 (real time), 2, 5, 10 (faster rehearsal) or max.", "SPEED");
  const QCommandLineOption start_opt("start", "Start the run at once.");
  const QCommandLineOption rehearse_opt(
      "rehearse",
      "Rehearse on the simulated rig: the goal-cued protocol with the simulated participant's model "
      "(resources/models/sim-default.json) at 2 x real time, started at once, recorded in a temporary "
      "folder (options given as well override these).");
  const QCommandLineOption analyse_opt("analyse",
                                       "Analyse the study in the data folder (--out) at once (Results view).");
  const QCommandLineOption quit_opt("quit-after", "Quit after SECONDS.", "SECONDS");
  const QCommandLineOption shot_opt("screenshot",
                                    "Before quitting, save the experimenter window to FILE.png and "
                                    "the participant window to FILE-participant.png.",
                                    "FILE.png");
  const QCommandLineOption views_opt("views",
                                     "Before quitting, also save each view (live, camera, robot, ...) "
                                     "as DIR/view-NAME.png.",
                                     "DIR");
  cli.addOptions({rig_opt, protocol_opt, model_opt, out_opt, participant_opt, speed_opt, start_opt, rehearse_opt,
                  analyse_opt, quit_opt, shot_opt, views_opt});
  cli.process(app);

  const QString rig =
      cli.isSet(rig_opt) ? cli.value(rig_opt) : QString::fromStdString(sabci::paths::defaultRig().string());
  sabci::ui::ExperimenterWindow experimenter;
  experimenter.setQuiet(cli.isSet(quit_opt));
  sabci::ui::ParticipantWindow& participant = *experimenter.participant();
  auto* form = experimenter.setupForm();
  const bool rehearse = cli.isSet(rehearse_opt);
  if (rehearse) {
    form->selectProtocol("goal-cued");
    form->setModelPath(QString::fromStdString((sabci::paths::resourcesDir() / "models" / "sim-default.json").string()));
    form->setDataRoot(QDir::tempPath() + "/sabci-rehearsal");
    form->setRate(2.0);
  }
  if (cli.isSet(protocol_opt)) {
    // A protocol's name, or a protocol file (checked when the run starts, as one opened from the menu)
    const QString p = cli.value(protocol_opt);
    if (p.endsWith(".yaml") || p.contains('/')) {
      if (!QFileInfo(p).isFile()) {
        std::fprintf(stderr, "sabci: --protocol: %s: no such file\n", qPrintable(p));
        return 2;  // a missing input file is a usage error, as in sabci-cli (CLI.md)
      }
      form->addProtocolFile(QFileInfo(p).absoluteFilePath());
    } else if (!form->selectProtocol(p)) {
      std::fprintf(stderr, "sabci: --protocol: no protocol '%s' (known: %s)\n", qPrintable(p),
                   qPrintable(form->protocolNames().join(", ")));
      return 2;
    }
  }
  if (cli.isSet(model_opt)) {
    if (!QFileInfo(cli.value(model_opt)).isFile()) {
      std::fprintf(stderr, "sabci: --model: %s: no such file\n", qPrintable(cli.value(model_opt)));
      return 2;
    }
    form->setModelPath(QFileInfo(cli.value(model_opt)).absoluteFilePath());
  }
  if (cli.isSet(out_opt)) form->setDataRoot(QFileInfo(cli.value(out_opt)).absoluteFilePath());
  if (cli.isSet(participant_opt)) form->setParticipant(cli.value(participant_opt));
  if (cli.isSet(speed_opt)) {
    const QString s = cli.value(speed_opt);
    bool ok = false;
    const double rate = s == "max" ? 0.0 : s.toDouble(&ok);
    if ((s != "max" && !ok) || !form->setRate(rate)) {
      std::fprintf(stderr, "sabci: --speed: '%s' is not 1, 2, 5, 10 or max\n", qPrintable(s));
      return 2;
    }
  }
  experimenter.show();
  experimenter.loadRig(rig, cli.isSet(quit_opt));
  participant.showOnScreen(experimenter.rig() ? experimenter.rig()->participant_screen : 0);
  if (cli.isSet(analyse_opt)) {
    experimenter.results()->setRoot(form->dataRoot());
    experimenter.results()->analyse();
    experimenter.tabs()->setCurrentWidget(experimenter.results());
  }
  if (cli.isSet(start_opt) || rehearse) QTimer::singleShot(0, &experimenter, [&] { experimenter.startRun(); });

  const QString shot = cli.value(shot_opt), views = cli.value(views_opt);
  auto saveScreenshots = [&] {
    bool ok = true;
    if (!shot.isEmpty()) {
      const QFileInfo fi(shot);
      QDir().mkpath(fi.absolutePath());
      const QString second = fi.path() + "/" + fi.completeBaseName() + "-participant." +
                             (fi.suffix().isEmpty() ? QString("png") : fi.suffix());
      ok = experimenter.grab().save(shot) && participant.grab().save(second);
      if (!ok) std::fprintf(stderr, "sabci: could not write %s\n", qPrintable(shot));
    }
    if (!views.isEmpty()) {
      QDir().mkpath(views);
      for (const QString name : {"Live", "Camera", "Robot", "Scope", "Decisions", "Training", "Results"}) {
        QWidget* w = experimenter.view(name);
        if (!w) continue;
        const int tab = experimenter.tabs()->indexOf(w);
        if (tab >= 0) experimenter.tabs()->setCurrentIndex(tab);
        QApplication::processEvents();
        ok = w->grab().save(views + "/view-" + name.toLower() + ".png") && ok;
      }
      // the colour-calibration dialog on the last camera frame, with the cyan marker clicked
      const auto& snap = experimenter.camera()->last();
      if (!snap.raw.isNull() && experimenter.rig()) {
        sabci::ui::ColourCalibrationDialog d(snap.raw, QString::fromStdString(experimenter.rig()->file.string()));
        d.chooseColour("cyan");
        const auto m = snap.located.markers.find(sabci::vision::Colour::kCyan);
        if (m != snap.located.markers.end())
          d.addSample(static_cast<int>(m->second.centroid_px.x()), static_cast<int>(m->second.centroid_px.y()));
        d.show();
        QApplication::processEvents();
        ok = d.grab().save(views + "/colour-calibration.png") && ok;
      }
    }
    return ok;
  };
  if (cli.isSet(quit_opt)) {
    bool ok_number = false;
    const double seconds = cli.value(quit_opt).toDouble(&ok_number);
    if (!ok_number || seconds < 0) {
      std::fprintf(stderr, "sabci: --quit-after: '%s' is not a number of seconds\n", qPrintable(cli.value(quit_opt)));
      return 2;
    }
    QTimer::singleShot(static_cast<int>(seconds * 1000), &app, [&] {
      const bool ok = saveScreenshots();
      experimenter.abortRun();
      app.exit(ok ? 0 : 1);
    });
  } else if (!shot.isEmpty() || !views.isEmpty()) {
    QObject::connect(&app, &QApplication::aboutToQuit, [&] { saveScreenshots(); });
  }
  return app.exec();
}
