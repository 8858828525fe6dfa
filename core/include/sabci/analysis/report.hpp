#pragma once
// `sabci-cli report ROOT --out DIR`: a study's HTML report with figures of the paper's kind and
// the CSV behind every figure and table, numbered as in the paper, per participant and BCI (a
// participant may use both; report_study.hpp's Use):
//   Table III   per training session, each pairwise classifier's features and training accuracy,
//               and the general classifier's (the paper's per-run training accuracy, mean ± SD;
//               and the CV accuracy); of the models the runs used and those kept in
//               ROOT/derivatives/sabci-models (every session's, when one classifier is chosen per
//               participant)
//   Fig 12      the P300 waveform at each channel (grand average of the uncued runs)
//   Figs 13-14  performance per session (mean ± SD over runs) in training, cued and uncued runs:
//               13 the process-control users, 14 the goal-selection users; and the table of means
//   Figs 15-16  P300 amplitude (15) and latency (16) over trial repetitions, one line per session,
//               per participant at the channel with the lowest one-way latency p (every channel too)
//   Table IV    two-way ANOVA (trial x channel) of P300 latency and amplitude, a row per participant
//   Table V     one-way ANOVA per channel (factor trial), a row per participant
//   and process-control users compared with goal-selection users (performance, P300).
// Everything is recomputed from the recorded files (performance from _decisions.tsv and
// _events.tsv with the run's protocol copy; P300 from the BDF+ recordings).
#include <filesystem>
#include <string>

#include "sabci/common/result.hpp"

namespace sabci::analysis {

struct ReportSummary {
  std::filesystem::path index;
  int runs = 0;
  std::size_t p300_rows = 0;
};

Result<ReportSummary> writeReport(const std::filesystem::path& root, const std::filesystem::path& out_dir);

}  // namespace sabci::analysis
