#pragma once
// Processes events until `cond` holds or `timeout_ms` passes (QTRY_* macros report to QTest, not
// to GoogleTest, so GUI tests wait with this).
#include <QElapsedTimer>
#include <QTest>
#include <functional>

inline bool waitFor(const std::function<bool()>& cond, int timeout_ms) {
  QElapsedTimer t;
  t.start();
  while (!cond()) {
    if (t.elapsed() > timeout_ms) return false;
    QTest::qWait(10);
  }
  return true;
}
