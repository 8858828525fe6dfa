// sabci-cli eeg info (CLI.md, "EEG, training, sessions").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "sabci/common/format.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/eeg/montage.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/eeg/signal_quality.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/study/montage_check.hpp"
#include "interrupt_watcher.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

json eventsJson(const std::map<std::string, int>& counts) {
  json events = json::object();
  for (const auto& [label, n] : counts) events[label] = n;
  return events;
}

void printOne(const eeg::Recording& r) {
  std::printf("%s: %s, %zu channels at %s Hz, %lld samples (%.1f s)\n", r.file.filename().c_str(), r.format.c_str(),
              r.info.channelCount(), decimal(r.info.sampling_rate_hz).c_str(), static_cast<long long>(r.samples),
              r.durationS());
  std::string labels;
  for (const auto& l : r.info.labels) labels += (labels.empty() ? "" : " ") + l;
  std::printf("channels: %s\n", labels.c_str());
  for (const auto& [label, n] : r.eventCounts()) std::printf("  %-20s %d\n", label.c_str(), n);
}

// A recorded session folder (CLI.md: INPUT is a recording or a session folder): every run's
// recording, and the keys of one recording summed over them (the channels and rate of the first;
// a run whose channels or rate differ is named).
int runFolder(const Args& a, const std::string& input) {
  auto files = eeg::expandInputs({input});
  if (!files) return fail(a, files.error());
  json runs = json::array();
  std::map<std::string, int> events;
  std::int64_t samples = 0;
  double duration = 0;
  std::optional<eeg::StreamInfo> first;
  std::vector<std::string> differing;
  for (const auto& f : *files) {
    auto rec = eeg::loadRecording(f);
    if (!rec) return fail(a, rec.error());
    const eeg::Recording& r = *rec;
    if (!first) first = r.info;
    if (r.info.labels != first->labels || r.info.sampling_rate_hz != first->sampling_rate_hz)
      differing.push_back(eeg::runLabel(f));
    for (const auto& [label, n] : r.eventCounts()) events[label] += n;
    samples += r.samples;
    duration += r.durationS();
    runs.push_back({{"file", r.file.string()},
                    {"run", eeg::runLabel(f)},
                    {"format", r.format},
                    {"channels", r.info.labels},
                    {"sampling_rate_hz", r.info.sampling_rate_hz},
                    {"n_samples", r.samples},
                    {"duration_s", r.durationS()},
                    {"events", eventsJson(r.eventCounts())}});
    if (!a.json()) printOne(r);
  }
  if (a.json()) {
    std::cout << json{{"file", input},
                      {"format", "session folder"},
                      {"channels", first->labels},
                      {"sampling_rate_hz", first->sampling_rate_hz},
                      {"n_samples", samples},
                      {"duration_s", duration},
                      {"events", eventsJson(events)},
                      {"runs", runs},
                      {"runs_differing", differing}}
                     .dump(2)
              << "\n";
    return kOk;
  }
  std::printf("%s: %zu runs, %lld samples (%.1f s) in all%s\n", input.c_str(), files->size(),
              static_cast<long long>(samples), duration,
              differing.empty() ? "" : ("; channels or rate differ in " + std::to_string(differing.size()) + " runs").c_str());
  return kOk;
}

int runInfo(const Args& a) {
  const std::string input = a.positional()[0];
  if (std::filesystem::is_directory(input)) return runFolder(a, input);
  auto rec = eeg::loadRecording(input);
  if (!rec) return fail(a, rec.error());
  const eeg::Recording& r = rec.value();
  if (a.json()) {
    std::cout << json{{"file", r.file.string()},
                      {"format", r.format},
                      {"channels", r.info.labels},
                      {"sampling_rate_hz", r.info.sampling_rate_hz},
                      {"n_samples", r.samples},
                      {"duration_s", r.durationS()},
                      {"events", eventsJson(r.eventCounts())}}
                     .dump(2)
              << "\n";
    return kOk;
  }
  printOne(r);
  return kOk;
}

// The montage's go/no-go as text or JSON (eeg::checkChannels): per channel its kind, quality,
// RMS, mains and why; the summary last.
int printCheck(const Args& a, const std::vector<std::string>& labels, const eeg::QualityCheck& check, json head) {
  if (a.json()) {
    json channels = json::array();
    for (std::size_t c = 0; c < labels.size(); ++c) {
      const auto& q = check.channels[c];
      channels.push_back({{"channel", labels[c]},
                          {"type", eeg::montage::kindName(eeg::montage::kindOf(labels[c]))},
                          {"quality", eeg::qualityName(q.quality)},
                          {"rms_uv", q.rms_uv},
                          {"line_uv", q.line_uv},
                          {"reason", q.reason.empty() ? json(nullptr) : json(q.reason)}});
    }
    head["go"] = check.go;
    head["summary"] = check.summary;
    head["channels"] = channels;
    std::cout << head.dump(2) << "\n";
    return kOk;
  }
  for (std::size_t c = 0; c < labels.size(); ++c) {
    const auto& q = check.channels[c];
    std::printf("%-8s %-4s %-5s RMS %6.1f uV, line %5.2f uV%s%s\n", labels[c].substr(0, 8).c_str(),
                eeg::montage::kindName(eeg::montage::kindOf(labels[c])), eeg::qualityName(q.quality), q.rms_uv,
                q.line_uv, q.reason.empty() ? "" : ": ", q.reason.c_str());
  }
  std::printf("%s\n", check.summary.c_str());
  return kOk;
}

