#include "sabci/session/recover.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sabci/common/log.hpp"
#include "sabci/eeg/xdf_file.hpp"
#include "sabci/session/bdf_writer.hpp"
#include "sabci/session/bids_files.hpp"
#include "sabci/session/xdf_writer.hpp"

namespace sabci::session {

namespace fs = std::filesystem;

namespace {

// Cuts a last line that has no newline (a row being written when the process died).
int cutPartialRow(const fs::path& p) {
  if (!fs::exists(p) || fs::file_size(p) == 0) return 0;
  std::string text;
  {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  if (text.back() == '\n') return 0;
  const auto last = text.find_last_of('\n');
  fs::resize_file(p, last == std::string::npos ? 0 : last + 1);
  return 1;
}

// The run's XDF: its whole chunks kept, a footer for each stream that has none.
Status finishRunXdf(RecoveredRun& run) {
  auto x = eeg::readXdf(run.xdf);
  if (!x) return x.error();
  std::vector<XdfFooter> footers;
  for (const auto& s : x->streams)
    if (s.footer_xml.empty())
      footers.push_back({s.id, s.stamps.empty() ? 0 : s.stamps.front(), s.stamps.empty() ? 0 : s.stamps.back(), s.samples(),
                         s.clock_offsets});
  if (!x->cut && footers.empty()) return {};
  if (Status st = finishXdf(run.xdf, x->whole_bytes, footers); !st) return st;
  run.xdf_bytes_cut = static_cast<std::int64_t>(x->size - x->whole_bytes);
  run.xdf_footers_added = static_cast<int>(footers.size());
  run.repaired = true;
  return {};
}

}  // namespace

Result<std::vector<RecoveredRun>> recoverSession(const fs::path& dir) {
  if (!fs::is_directory(dir)) return makeError(ErrorCode::kBadInput, dir.string() + ": not a session folder");
  std::vector<fs::path> bdfs;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().string().ends_with("_eeg.bdf")) bdfs.push_back(e.path());
  std::sort(bdfs.begin(), bdfs.end());
  if (bdfs.empty()) return makeError(ErrorCode::kNotFound, dir.string() + ": no *_eeg.bdf recording in it");
  std::vector<RecoveredRun> out;
  for (const auto& bdf : bdfs) {
    RecoveredRun run;
    run.eeg = bdf;
    auto r = repairBdf(bdf);
    if (!r) return r.error();
    run.records = r->records;
    run.bytes_cut = r->bytes_cut;
    run.repaired = r->changed;
    const RunLayout l = runLayoutOfEeg(bdf);
    for (const fs::path& tsv : {l.events, l.channels, l.decisions, l.robot, l.vision, l.scans})
      run.partial_rows_cut += cutPartialRow(tsv);
    const fs::path& sidecar = l.sidecar;
    if (fs::exists(sidecar)) {
      nlohmann::json j;
      try {
        std::ifstream in(sidecar);
        j = nlohmann::json::parse(in);
      } catch (const std::exception&) {
        j = nlohmann::json::object();
      }
      if (!j.contains("RecordingDuration") || j["RecordingDuration"] != static_cast<double>(run.records)) {
        j["RecordingDuration"] = static_cast<double>(run.records);
        std::ofstream o(sidecar);
        o << j.dump(2) << "\n";
        run.repaired = true;
      }
    }
    if (run.partial_rows_cut) run.repaired = true;
    if (fs::exists(l.xdf)) {
      run.xdf = l.xdf;
      if (Status st = finishRunXdf(run); !st) return st.error();
    }
    if (run.repaired) {
      std::ofstream logf(l.log, std::ios::app);
      logf << "recovered by sabci-cli recover: " << run.records << " whole data records kept, " << run.bytes_cut
           << " bytes of a partial record cut, " << run.partial_rows_cut << " partial TSV row(s) cut";
      if (!run.xdf.empty())
        logf << "; XDF: " << run.xdf_bytes_cut << " bytes of a cut chunk removed, " << run.xdf_footers_added << " stream footers written";
      logf << "\n";
      log::info("session", "recovered ", bdf.filename().string(), ": ", run.records, " s of EEG");
    }
    out.push_back(run);
  }
  return out;
}

}  // namespace sabci::session
