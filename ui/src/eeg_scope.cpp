#include "sabci/ui/eeg_scope.hpp"

#include <QPainter>
#include <QTimer>
#include <algorithm>
#include <cmath>

namespace sabci::ui {

EegScope::EegScope(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(360, 200);
  auto* t = new QTimer(this);
  t->setInterval(33);  // <= 30 redraws per second
  connect(t, &QTimer::timeout, this, &EegScope::repaintIfDirty);
  t->start();
  setStream({}, 1000);
}

void EegScope::setStream(const std::vector<std::string>& labels, double fs) {
  labels_ = labels;
  fs_ = fs > 0 ? fs : 1000;
  capacity_ = static_cast<std::size_t>(kMaxTimeBaseS * fs_);
  raw_.assign(capacity_ * labels_.size(), 0.0f);
  shown_ = raw_;
  next_index_ = 0;
  received_ = stored_ = 0;
  markers_.clear();
  // for reading the traces: 1-40 Hz band-pass (Butterworth, order 2) and the mains notch
  filter_ =
      dsp::SosFilter(dsp::cascade(dsp::butterworth(2, dsp::FilterType::kBandPass, fs_, 1.0, std::min(40.0, fs_ / 2.5)),
                                  dsp::notch(fs_, 60.0)),
                     labels_.size());
  dirty_ = true;
}

void EegScope::append(const eeg::EegChunk& chunk) {
  const std::size_t nc = labels_.size();
  if (nc == 0 || chunk.channels != nc) return;
  const std::size_t n = chunk.samples();
  std::vector<float> f(chunk.data);
  filter_.process(f.data(), n);
  if (chunk.first_index != next_index_ && received_ > 0) {
    // a gap in the stream (or a new stream): the ring restarts at the chunk
    next_index_ = chunk.first_index;
  }
  if (received_ == 0) next_index_ = chunk.first_index;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t slot =
        static_cast<std::size_t>((next_index_ + static_cast<std::int64_t>(s)) % static_cast<std::int64_t>(capacity_));
    std::copy_n(chunk.data.data() + s * nc, nc, raw_.data() + slot * nc);
    std::copy_n(f.data() + s * nc, nc, shown_.data() + slot * nc);
  }
  next_index_ += static_cast<std::int64_t>(n);
  received_ += static_cast<std::int64_t>(n);
  stored_ = std::min<std::int64_t>(stored_ + static_cast<std::int64_t>(n), static_cast<std::int64_t>(capacity_));
  const std::int64_t oldest = next_index_ - static_cast<std::int64_t>(capacity_);
  while (!markers_.empty() && markers_.front().sample < oldest) markers_.pop_front();
  dirty_ = true;
}

void EegScope::addMarker(std::int64_t sample, const QString& label) {
  markers_.push_back({sample, label});
  dirty_ = true;
}

void EegScope::setScaleUv(double uv) {
  scale_uv_ = std::max(1.0, uv);
  dirty_ = true;
}
void EegScope::setTimeBaseS(double s) {
  time_base_s_ = std::clamp(s, 0.5, kMaxTimeBaseS);
  dirty_ = true;
}
void EegScope::setFiltered(bool on) {
  filtered_ = on;
  dirty_ = true;
}

std::vector<float> EegScope::recent(std::size_t c, std::size_t n) const {
  std::vector<float> out;
  const std::size_t nc = labels_.size();
  if (c >= nc) return out;
  n = std::min<std::size_t>(n, static_cast<std::size_t>(stored_));
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t idx = next_index_ - static_cast<std::int64_t>(n) + static_cast<std::int64_t>(k);
    out.push_back(raw_[static_cast<std::size_t>(idx % static_cast<std::int64_t>(capacity_)) * nc + c]);
  }
  return out;
}

void EegScope::repaintIfDirty() {
  if (dirty_ && isVisible()) update();
}