const Option kMainsOption{"mains", "HZ", "50 or 60 (default 60, the paper's lab)", Check::kNumber};

double mainsOption(const Args& a) {
  const double mains = a.number("mains", 60);
  if (mains != 50 && mains != 60) throw UsageError("--mains: 50 or 60");
  return mains;
}

// A recording made before the session (a minute of rest, say): a window of it judged.
int runQuality(const Args& a) {
  const double from_s = a.number("from", 0), seconds = a.number("seconds", 10);
  if (!(from_s >= 0) || !(seconds > 0 && seconds <= 3600)) throw UsageError("--from >= 0, --seconds in (0, 3600]");
  const double mains = mainsOption(a);
  auto rec = eeg::loadRecording(a.positional()[0]);
  if (!rec) return fail(a, rec.error());
  const eeg::Recording& r = rec.value();
  const double fs = r.info.sampling_rate_hz;
  const auto first = static_cast<std::int64_t>(from_s * fs);
  const auto n = std::min<std::int64_t>(static_cast<std::int64_t>(seconds * fs), r.samples - first);
  if (n < 10) return fail(a, kUsage, r.file.string() + ": fewer than 10 samples from " + decimal(from_s) + " s");
  const std::size_t nc = r.info.channelCount();
  const auto check = eeg::checkChannels(r.info.labels, r.data.data() + static_cast<std::size_t>(first) * nc,
                                        static_cast<std::size_t>(n), fs, mains);
  return printCheck(a, r.info.labels, check,
                    {{"file", r.file.string()}, {"from_s", from_s}, {"seconds", static_cast<double>(n) / fs}});
}

// The rig's EEG, live, before the session: study::MontageCheck (the console's File > Check the montage).
int runCheck(const Args& a) {
  study::MontageCheckConfig c;
  c.rig = rig::loadRig(a.get("rig") ? std::filesystem::path(*a.get("rig")) : paths::defaultRig());
  c.seconds = a.number("seconds", 10);
  if (!(c.seconds >= 1 && c.seconds <= 600)) throw UsageError("--seconds: 1 to 600");
  c.mains_hz = mainsOption(a);
  c.sim_profile = a.get("sim-profile", "");
  c.seed = static_cast<std::uint64_t>(a.number("seed", 1));
  auto job = study::MontageCheck::open(c);
  if (!job) return fail(a, job.error());
  Result<study::MontageCheckOutcome> out = makeError(ErrorCode::kAborted, "not run");
  {
    InterruptWatcher watcher(**job, "eeg check");
    out = (*job)->start();
  }
  if (!out) return fail(a, out.error());
  return printCheck(a, out->labels, out->check, {{"source", out->source}, {"seconds", out->seconds}});
}

}  // namespace

Command eegCommands() {
  Command info;
  info.name = "info";
  info.summary = "channels, rate, duration and event counts of a recording";
  info.usage = "INPUT [--json]   (EDF, EDF+, BDF, GDF, BCI2000 .dat, XDF, or a recorded session folder)";
  info.options = {{"json", "", "JSON output"}};
  info.minPositional = info.maxPositional = 1;
  info.positionalInputs = true;
  info.run = runInfo;
  Command quality;
  quality.name = "quality";
  quality.summary = "the montage's go/no-go over a window: flat, railing, line noise, RMS against the montage (EOG as EOG)";
  quality.usage = "RECORDING [--from S] [--seconds 10] [--mains 60] [--json]";
  quality.options = {{"from", "S", "start of the window, seconds into the recording (default 0)", Check::kNumber},
                     {"seconds", "S", "the window's length (default 10)", Check::kNumber},
                     kMainsOption,
                     {"json", "", "JSON output"}};
  quality.minPositional = quality.maxPositional = 1;
  quality.positionalInputs = true;
  quality.run = runQuality;
  Command check;
  check.name = "check";
  check.summary = "the rig's EEG, live: the montage's go/no-go over the next seconds, before a session";
  check.usage = "[--rig R.yaml] [--seconds 10] [--mains 60] [--sim-profile NAME] [--seed S] [--json]";
  check.options = {{"rig", "R.yaml", "the rig whose EEG source and montage are checked (default: the simulated rig)", Check::kInput},
                   {"seconds", "S", "of EEG read and judged (default 10)", Check::kNumber},
                   kMainsOption,
                   {"sim-profile", "NAME", "a simulated source's participant (default: the rig's)"},
                   {"seed", "S", "a simulated source's seed (default 1)", Check::kCount},
                   {"json", "", "JSON output"}};
  check.minPositional = check.maxPositional = 0;
  check.run = runCheck;
  Command c;
  c.name = "eeg";
  c.summary = "EEG recordings";
  c.subcommands = {info, quality, check};
  return c;
}

}  // namespace sabci::cli
