// What `train`, `xdf info`, a rig's `eeg: file:X.xdf` and `recover` read: an XDF file from
// anywhere (LabRecorder, another lab, a recording killed mid-chunk). Parsed; played back as a
// recording; and finished as recover finishes it, after which it must read whole and uncut.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_target.hpp"
#include "sabci/eeg/xdf_file.hpp"
#include "sabci/session/xdf_writer.hpp"

SABCI_FUZZ_TARGET(xdf) {
  using namespace sabci;
  auto x = eeg::parseXdf({data, size}, "fuzz.xdf");
  if (!x) return 0;
  for (const auto& s : x->streams) {
    const auto nc = static_cast<std::size_t>(s.info.channel_count);
    if (s.numeric() ? s.values.size() != s.stamps.size() * nc : s.strings.size() != s.stamps.size() * nc) __builtin_trap();
  }
  if (x->whole_bytes > size) __builtin_trap();
  if (auto r = eeg::recordingFromXdf(*x); r) {
    if (r->data.size() != static_cast<std::size_t>(r->samples) * r->info.channelCount()) __builtin_trap();
    for (const auto& e : r->events)
      if (e.sample < 0 || e.sample >= r->samples) __builtin_trap();
  }
  if (!x->streams.empty()) (void)eeg::recordingFromXdf(*x, x->streams.back().info.name);
  // recover's finish: whole chunks kept, footers added; the result reads uncut, same samples
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("sabci_fuzz_xdf_" + std::to_string(::getpid()) + ".xdf");
  if (std::FILE* f = std::fopen(file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  std::vector<session::XdfFooter> footers;
  for (const auto& s : x->streams)
    if (s.footer_xml.empty())
      footers.push_back({s.id, s.stamps.empty() ? 0 : s.stamps.front(), s.stamps.empty() ? 0 : s.stamps.back(), s.samples(),
                         s.clock_offsets});
  if (session::finishXdf(file, x->whole_bytes, footers)) {
    auto y = eeg::readXdf(file);
    if (!y || y->cut || y->streams.size() != x->streams.size()) __builtin_trap();
    for (std::size_t k = 0; k < y->streams.size(); ++k)
      if (y->streams[k].samples() != x->streams[k].samples() || y->streams[k].footer_xml.empty()) __builtin_trap();
  }
  std::filesystem::remove(file);
  return 0;
}