void EegScope::paintEvent(QPaintEvent*) {
  dirty_ = false;
  ++frames_;
  QPainter p(this);
  p.fillRect(rect(), QColor(252, 252, 250));
  const std::size_t nc = labels_.size();
  const int left = 44, right = 8, top = 18, bottom = 22;
  const QRect plot(left, top, std::max(1, width() - left - right), std::max(1, height() - top - bottom));
  p.setPen(QColor(120, 120, 120));
  QFont small = font();
  small.setPointSizeF(std::max(6.5, small.pointSizeF() - 1.5));
  p.setFont(small);
  const std::int64_t span = static_cast<std::int64_t>(time_base_s_ * fs_);
  const std::int64_t end = next_index_, begin = end - span;  // window [begin, end), newest at the right
  p.drawText(QRect(left, 0, plot.width(), top), Qt::AlignLeft | Qt::AlignVCenter,
             tr("%1 channels, %2 Hz, %3 µV/channel, %4 s%5")
                 .arg(nc)
                 .arg(fs_, 0, 'f', 0)
                 .arg(scale_uv_, 0, 'f', 0)
                 .arg(time_base_s_, 0, 'f', 1)
                 .arg(filtered_ ? tr(", 1-40 Hz + notch") : tr(", raw")));
  // seconds grid
  p.setPen(QColor(225, 225, 225));
  const double px_per_sample = static_cast<double>(plot.width()) / static_cast<double>(span);
  for (std::int64_t s = (begin / static_cast<std::int64_t>(fs_) + 1) * static_cast<std::int64_t>(fs_); s < end;
       s += static_cast<std::int64_t>(fs_)) {
    const double x = plot.left() + (s - begin) * px_per_sample;
    p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    p.drawText(QPointF(x + 2, plot.bottom() + 14), QString::number(s / fs_, 'f', 0) + " s");
  }
  if (nc == 0) {
    p.setPen(Qt::gray);
    p.drawText(plot, Qt::AlignCenter, tr("No EEG: start a run"));
    return;
  }
  const double row = static_cast<double>(plot.height()) / static_cast<double>(nc);
  const double px_per_uv = row / scale_uv_;
  const std::int64_t oldest = end - stored_;
  const std::vector<float>& buf = filtered_ ? shown_ : raw_;
  const auto cap = static_cast<std::int64_t>(capacity_);
  lines_.clear();
  lines_.reserve(static_cast<std::size_t>(plot.width()) * nc * 2);
  for (std::size_t c = 0; c < nc; ++c) {
    const double mid = plot.top() + row * (static_cast<double>(c) + 0.5);
    p.setPen(QColor(60, 60, 60));
    p.drawText(QRectF(0, mid - row / 2, left - 4, row), Qt::AlignRight | Qt::AlignVCenter,
               QString::fromStdString(labels_[c]));
    double prev_y = NAN;
    for (int x = 0; x < plot.width(); ++x) {
      std::int64_t s0 = begin + static_cast<std::int64_t>(std::floor(x / px_per_sample));
      std::int64_t s1 = begin + static_cast<std::int64_t>(std::floor((x + 1) / px_per_sample));
      s1 = std::max(s1, s0 + 1);
      s0 = std::max(s0, oldest);
      s1 = std::min(s1, end);
      if (s0 >= s1) continue;
      float lo = buf[static_cast<std::size_t>(s0 % cap) * nc + c], hi = lo;
      for (std::int64_t s = s0 + 1; s < s1; ++s) {
        const float v = buf[static_cast<std::size_t>(s % cap) * nc + c];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const double y_hi = std::clamp(mid - hi * px_per_uv, mid - row, mid + row);
      const double y_lo = std::clamp(mid - lo * px_per_uv, mid - row, mid + row);
      const double X = plot.left() + x;
      if (!std::isnan(prev_y)) lines_.emplace_back(X - 1, prev_y, X, (y_hi + y_lo) / 2);
      lines_.emplace_back(X, y_hi, X, y_lo + 0.5);
      prev_y = (y_hi + y_lo) / 2;
    }
  }
  p.setPen(QPen(QColor(20, 60, 160), 1));
  p.drawLines(lines_.data(), static_cast<int>(lines_.size()));
  // event markers
  for (const Marker& m : markers_) {
    if (m.sample < begin || m.sample >= end) continue;
    const double x = plot.left() + (m.sample - begin) * px_per_sample;
    p.setPen(QPen(QColor(200, 40, 40, 170), 1, Qt::DashLine));
    p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    p.setPen(QColor(170, 20, 20));
    p.drawText(QPointF(x + 2, plot.top() + 10), m.label);
  }
}

}  // namespace sabci::ui
