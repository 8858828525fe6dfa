#pragma once
// The EEG scope: every channel scrolling (newest at the right), with an adjustable scale
// (µV per channel spacing) and time base, an optional display filter (the acquisition chain of
// core/dsp: 1-100 Hz band-pass and mains notch, here 1-40 Hz for reading), and the session's
// event markers drawn on the traces. Samples are kept in a ring of the longest time base, so
// none is lost between redraws; the redraw runs at most 30 times a second, and only when
// something changed. A column of pixels shows the min..max of its samples.
#include <QWidget>
#include <deque>
#include <vector>

#include "sabci/dsp/iir.hpp"
#include "sabci/eeg/eeg_source.hpp"

namespace sabci::ui {

class EegScope : public QWidget {
  Q_OBJECT
 public:
  explicit EegScope(QWidget* parent = nullptr);
  void setStream(const std::vector<std::string>& labels, double fs);
  void append(const eeg::EegChunk& chunk);
  // An event at `sample` (stream index).
  void addMarker(std::int64_t sample, const QString& label);
  void setScaleUv(double uv_per_channel);
  void setTimeBaseS(double seconds);
  void setFiltered(bool on);
  double scaleUv() const { return scale_uv_; }
  double timeBaseS() const { return time_base_s_; }
  bool filtered() const { return filtered_; }

  std::int64_t samplesReceived() const { return received_; }  // every sample appended so far
  std::int64_t samplesStored() const { return stored_; }      // samples held in the ring (<= capacity)
  std::int64_t lastIndex() const { return next_index_ - 1; }  // stream index of the newest sample
  int framesDrawn() const { return frames_; }
  // The last `n` raw samples of channel `c` (oldest first), for signal quality.
  std::vector<float> recent(std::size_t c, std::size_t n) const;
  std::size_t channels() const { return labels_.size(); }
  double rate() const { return fs_; }
  static constexpr double kMaxTimeBaseS = 30.0;

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  void repaintIfDirty();
  std::vector<std::string> labels_;
  double fs_ = 1000;
  std::size_t capacity_ = 0;
  std::vector<float> raw_, shown_;  // ring, sample-major
  std::int64_t next_index_ = 0;     // stream index of the next sample to arrive
  std::int64_t received_ = 0, stored_ = 0;
  dsp::SosFilter filter_;
  double scale_uv_ = 100, time_base_s_ = 10;
  bool filtered_ = true, dirty_ = false;
  int frames_ = 0;
  struct Marker {
    std::int64_t sample;
    QString label;
  };
  std::deque<Marker> markers_;
  std::vector<QLineF> lines_;  // reused between frames
};

}  // namespace sabci::ui
