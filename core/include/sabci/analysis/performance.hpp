#pragma once
// Performance exactly as the paper defines it (sections 3.1-3.5 and 4):
//  training        the classifier's accuracy: % of stimuli whose decision is the cue (when a run is
//                  classified with a model; otherwise it is the cross-validated accuracy of `train`)
//  cued (both)     % of stimuli correctly classified (decision == cue)
//  process uncued  % of stimuli after which the effector was closer to the target, or the axis
//                  was successfully changed to y
//  goal uncued     % of stimuli whose decision agrees with the participant's stated intent
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sabci/protocol/protocol.hpp"
#include "sabci/protocol/session_ports.hpp"

namespace sabci::analysis {

struct RunPerformance {
  std::string measure;  // what the percentage counts
  int hits = 0, stimuli = 0;
  double percent() const { return stimuli ? 100.0 * hits / stimuli : 0.0; }
  bool defined() const { return stimuli > 0; }
};

// The same measure recomputed from a recorded run's files (_events.tsv, _decisions.tsv): what
// reports use, and a check on what a run reported when it ended. A decisions row that is not
// valid throws LoadError ("file:line: field: ...").
RunPerformance performanceFromFiles(const protocol::Protocol& p, const std::filesystem::path& events_tsv,
                                    const std::filesystem::path& decisions_tsv);

// Rows of a TSV file with a header line (BIDS: tab-separated, "n/a" for missing).
std::vector<std::map<std::string, std::string>> readTsv(const std::filesystem::path& file);

RunPerformance runPerformance(const protocol::Protocol& p, const std::vector<protocol::TrialDecision>& decisions,
                              const std::vector<protocol::ActionReport>& actions);

}  // namespace sabci::analysis
