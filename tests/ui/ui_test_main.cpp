// GUI test main: offscreen platform, test-mode settings, one QApplication for all tests.
// SABCI_TEST_SCREEN=WIDTHxHEIGHT gives the offscreen platform one screen of that size (the
// layout tests run at 1366 x 768 and 1920 x 1080); without it, the platform's default.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QStandardPaths>

int main(int argc, char** argv) {
  const QByteArray screen = qgetenv("SABCI_TEST_SCREEN");
  QByteArray platform = "offscreen";
  if (!screen.isEmpty()) {
    const QList<QByteArray> wh = screen.split('x');
    if (wh.size() != 2 || wh[0].toInt() <= 0 || wh[1].toInt() <= 0) {
      std::fprintf(stderr, "SABCI_TEST_SCREEN: '%s' is not WIDTHxHEIGHT\n", screen.constData());
      return 2;
    }
    const QString file = QDir::tempPath() + "/sabci-offscreen-" + QString::fromLatin1(screen) + ".json";
    QFile f(file);
    if (!f.open(QIODevice::WriteOnly)) return 2;
    f.write("{\"screens\": [{\"name\": \"test\", \"x\": 0, \"y\": 0, \"width\": " + wh[0] + ", \"height\": " + wh[1] +
            ", \"logicalDpi\": 96, \"logicalBaseDpi\": 96, \"dpr\": 1}]}\n");
    f.close();
    platform += ":configfile=" + file.toLocal8Bit();
  }
  qputenv("QT_QPA_PLATFORM", platform);
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
