#include "sabci/ui/eeg_quality_view.hpp"

#include <QGridLayout>
#include <QLabel>

namespace sabci::ui {

EegQualityView::EegQualityView(QWidget* parent) : QWidget(parent), grid_(new QGridLayout(this)) {
  grid_->setContentsMargins(0, 0, 0, 0);
  grid_->setSpacing(2);
}

void EegQualityView::showQuality(const std::vector<std::string>& labels, const std::vector<eeg::ChannelQuality>& q) {
  q_ = q;
  if (cells_.size() != labels.size()) {
    for (auto* c : cells_) delete c;
    cells_.clear();
    for (std::size_t i = 0; i < labels.size(); ++i) {
      auto* l = new QLabel(QString::fromStdString(labels[i]));
      l->setAlignment(Qt::AlignCenter);
      l->setMinimumWidth(34);
      grid_->addWidget(l, static_cast<int>(i / 10), static_cast<int>(i % 10));
      cells_.push_back(l);
    }
  }
  for (std::size_t i = 0; i < cells_.size() && i < q.size(); ++i) {
    const QString bg = q[i].quality == eeg::Quality::kGood   ? "#2ea043"
                       : q[i].quality == eeg::Quality::kFair ? "#e6a000"
                                                             : "#d22828";
    cells_[i]->setStyleSheet(
        QString("background:%1;color:white;border-radius:3px;padding:1px 2px;font-size:9pt").arg(bg));
    cells_[i]->setToolTip(tip(static_cast<int>(i)));
  }
}

QString EegQualityView::tip(int c) const {
  if (c < 0 || c >= static_cast<int>(q_.size())) return {};
  const auto& q = q_[static_cast<std::size_t>(c)];
  return tr("%1: RMS %2 µV, line noise %3 µV%4")
      .arg(QString::fromStdString(eeg::qualityName(q.quality)))
      .arg(q.rms_uv, 0, 'f', 1)
      .arg(q.line_uv, 0, 'f', 2)
      .arg(q.reason.empty() ? QString() : " (" + QString::fromStdString(q.reason) + ")");
}

int EegQualityView::count(eeg::Quality k) const {
  int n = 0;
  for (const auto& q : q_) n += q.quality == k;
  return n;
}

}  // namespace sabci::ui
