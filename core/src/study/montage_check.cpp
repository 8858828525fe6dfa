#include "sabci/study/montage_check.hpp"

#include <algorithm>
#include <cmath>

#include "sabci/common/load_error.hpp"

namespace sabci::study {

Result<std::unique_ptr<MontageCheck>> MontageCheck::open(const MontageCheckConfig& c) {
  if (!(c.seconds >= 1 && c.seconds <= 600)) return makeError(ErrorCode::kBadInput, "the check reads 1 to 600 s of EEG");
  if (c.mains_hz != 50 && c.mains_hz != 60) return makeError(ErrorCode::kBadInput, "mains: 50 or 60 Hz");
  if (const auto why = station::Station::missing(c.rig.eeg)) return makeError(ErrorCode::kNotFound, *why);
  std::unique_ptr<MontageCheck> m(new MontageCheck(c));
  if (c.clock) {
    m->clock_ = c.clock;
  } else {
    m->own_clock_ = std::make_unique<time::SystemClock>();
    m->clock_ = m->own_clock_.get();
  }
  station::StationOptions o;
  o.seed = c.seed;
  o.sim_profile = c.sim_profile;
  o.need_robot = o.need_camera = false;
  try {
    auto s = station::Station::open(c.rig, *m->clock_, o);
    if (!s) return s.error();
    m->station_ = std::move(*s);
  } catch (const LoadError& e) {
    return makeError(ErrorCode::kBadInput, e.what());
  }
  if (!m->station_->hasEeg()) return makeError(ErrorCode::kNotFound, "the rig has no EEG source");
  m->progress_.total = static_cast<int>(std::ceil(c.seconds));
  m->progress_.step = "ready";
  return m;
}

MontageCheck::~MontageCheck() {
  if (station_ && station_->hasEeg()) station_->eeg().stop();
}

JobProgress MontageCheck::jobProgress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

Result<MontageCheckOutcome> MontageCheck::start() {
  if (started_.exchange(true)) return makeError(ErrorCode::kRefused, "the check has already been started");
  eeg::EegSource& eeg = station_->eeg();
  const eeg::StreamInfo info = eeg.info();
  const double fs = info.sampling_rate_hz;
  const std::size_t nc = info.channelCount();
  if (!(fs > 0) || nc == 0) return makeError(ErrorCode::kBadInput, "the EEG source has no channels or no rate");
  if (auto s = eeg.start(clock_->now()); !s) return s.error();
  // the last `seconds` of samples, bounded whatever the source delivers
  const auto keep = static_cast<std::size_t>(config_.seconds * fs);
  std::vector<float> window;
  window.reserve(keep * nc);
  const time::Nanos t0 = clock_->now();
  const time::Nanos step = time::fromSeconds(0.1);
  std::size_t read = 0;
  eeg::EegChunk chunk;
  while (!aborted_ && read < keep) {
    clock_->runUntil(clock_->now() + step);
    chunk = {};
    auto got = eeg.read(clock_->now(), chunk);
    if (!got) {
      eeg.stop();
      return got.error();
    }
    if (chunk.channels == nc) {
      window.insert(window.end(), chunk.data.begin(), chunk.data.end());
      read += chunk.samples();
      if (window.size() > keep * nc)
        window.erase(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(window.size() - keep * nc));
    }
    std::lock_guard lock(mutex_);
    progress_.done = std::min(progress_.total, static_cast<int>(time::toSeconds(clock_->now() - t0)));
    progress_.step = "reading the EEG: " + std::to_string(progress_.done) + " of " + std::to_string(progress_.total) + " s";
  }
  eeg.stop();
  const std::size_t samples = window.size() / nc;
  if (samples < static_cast<std::size_t>(fs))
    return makeError(aborted_ ? ErrorCode::kAborted : ErrorCode::kBadInput, "less than a second of EEG was read");
  MontageCheckOutcome out;
  out.labels = info.labels;
  out.seconds = static_cast<double>(samples) / fs;
  out.source = station_->eegDescription();
  out.check = eeg::checkChannels(info.labels, window.data(), samples, fs, config_.mains_hz);
  std::lock_guard lock(mutex_);
  progress_.done = progress_.total;
  progress_.step = out.check.go ? "go" : "no go";
  return out;
}

}  // namespace sabci::study
