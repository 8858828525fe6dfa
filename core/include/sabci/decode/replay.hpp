#pragma once
// A recording replayed through the online decoder, the code a live session runs (`sabci-cli
// decode`): the samples go in as chunks of `chunk` samples (any size: the decoder works sample by
// sample), and each cue event opens a classification epoch [onset, onset + duration) exactly as
// the session engine opens it (sample = round(t x fs), protocol/session_engine.cpp), so a recorded
// run's decisions come out again.
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/common/vocabulary.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/recording.hpp"

namespace sabci::decode {

struct ReplayedEpoch {
  int trial = 0;  // 1 = the first cue of the recording
  double onset_s = 0;
  Cue cue;
  std::int64_t first_sample = 0, end_sample = 0;
  OnlineDecision decision;
};

// Every event whose label `map` names (label -> LHIM | RHIM | REST | IMAGINE) is a cue; its epoch
// lasts the event's duration, or `epoch_s` where the file gives none. Epochs that overlap the
// one before or run past the recording's end are left out.
Result<std::vector<ReplayedEpoch>> replay(const eeg::Recording& recording, OnlineDecoder decoder, const EventMap& map,
                                          double epoch_s = 4.0, std::size_t chunk = 40);

}  // namespace sabci::decode
