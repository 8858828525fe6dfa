#include "sabci/eeg/file_playback.hpp"

#include <algorithm>
#include <cmath>

namespace sabci::eeg {

FilePlayback::FilePlayback(Recording recording, Pacing pacing, double block_s)
    : rec_(std::move(recording)), pacing_(pacing), block_s_(block_s) {
  std::stable_sort(rec_.events.begin(), rec_.events.end(),
                   [](const EegEvent& a, const EegEvent& b) { return a.sample < b.sample; });
}

Result<std::unique_ptr<FilePlayback>> FilePlayback::open(const std::filesystem::path& file, Pacing pacing) {
  auto r = loadRecording(file);
  if (!r) return r.error();
  return std::make_unique<FilePlayback>(std::move(r.value()), pacing);
}

Status FilePlayback::start(time::Nanos now) {
  t0_ = now;
  running_ = true;
  return {};
}

Result<std::size_t> FilePlayback::read(time::Nanos now, EegChunk& out) {
  if (!running_) return makeError(ErrorCode::kRefused, "playback not started");
  const double fs = rec_.info.sampling_rate_hz;
  std::int64_t due;
  if (pacing_ == Pacing::kRealTime) {
    due = static_cast<std::int64_t>(std::floor(time::toSeconds(now - t0_) * fs + 1e-9)) + 1;
  } else {
    due = next_ + std::max<std::int64_t>(1, static_cast<std::int64_t>(block_s_ * fs));
  }
  due = std::min(due, rec_.samples);
  if (due <= next_) return std::size_t{0};
  const std::size_t nc = rec_.info.channelCount();
  if (out.data.empty()) {
    out.first_index = next_;
    out.first_time_s = time::toSeconds(t0_) + next_ / fs;
    out.channels = nc;
  }
  out.data.insert(out.data.end(), rec_.data.begin() + next_ * static_cast<std::int64_t>(nc),
                  rec_.data.begin() + due * static_cast<std::int64_t>(nc));
  const auto n = static_cast<std::size_t>(due - next_);
  next_ = due;
  return n;
}

std::vector<EegEvent> FilePlayback::takeEvents() {
  std::vector<EegEvent> out;
  while (next_event_ < rec_.events.size() && rec_.events[next_event_].sample < next_) {
    EegEvent e = rec_.events[next_event_++];
    e.onset_s += time::toSeconds(t0_);  // onto the session clock
    out.push_back(e);
  }
  return out;
}

}  // namespace sabci::eeg
