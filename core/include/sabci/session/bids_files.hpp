#pragma once
// Where a run's files go, and the metadata files BIDS asks for (BIDS 1.8: "Electroencephalography",
// "Behavioral experiments", "Sessions" (scans), "Code and sourcedata"), so that a recorded
// dataset passes the BIDS validator with 0 errors:
//
// <root>/dataset_description.json, README, participants.tsv + .json
// <root>/sub-X/ses-Y/sub-X_ses-Y_scans.tsv                 every run's EEG with its acquisition time
// <root>/sub-X/ses-Y/eeg/<stem>_eeg.bdf + _eeg.json, _channels.tsv, _events.tsv + _events.json
// <root>/sub-X/ses-Y/eeg/sub-X_ses-Y_electrodes.tsv + _coordsystem.json  (template 10-10 positions)
// <root>/sub-X/ses-Y/beh/<stem>_beh.tsv + _beh.json        the decisions, one row per classified stimulus
// <root>/sourcedata/sub-X/ses-Y/<stem>.xdf                  every stream of the run (issue 20)
// <root>/sourcedata/sub-X/ses-Y/<stem>_robot.tsv, _vision.tsv, _protocol.yaml, _rig.yaml,
//   _model.json, _log.txt, camera/<stem>_trial-<k>.png     sabci's own records, outside BIDS' rules
// with <stem> = sub-X_ses-Y_task-T_run-K.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sabci::session {

struct RunLayout {
  std::filesystem::path ses, eeg_dir, beh_dir, source, camera;
  std::string stem;
  std::filesystem::path eeg, sidecar, channels, events, events_json, electrodes, coordsystem, scans;
  std::filesystem::path decisions, decisions_json;  // beh/<stem>_beh.tsv + .json
  std::filesystem::path xdf, robot, vision, protocol_copy, rig_copy, model_copy, log;
  std::filesystem::path model_adapted;  // an adaptive run's model where it left it (<stem>_model-adapted.json)
  // what `timing` measured (derivatives/sabci-timing/sub-*/ses-*/eeg/<stem>_timing.json)
  std::filesystem::path timing, timing_root;
};

RunLayout runLayout(const std::filesystem::path& root, const std::string& participant, int session, const std::string& stem);
// The layout of a run from its EEG file's path (.../sub-X/ses-Y/eeg/<stem>_eeg.bdf).
RunLayout runLayoutOfEeg(const std::filesystem::path& eeg);

// A JSON file replaced atomically (written beside, then renamed: a crash leaves the old file or
// the new one, never half of one). Every sidecar of a run is written this way.
void writeJsonFile(const std::filesystem::path& file, const nlohmann::json& j);

// Dataset level, written once (never overwritten: a lab edits them): dataset_description.json
// with Authors and GeneratedBy, README, participants.json; participants.tsv gains the participant.
void writeDatasetFiles(const std::filesystem::path& root, const std::string& participant);
// Session level: the electrodes of the montage at their 10-10 template positions and their
// coordinate system (rewritten at every run: the montage of the latest run).
void writeElectrodes(const RunLayout& l, const std::vector<std::string>& channels);
// The events' sidecar: every column and every trial_type value described.
void writeEventsSidecar(const RunLayout& l);
// The decisions' sidecar, for the columns of the header actually written.
void writeDecisionsSidecar(const RunLayout& l, const std::vector<std::string>& columns);
// scans.tsv: the run's EEG file and when its recording started (ISO 8601, local time).
void addScan(const RunLayout& l, const std::string& acq_time);

}  // namespace sabci::session
