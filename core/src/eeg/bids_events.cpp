// BIDS `_events.tsv` for recordings whose file holds no events (recording.hpp).
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/parse_number.hpp"
#include "sabci/eeg/recording.hpp"

namespace sabci::eeg {

namespace {
constexpr std::size_t kMaxRows = 1'000'000;
constexpr std::uintmax_t kMaxBytes = 64ull << 20;

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, '\t');) out.push_back(c);
  if (!line.empty() && line.back() == '\t') out.emplace_back();
  return out;
}
}  // namespace

std::filesystem::path bidsEventsFile(const std::filesystem::path& recording) {
  const std::string name = recording.filename().string();
  const auto at = name.rfind("_eeg.");
  if (at == std::string::npos) return {};
  return recording.parent_path() / (name.substr(0, at) + "_events.tsv");
}

Result<std::vector<EegEvent>> readBidsEvents(const std::filesystem::path& tsv, double fs) {
  const std::string f = tsv.string();
  std::error_code ec;
  const auto size = std::filesystem::file_size(tsv, ec);
  if (ec) return makeError(ErrorCode::kIo, f + ": cannot read");
  if (size > kMaxBytes) return makeError(ErrorCode::kBadInput, f + ": larger than 64 MiB");
  std::ifstream in(tsv, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size))) return makeError(ErrorCode::kIo, f + ": cannot read");
  return parseBidsEvents(text, f, fs);
}

Result<std::vector<EegEvent>> parseBidsEvents(std::string_view text, const std::string& f, double fs) {
  if (text.size() > kMaxBytes) return makeError(ErrorCode::kBadInput, f + ": larger than 64 MiB");
  std::istringstream in{std::string(text)};
  std::string line;
  if (!std::getline(in, line)) return makeError(ErrorCode::kBadInput, f + ":1: no header");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const auto head = cells(line);
  auto column = [&](const char* n) -> int {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == n) return static_cast<int>(i);
    return -1;
  };
  const int onset = column("onset"), duration = column("duration");
  const int label = column("trial_type") >= 0 ? column("trial_type") : column("value");
  if (onset < 0) return makeError(ErrorCode::kBadInput, f + ":1: onset: no such column");
  if (label < 0) return makeError(ErrorCode::kBadInput, f + ":1: trial_type: no trial_type or value column");
  std::vector<EegEvent> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (out.size() >= kMaxRows)
      return makeError(ErrorCode::kBadInput, f + ":" + std::to_string(n) + ": more than a million events");
    const auto c = cells(line);
    if (c.size() != head.size())
      return makeError(ErrorCode::kBadInput, f + ":" + std::to_string(n) + ": " + std::to_string(c.size()) +
                                                 " columns, the header has " + std::to_string(head.size()));
    const auto o = parse::real(c[static_cast<std::size_t>(onset)], 0, 1e7);
    if (!o) return makeError(ErrorCode::kBadInput, f + ":" + std::to_string(n) + ": onset: not a time in seconds >= 0");
    EegEvent e;
    e.onset_s = *o;
    if (duration >= 0 && c[static_cast<std::size_t>(duration)] != "n/a") {
      const auto d = parse::real(c[static_cast<std::size_t>(duration)], 0, 1e7);
      if (!d)
        return makeError(ErrorCode::kBadInput, f + ":" + std::to_string(n) + ": duration: not seconds >= 0 or n/a");
      e.duration_s = *d;
    }
    e.label = c[static_cast<std::size_t>(label)];
    if (e.label.empty() || e.label == "n/a") continue;  // a row that is not an event of any kind
    e.sample = static_cast<std::int64_t>(std::llround(e.onset_s * fs));
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace sabci::eeg
