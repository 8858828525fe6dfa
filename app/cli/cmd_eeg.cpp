// sabci-cli eeg info (CLI.md, "EEG, training, sessions").
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "sabci/eeg/recording.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

int runInfo(const Args& a) {
  const std::string input = a.positional()[0];
  auto rec = eeg::loadRecording(input);
  if (!rec) {
    std::cerr << "eeg info: " << rec.error().message << "\n";
    return rec.error().code == ErrorCode::kBadInput ? kUsage : kRuntime;
  }
  const eeg::Recording& r = rec.value();
  json events = json::object();
  for (const auto& [label, n] : r.eventCounts()) events[label] = n;
  if (a.json()) {
    std::cout << json{{"file", r.file.string()},
                      {"format", r.format},
                      {"channels", r.info.labels},
                      {"sampling_rate_hz", r.info.sampling_rate_hz},
                      {"n_samples", r.samples},
                      {"duration_s", r.durationS()},
                      {"events", events}}
                     .dump(2)
              << "\n";
    return kOk;
  }
  std::printf("%s: %s, %zu channels at %g Hz, %lld samples (%.1f s)\n", r.file.filename().c_str(), r.format.c_str(),
              r.info.channelCount(), r.info.sampling_rate_hz, static_cast<long long>(r.samples), r.durationS());
  std::string labels;
  for (const auto& l : r.info.labels) labels += (labels.empty() ? "" : " ") + l;
  std::printf("channels: %s\n", labels.c_str());
  for (const auto& [label, n] : r.eventCounts()) std::printf("  %-20s %d\n", label.c_str(), n);
  return kOk;
}

}  // namespace

Command eegCommands() {
  Command info;
  info.name = "info";
  info.summary = "channels, rate, duration and event counts of a recording";
  info.usage = "INPUT [--json]   (EDF, EDF+, BDF, GDF, BCI2000 .dat)";
  info.options = {{"json", "", "JSON output"}};
  info.minPositional = info.maxPositional = 1;
  info.run = runInfo;
  Command c;
  c.name = "eeg";
  c.summary = "EEG recordings";
  c.subcommands = {info};
  return c;
}

}  // namespace sabci::cli
