#pragma once
// `sabci-cli recover SESSION_DIR`: repairs what a crash (kill -9, power loss) left of the runs
// in a session folder. The EEG and events were flushed as they came, so only bookkeeping is
// missing: the BDF+ header's record count (a partial last record is cut), the sidecar's
// RecordingDuration, a TSV row cut in the middle of being written, and the XDF's end: a chunk
// cut short is cut and the stream footers are written (sabci's XDF reader and libxdf accept
// the file before that too, up to its last whole chunk).
#include <filesystem>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"

namespace sabci::session {

struct RecoveredRun {
  std::filesystem::path eeg;
  std::int64_t records = 0;    // whole 1 s data records kept
  bool repaired = false;       // something had to be fixed
  std::int64_t bytes_cut = 0;  // of a partial data record
  int partial_rows_cut = 0;    // TSV rows cut mid-write
  std::filesystem::path xdf;   // the run's XDF, if there is one
  std::int64_t xdf_bytes_cut = 0;  // of a chunk cut short
  int xdf_footers_added = 0;
};

Result<std::vector<RecoveredRun>> recoverSession(const std::filesystem::path& dir);

}  // namespace sabci::session
