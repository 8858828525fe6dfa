#include "sabci/session/bids_files.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "common/fixed_number.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/common/vocabulary.hpp"
#include "sabci/eeg/montage.hpp"

namespace sabci::session {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void writeText(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << text;
  }
  fs::rename(tmp, p);
}

// What a trial_type value means (the events' sidecar Levels).
const char* meaning(EventType t) {
  switch (t) {
    case EventType::kBaseline: return "resting baseline before the first stimulus (eyes open, fixation)";
    case EventType::kCross: return "fixation cross before a stimulus";
    case EventType::kBeep: return "the beep announcing a stimulus";
    case EventType::kStimulus: return "the cue shown to the participant (value: LHIM, RHIM, REST or IMAGINE)";
    case EventType::kDecision: return "the classifier's decision on the stimulus's epoch (value: the class)";
    case EventType::kIntent: return "what the participant said they intended (uncued runs; value: the class)";
    case EventType::kAction: return "the robot arm's action for the decision (value: the task)";
    case EventType::kPause: return "the experimenter paused the run";
    case EventType::kResume: return "the experimenter resumed the run";
    case EventType::kAbort: return "the run was aborted (value: why)";
    case EventType::kDeviceFault: return "a device failed (value: which, and the reason)";
    case EventType::kDeviceRecovered: return "a failed device works again (value: which)";
    case EventType::kEegGap: return "samples the EEG stream lacked, recorded as zeros (duration: how long)";
  }
  return "";
}

}  // namespace

void writeJsonFile(const fs::path& p, const json& j) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << j.dump(2) << "\n";
  }
  fs::rename(tmp, p);
}

RunLayout runLayout(const fs::path& root, const std::string& participant, int session, const std::string& stem) {
  RunLayout l;
  const std::string sub = "sub-" + participant, ses = "ses-" + std::to_string(session);
  l.ses = root / sub / ses;
  l.eeg_dir = l.ses / "eeg";
  l.beh_dir = l.ses / "beh";
  l.source = root / "sourcedata" / sub / ses;
  l.camera = l.source / "camera";
  l.stem = stem;
  l.eeg = l.eeg_dir / (stem + "_eeg.bdf");
  l.sidecar = l.eeg_dir / (stem + "_eeg.json");
  l.channels = l.eeg_dir / (stem + "_channels.tsv");
  l.events = l.eeg_dir / (stem + "_events.tsv");
  l.events_json = l.eeg_dir / (stem + "_events.json");
  l.electrodes = l.eeg_dir / (sub + "_" + ses + "_electrodes.tsv");  // no task or run: BIDS' name
  l.coordsystem = l.eeg_dir / (sub + "_" + ses + "_coordsystem.json");
  l.scans = l.ses / (sub + "_" + ses + "_scans.tsv");
  l.decisions = l.beh_dir / (stem + "_beh.tsv");
  l.decisions_json = l.beh_dir / (stem + "_beh.json");
  l.xdf = l.source / (stem + ".xdf");
  l.robot = l.source / (stem + "_robot.tsv");
  l.vision = l.source / (stem + "_vision.tsv");
  l.protocol_copy = l.source / (stem + "_protocol.yaml");
  l.rig_copy = l.source / (stem + "_rig.yaml");
  l.model_copy = l.source / (stem + "_model.json");
  l.model_adapted = l.source / (stem + "_model-adapted.json");
  l.timing_root = root / "derivatives" / "sabci-timing";
  l.timing = l.timing_root / sub / ses / "eeg" / (stem + "_timing.json");
  l.log = l.source / (stem + "_log.txt");
  return l;
}

RunLayout runLayoutOfEeg(const fs::path& eeg) {
  const std::string name = eeg.filename().string();
  const std::string stem = name.size() > 8 ? name.substr(0, name.size() - std::string("_eeg.bdf").size()) : name;
  const fs::path ses = eeg.parent_path().parent_path(), sub = ses.parent_path();
  const std::string sub_dir = sub.filename().string();  // sub-X (any path: a bad one gives a layout that does not exist)
  const std::string participant = sub_dir.size() > 4 ? sub_dir.substr(4) : sub_dir;
  int session = 1;
  try {
    session = std::stoi(ses.filename().string().substr(4));
  } catch (const std::exception&) {
  }
  RunLayout l = runLayout(sub.parent_path(), participant, session, stem);
  l.ses = ses;  // as found, whatever its label
  return l;
}

