// sabci-cli lsl list | pull (CLI.md, "Lab Streaming Layer"). Settings from lsl_api.cfg.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "sabci/common/format.hpp"
#include "sabci/lsl/inlet.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

int runList(const Args& a) {
  const double timeout = a.number("timeout", 1.0);
  if (timeout <= 0) throw UsageError("--timeout must be positive");
  const lsl::Config config = lsl::loadConfig();
  const auto found = lsl::resolve("", timeout, config);
  json rows = json::array();
  for (const auto& s : found)
    rows.push_back({{"name", s.name},
                    {"type", s.type},
                    {"channel_count", s.channel_count},
                    {"nominal_srate", s.nominal_srate},
                    {"source_id", s.source_id},
                    {"hostname", s.hostname},
                    {"channel_format", lsl::formatName(s.format)},
                    {"uid", s.uid},
                    {"address", s.from_address}});
  if (a.json()) {
    std::cout << rows.dump(2) << "\n";
    return kOk;
  }
  if (found.empty()) fail(a, kOk, "no streams (scope " + config.scope + ", " + decimal(timeout) + " s)");
  for (const auto& s : found)
    std::printf("%-24s %-10s %3d ch %8g Hz  %-8s %s@%s\n", s.name.c_str(), s.type.c_str(), s.channel_count,
                s.nominal_srate, lsl::formatName(s.format), s.source_id.c_str(), s.hostname.c_str());
  return kOk;
}

int runPull(const Args& a) {
  const std::string name = a.positional()[0];
  const double seconds = a.number("seconds", 5.0);
  if (seconds <= 0) throw UsageError("--seconds must be positive");
  const lsl::Config config = lsl::loadConfig();
  const auto found = lsl::resolve(lsl::queryFor(name), a.number("timeout", 3.0), config, 1);
  if (found.empty()) return fail(a, kRuntime, "no stream " + name + " (scope " + config.scope + ")");
  auto in = lsl::Inlet::open(found.front(), config);
  if (!in) {
    return fail(a, in.error());
  }
  auto corr = (*in)->timeCorrection();
  std::vector<lsl::Sample> got;
  const double end = lsl::lslClock() + seconds;
  while (lsl::lslClock() < end) {
    (*in)->wait(std::min(0.1, end - lsl::lslClock()));
    (*in)->pull(got);
  }
  (*in)->close();
  double rate = 0;
  if (got.size() > 1 && got.back().timestamp > got.front().timestamp)
    rate = static_cast<double>(got.size() - 1) / (got.back().timestamp - got.front().timestamp);
  json first = nullptr;
  if (!got.empty()) first = got.front().strings.empty() ? json(got.front().values) : json(got.front().strings);
  json j = {{"name", found.front().name},
            {"samples", got.size()},
            {"channel_count", found.front().channel_count},
            {"effective_srate", rate},
            {"first_sample", first},
            {"time_correction_s", corr ? json(*corr) : json(nullptr)},
            {"reconnects", (*in)->reconnects()}};
  if (a.json())
    std::cout << j.dump(2) << "\n";
  else
    std::printf("%s: %zu samples of %d channels in %g s, effective rate %.3f Hz, time correction %s s\n",
                found.front().name.c_str(), got.size(), found.front().channel_count, seconds, rate,
                corr ? std::to_string(*corr).c_str() : "n/a");
  return kOk;
}

}  // namespace

Command lslCommands() {
  Command list;
  list.name = "list";
  list.summary = "LSL streams on the network (scope and ports from lsl_api.cfg)";
  list.usage = "[--timeout S] [--json]";
  list.options = {{"timeout", "S", "how long to listen for answers (default 1)", Check::kNumber}, {"json", "", "JSON output"}};
  list.run = runList;
  Command pull;
  pull.name = "pull";
  pull.summary = "connect to a stream and pull its samples for a while";
  pull.usage = "NAME --seconds S [--json]   (NAME, or type=EEG,source_id=...)";
  pull.options = {{"seconds", "S", "how long to pull (default 5)", Check::kNumber},
                  {"timeout", "S", "how long to look for the stream (default 3)", Check::kNumber},
                  {"json", "", "JSON output"}};
  pull.minPositional = pull.maxPositional = 1;
  pull.run = runPull;
  Command c;
  c.name = "lsl";
  c.summary = "Lab Streaming Layer";
  c.subcommands = {list, pull};
  return c;
}

}  // namespace sabci::cli
