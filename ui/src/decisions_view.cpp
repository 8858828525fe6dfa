#include "sabci/ui/decisions_view.hpp"

#include "vocabulary_text.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace sabci::ui {

VoteBars::VoteBars(QWidget* parent) : QWidget(parent) { setMinimumHeight(90); }

void VoteBars::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::white);
  if (d_.pairs.empty()) {
    p.setPen(Qt::gray);
    p.drawText(rect(), Qt::AlignCenter, tr("Sub-epoch votes of each pairwise classifier appear here"));
    return;
  }
  const int n = static_cast<int>(d_.pairs.size());
  const double row = (height() - 22.0) / n;
  const double left = 110, right = 110, w = width() - left - right;
  p.setPen(Qt::black);
  p.drawText(QRectF(0, height() - 20, width(), 20), Qt::AlignCenter,
             tr("trial %1: cue %2 -> decision %3")
                 .arg(d_.trial)
                 .arg(d_.intent ? nameText(d_.cue) + " / intent " + nameText(*d_.intent) : nameText(d_.cue))
                 .arg(nameText(d_.decision)));
  for (int i = 0; i < n; ++i) {
    const auto& pr = d_.pairs[static_cast<std::size_t>(i)];
    const double y = i * row + 3, h = row - 6;
    const double frac_b = pr.sub_epochs ? double(pr.votes_b) / pr.sub_epochs : 0.0;
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(90, 140, 220));
    p.drawRect(QRectF(left, y, w * (1 - frac_b), h));
    p.setBrush(QColor(230, 140, 60));
    p.drawRect(QRectF(left + w * (1 - frac_b), y, w * frac_b, h));
    p.setPen(QPen(Qt::black, 1, Qt::DashLine));
    p.drawLine(QPointF(left + w / 2, y), QPointF(left + w / 2, y + h));
    p.setPen(Qt::black);
    const bool a_won = pr.winner == pr.a;
    QFont f = font();
    f.setBold(a_won);
    p.setFont(f);
    p.drawText(QRectF(0, y, left - 6, h), Qt::AlignRight | Qt::AlignVCenter,
               QString("%1 %2").arg(nameText(pr.a)).arg(pr.sub_epochs - pr.votes_b));
    f.setBold(!a_won);
    p.setFont(f);
    p.drawText(QRectF(left + w + 6, y, right - 6, h), Qt::AlignLeft | Qt::AlignVCenter,
               QString("%1 %2").arg(pr.votes_b).arg(nameText(pr.b)));
  }
}

DecisionsView::DecisionsView(QWidget* parent)
    : QWidget(parent),
      table_(new QTableWidget(0, 7)),
      bars_(new VoteBars),
      prompt_(new QWidget),
      prompt_label_(new QLabel) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  table_->setHorizontalHeaderLabels({tr("trial"), tr("cue"), tr("intent"), tr("decision"),
                                     tr("pairwise votes (sub-epochs)"), tr("result"), tr("robot")});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  v->addWidget(table_, 1);
  v->addWidget(bars_);
  auto* h = new QHBoxLayout(prompt_);
  prompt_label_->setStyleSheet("font-weight: bold; color: #b35c00");
  h->addWidget(prompt_label_, 1);
  for (const MiClass c : kMiClasses) {
    const QString cls = nameText(c);
    auto* b = new QPushButton(cls);
    b->setObjectName("intent_" + cls);
    h->addWidget(b);
    connect(b, &QPushButton::clicked, this, [this, cls] {
      if (!asking_) return;
      asking_ = false;
      prompt_->hide();
      emit intentGiven(cls);
    });
  }
  prompt_->hide();
  v->addWidget(prompt_);
}

void DecisionsView::clear() {
  table_->setRowCount(0);
  bars_->setDecision({});
}

void DecisionsView::addDecision(const protocol::TrialDecision& d) {
  const int r = table_->rowCount();
  table_->insertRow(r);
  QStringList votes;
  for (const auto& p : d.pairs)
    votes << QString("%1|%2 %3:%4→%5")
                 .arg(nameText(p.a), nameText(p.b))
                 .arg(p.sub_epochs - p.votes_b)
                 .arg(p.votes_b)
                 .arg(nameText(p.winner));
  // scored against the stated intent (uncued) or the cue; an uncued trial without an answer is not
  const std::optional<MiClass> truth = d.intent ? d.intent : d.cue.cls;
  const bool scored = truth.has_value();
  const bool hit = scored && d.decision == *truth;
  const QString result = !scored ? QString("—") : hit ? tr("hit") : tr("miss");
  // the artefact gate's rejection instead of votes; an adaptive decoder's change after the trial
  QString vote_text = d.rejected.empty() ? votes.join("  ") : tr("rejected: %1").arg(QString::fromStdString(d.rejected));
  if (!d.adapted.empty()) vote_text += tr("  · adapted");
  const QStringList cells{QString::number(d.trial),
                          nameText(d.cue),
                          d.intent ? nameText(*d.intent) : QString(),
                          nameText(d.decision),
                          vote_text,
                          result,
                          QString()};
  for (int c = 0; c < cells.size(); ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    if (c == 5 && scored) item->setForeground(hit ? QColor(0, 130, 0) : QColor(190, 0, 0));
    if (c == 4 && !d.adapted.empty()) item->setToolTip(QString::fromStdString(d.adapted));
    if (c == 4 && !d.rejected.empty()) item->setForeground(QColor(150, 90, 0));
    table_->setItem(r, c, item);
  }
  table_->scrollToBottom();
  bars_->setDecision(d);
}

void DecisionsView::addAction(const protocol::ActionReport& a) {
  for (int r = table_->rowCount() - 1; r >= 0; --r) {
    if (table_->item(r, 0)->text().toInt() != a.trial) continue;
    QString text = QString::fromStdString(protocol::text(a.task));
    if (!a.ok) text += " — " + QString::fromStdString(a.error);
    auto* item = new QTableWidgetItem(text);
    if (!a.ok) item->setForeground(QColor(190, 0, 0));
    table_->setItem(r, 6, item);
    return;
  }
}

void DecisionsView::askIntent(int trial) {
  asking_ = true;
  prompt_label_->setText(tr("Trial %1: which class did the participant intend?").arg(trial));
  prompt_->show();
}

int DecisionsView::rows() const { return table_->rowCount(); }
QString DecisionsView::cell(int row, int column) const {
  const auto* i = table_->item(row, column);
  return i ? i->text() : QString();
}

}  // namespace sabci::ui