void writeDatasetFiles(const fs::path& root, const std::string& participant) {
  const fs::path description = root / "dataset_description.json";
  if (!fs::exists(description))
    writeJsonFile(description, {{"Name", "sabci recordings"},
                            {"BIDSVersion", "1.8.0"},
                            {"DatasetType", "raw"},
                            {"License", "n/a"},
                            {"Authors", {"sabci (fill in the lab's authors)"}},
                            {"GeneratedBy",
                             {{{"Name", "sabci"},
                               {"Version", paths::version()},
                               {"Description", "motor-imagery BCI experiment console driving a robot arm"}}}},
                            {"SourceDatasets", json::array()}});
  const fs::path readme = root / "README";
  if (!fs::exists(readme))
    writeText(readme,
              "sabci recordings\n================\n\n"
              "Motor-imagery BCI sessions recorded by sabci: a participant imagines left-hand or right-hand\n"
              "movement or rests; EEG is classified online and drives a robot arm (process control: the\n"
              "effector moves 10 mm per decision; goal selection: the arm places a disk on the chosen target).\n\n"
              "eeg/    the EEG (BDF+), its channels, electrodes and events\n"
              "beh/    the decisions, one row per classified stimulus (_beh.tsv, described in _beh.json)\n"
              "sourcedata/  every stream of each run in one XDF file, the robot and vision logs, camera\n"
              "        snapshots, the protocol, rig and model used, and the run's log\n");
  const fs::path pjson = root / "participants.json";
  if (!fs::exists(pjson))
    writeJsonFile(pjson, {{"participant_id", {{"Description", "the participant's label, as given to sabci (--participant)"}}}});
  const fs::path participants = root / "participants.tsv";
  bool listed = false;
  {
    std::ifstream in(participants);
    std::string row;
    while (std::getline(in, row))
      if (row.substr(0, row.find('\t')) == "sub-" + participant) listed = true;
  }
  const bool fresh = !fs::exists(participants);
  std::ofstream out(participants, std::ios::app);
  if (fresh) out << "participant_id\n";
  if (!listed) out << "sub-" << participant << "\n";
}

void writeElectrodes(const RunLayout& l, const std::vector<std::string>& channels) {
  std::string tsv = "name\tx\ty\tz\n";
  for (const auto& c : channels) {
    if (eeg::montage::kindOf(c) != eeg::montage::ChannelKind::kEeg) continue;  // electrodes.tsv: the EEG's
    const auto p = eeg::montage::position(c);
    if (p)
      tsv += c + "\t" + fixedTrimmed((*p)(0), 4) + "\t" + fixedTrimmed((*p)(1), 4) + "\t" + fixedTrimmed((*p)(2), 4) + "\n";
    else
      tsv += c + "\tn/a\tn/a\tn/a\n";
  }
  writeText(l.electrodes, tsv);
  writeJsonFile(l.coordsystem,
            {{"EEGCoordinateSystem", "Other"},
             {"EEGCoordinateUnits", "n/a"},
             {"EEGCoordinateSystemDescription",
              "template 10-10 positions on a unit sphere (not digitised): x towards the right ear, y towards the "
              "nasion, z towards the vertex, origin at the sphere's centre"}});
}

void writeEventsSidecar(const RunLayout& l) {
  json levels = json::object();
  for (int t = 0; t <= static_cast<int>(EventType::kEegGap); ++t)
    levels[std::string(name(static_cast<EventType>(t)))] = meaning(static_cast<EventType>(t));
  writeJsonFile(l.events_json,
            {{"onset", {{"Description", "when the event happened, on the session clock (0 = the first EEG sample)"},
                        {"Units", "s"}}},
             {"duration", {{"Description", "how long the event lasted (0: a moment)"}, {"Units", "s"}}},
             {"trial_type", {{"Description", "what happened"}, {"Levels", levels}}},
             {"value", {{"Description", "the event's detail: the cue or class of a stimulus, decision or intent; the task "
                                        "of an action; the device and reason of a fault"}}},
             {"sample", {{"Description", "the EEG sample at the onset (onset x sampling frequency, rounded)"}}},
             {"displayed_onset",
              {{"Description", "when the participant's screen showed it (the stimulus window's report of the frame); "
                               "n/a where nothing is shown or no window reports"},
               {"Units", "s"}}}});
}

void writeDecisionsSidecar(const RunLayout& l, const std::vector<std::string>& columns) {
  json j = json::object();
  const std::map<std::string, std::string> fixed = {
      {"trial", "the stimulus's number in the run (1 = the first)"},
      {"onset", "the stimulus's onset (the start of the classified epoch), on the session clock"},
      {"cue", "what the stimulus asked for: LHIM, RHIM, REST or IMAGINE (free choice)"},
      {"intent", "what the participant said they intended (uncued runs); n/a otherwise"},
      {"decision", "the class chosen by the vote of the three pairwise classifiers (paper eq. 7)"},
      {"rejected", "why the artefact gate rejected the epoch (decision NONE: the arm did not move), or n/a"},
      {"adapted", "what an adaptive decoder changed after the trial, or n/a"}};
  for (const auto& c : columns) {
    if (auto f = fixed.find(c); f != fixed.end()) {
      j[c] = {{"Description", f->second}};
      if (c == "onset") j[c]["Units"] = "s";
    } else if (c.ends_with("_winner")) {
      j[c] = {{"Description", "the class this pairwise classifier chose, by majority of its sub-epoch votes"}};
    } else if (const auto at = c.find("_votes_"); at != std::string::npos) {
      j[c] = {{"Description", "sub-epochs this pairwise classifier gave to " + c.substr(at + 7)}};
    } else {
      j[c] = {{"Description", c}};
    }
  }
  writeJsonFile(l.decisions_json, j);
}

void addScan(const RunLayout& l, const std::string& acq_time) {
  const bool fresh = !fs::exists(l.scans);
  std::ofstream out(l.scans, std::ios::app);
  if (fresh) out << "filename\tacq_time\n";
  out << "eeg/" << l.eeg.filename().string() << "\t" << acq_time << "\n";
}

}  // namespace sabci::session
