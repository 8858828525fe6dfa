#pragma once
// The session log: every sabci::log record, from any thread, appended on the GUI thread.
#include <QPlainTextEdit>

#include "sabci/common/log.hpp"

namespace sabci::ui {

class LogView : public QPlainTextEdit {
  Q_OBJECT
 public:
  explicit LogView(QWidget* parent = nullptr);
  ~LogView() override;

 private:
  void append(int level, const QString& line);
  log::SinkId sink_ = 0;
};

}  // namespace sabci::ui
