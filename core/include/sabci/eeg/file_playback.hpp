#pragma once
// A recording played back as an EEG source, paced by the clock (real time) or as fast as the
// consumer reads (each read gives the next block).
#include "sabci/eeg/recording.hpp"

namespace sabci::eeg {

class FilePlayback final : public EegSource {
 public:
  enum class Pacing { kRealTime, kAsFastAsPossible };
  FilePlayback(Recording recording, Pacing pacing, double block_s = 1.0);
  static Result<std::unique_ptr<FilePlayback>> open(const std::filesystem::path& file, Pacing pacing);

  const StreamInfo& info() const override { return rec_.info; }
  Status start(time::Nanos now) override;
  void stop() override { running_ = false; }
  Result<std::size_t> read(time::Nanos now, EegChunk& out) override;
  std::vector<EegEvent> takeEvents() override;
  bool finished() const { return next_ >= rec_.samples; }
  const Recording& recording() const { return rec_; }

 private:
  Recording rec_;
  Pacing pacing_;
  double block_s_;
  bool running_ = false;
  time::Nanos t0_{0};
  std::int64_t next_ = 0;
  std::size_t next_event_ = 0;
};

}  // namespace sabci::eeg
