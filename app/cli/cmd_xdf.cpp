// sabci-cli xdf info (CLI.md, "EEG, training, sessions"): what an XDF file holds, read by
// sabci's own reader (eeg/xdf_file): every stream with its channels, rate, samples, time span
// and clock offsets; whether the file was cut short (a killed recording: `recover` finishes it).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "sabci/eeg/xdf_file.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

json streamJson(const eeg::XdfStream& s) {
  const double first = s.stamps.empty() ? 0 : s.stamps.front(), last = s.stamps.empty() ? 0 : s.stamps.back();
  json offsets = {{"count", s.clock_offsets.size()}};
  if (!s.clock_offsets.empty()) {
    double lo = s.clock_offsets.front().second, hi = lo, sum = 0;
    for (const auto& [t, v] : s.clock_offsets) lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
    offsets["mean_s"] = sum / static_cast<double>(s.clock_offsets.size());
    offsets["min_s"] = lo;
    offsets["max_s"] = hi;
    offsets["drift_s_per_s"] = s.offset_slope;
  }
  return {{"id", s.id},
          {"name", s.info.name},
          {"type", s.info.type},
          {"source_id", s.info.source_id},
          {"channel_count", s.info.channel_count},
          {"channel_format", std::string(lsl::formatName(s.info.format))},
          {"channels", s.info.channel_labels},
          {"nominal_srate", s.info.nominal_srate},
          {"n_samples", s.samples()},
          {"first_timestamp", first},
          {"last_timestamp", last},
          {"duration_s", last - first},
          {"measured_srate", s.samples() > 1 && last > first ? static_cast<double>(s.samples() - 1) / (last - first) : 0.0},
          {"footer", !s.footer_xml.empty()},
          {"clock_offsets", offsets}};
}

int runInfo(const Args& a) {
  auto x = eeg::readXdf(a.positional()[0]);
  if (!x) return fail(a, x.error());
  if (a.json()) {
    json streams = json::array();
    for (const auto& s : x->streams) streams.push_back(streamJson(s));
    std::cout << json{{"file", x->file.string()},
                      {"bytes", x->size},
                      {"chunks", x->chunks},
                      {"boundaries", x->boundaries},
                      {"cut", x->cut},
                      {"streams", streams}}
                     .dump(2)
              << "\n";
    return kOk;
  }
  std::printf("%s: %zu streams, %lld chunks, %lld boundaries%s\n", x->file.filename().c_str(), x->streams.size(),
              static_cast<long long>(x->chunks), static_cast<long long>(x->boundaries),
              x->cut ? " (cut short: sabci-cli recover finishes a sabci recording)" : "");
  for (const auto& s : x->streams) {
    const json j = streamJson(s);
    std::printf("  %u %-20s %-8s %3d x %-8s %8g Hz  %9lld samples  %9.2f s  %zu clock offsets%s\n", s.id,
                s.info.name.c_str(), s.info.type.c_str(), s.info.channel_count, lsl::formatName(s.info.format),
                s.info.nominal_srate, static_cast<long long>(s.samples()), j["duration_s"].get<double>(),
                s.clock_offsets.size(), s.footer_xml.empty() ? ", no footer" : "");
  }
  return kOk;
}

}  // namespace

Command xdfCommands() {
  Command info;
  info.name = "info";
  info.summary = "streams, channel counts, rates, durations and clock offsets of an XDF file";
  info.usage = "FILE.xdf [--json]";
  info.options = {{"json", "", "JSON output"}};
  info.minPositional = info.maxPositional = 1;
  info.positionalInputs = true;
  info.run = runInfo;
  Command c;
  c.name = "xdf";
  c.summary = "XDF recordings (LabRecorder's format; sabci records one per run in sourcedata/)";
  c.subcommands = {info};
  return c;
}

}  // namespace sabci::cli
