#pragma once
// A recording file read whole: EDF, EDF+, BDF, GDF and BCI2000 .dat through libbiosig, with
// events: EDF+ annotations, the GDF event table (labelled by code, e.g. "769"), and BCI2000
// states (each StimulusCode onset gives "StimulusCode=<k>" and "StimulusType=<0|1>").
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/eeg/eeg_source.hpp"

namespace sabci::eeg {

struct Recording {
  std::filesystem::path file;
  std::string format;             // "EDF+", "GDF", "BCI2000", ...
  StreamInfo info;                // labels normalised
  std::vector<std::string> raw_labels;
  std::int64_t samples = 0;
  std::vector<float> data;        // sample-major, µV
  std::vector<EegEvent> events;   // onset_s from the start of the recording
  double durationS() const { return info.sampling_rate_hz > 0 ? samples / info.sampling_rate_hz : 0; }
  std::map<std::string, int> eventCounts() const;
  float at(std::int64_t sample, std::size_t channel) const { return data[sample * info.channelCount() + channel]; }
};

// A BIDS recording whose file holds no events takes them from its `_events.tsv`
// (bidsEventsFile), as other BIDS-EEG datasets keep them.
Result<Recording> loadRecording(const std::filesystem::path& file);

// The events.tsv beside a BIDS recording (<name>_eeg.edf -> <name>_events.tsv; empty when the
// name is not a BIDS recording's).
std::filesystem::path bidsEventsFile(const std::filesystem::path& recording);
// A BIDS `_events.tsv`: onset and duration (n/a allowed) in seconds, the label from `trial_type`
// (else `value`); rows labelled n/a skipped; at most 64 MiB and a million rows. Errors name
// file:line: field.
Result<std::vector<EegEvent>> readBidsEvents(const std::filesystem::path& tsv, double fs);
// The same from the file's text, `name` naming it in errors (a fuzz harness feeds it bytes).
Result<std::vector<EegEvent>> parseBidsEvents(std::string_view text, const std::string& name, double fs);

// Which runs of a folder to take: BIDS task labels ("training") or task and run
// ("goalcued_run-1"); empty: every run. A file given by name is always taken.
struct RunSelection {
  std::vector<std::string> runs;
  bool all() const { return runs.empty(); }
  bool takes(const std::filesystem::path& file) const;  // by its `_task-T_run-N_` entities
  std::string text() const;                             // "training", "goalcued, training_run-2", "all"
};
// Parses "--runs" (a comma-separated list, or "all"); a bad label is an error.
Result<RunSelection> parseRunSelection(const std::string& text);
// "task_run-N" of a BIDS recording's name ("training_run-1"), or its file name.
std::string runLabel(const std::filesystem::path& file);

// Recording files from command-line inputs: a file as given; a folder (a recorded session, a
// BIDS dataset) -> every *_eeg.bdf / *_eeg.edf in it that `select` takes, sorted. A folder with
// none is an error (naming the selection).
Result<std::vector<std::filesystem::path>> expandInputs(const std::vector<std::string>& inputs,
                                                        const RunSelection& select = {});

// BCI2000 .dat state vector (the format's own header; libbiosig gives the samples).
struct Bci2000Header {
  int header_len = 0, source_ch = 0, state_vector_len = 0;
  std::string data_format = "int16";
  struct State {
    std::string name;
    int length = 0, byte = 0, bit = 0;
  };
  std::vector<State> states;
  std::vector<std::string> channel_names;  // the ChannelNames parameter, if present
};
// The header of a BCI2000 .dat file (its first line's HeaderLen= SourceCh= StatevectorLen=
// DataFormat=, the State Vector Definition, ChannelNames). Everything is checked against the
// file: sizes in range, each state inside the state vector; kBadInput "file:line: field: ...".
Result<Bci2000Header> parseBci2000Header(std::string_view bytes, const std::string& name);
Result<Bci2000Header> readBci2000Header(const std::filesystem::path& file);
// Values of one state for every whole sample record after the header.
Result<std::vector<std::uint32_t>> bci2000State(std::string_view bytes, const Bci2000Header& h, const std::string& state);
Result<std::vector<std::uint32_t>> readBci2000State(const std::filesystem::path& file, const Bci2000Header& h,
                                                    const std::string& state);
constexpr int kMaxBci2000HeaderBytes = 16 << 20, kMaxBci2000Channels = 4096, kMaxBci2000StateVector = 4096;

}  // namespace sabci::eeg
