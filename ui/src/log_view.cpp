#include "sabci/ui/log_view.hpp"

#include <QPointer>

namespace sabci::ui {

LogView::LogView(QWidget* parent) : QPlainTextEdit(parent) {
  setReadOnly(true);
  setMaximumBlockCount(5000);
  QFont mono("monospace");
  mono.setStyleHint(QFont::Monospace);
  setFont(mono);
  QPointer<LogView> self(this);
  sink_ = log::addSink([self](const log::Record& r) {
    const QString line = QString::fromStdString(log::format(r));
    const int level = static_cast<int>(r.level);
    // Called on any thread with the log lock held: hand over to the GUI thread.
    QMetaObject::invokeMethod(
        self.data(),
        [self, level, line] {
          if (self) self->append(level, line);
        },
        Qt::QueuedConnection);
  });
}

LogView::~LogView() { log::removeSink(sink_); }

void LogView::append(int level, const QString& line) {
  const char* colour = level >= static_cast<int>(log::Level::kError)  ? "#c62828"
                       : level >= static_cast<int>(log::Level::kWarn) ? "#ef6c00"
                                                                      : "#37474f";
  appendHtml(QString("<span style='color:%1'>%2</span>").arg(colour, line.toHtmlEscaped()));
}

}  // namespace sabci::ui
