#include "sabci/session/recorder.hpp"

#include "sabci/session/bids_files.hpp"
#include "sabci/session/marker_text.hpp"
#include "sabci/eeg/montage.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/fixed_number.hpp"
#include "sabci/common/paths.hpp"

namespace sabci::session {

namespace fs = std::filesystem;

std::string bidsLabel(const std::string& text) {
  std::string s;
  for (char c : text)
    if (std::isalnum(static_cast<unsigned char>(c))) s += c;
  return s;
}

std::string runStem(const RecordingSetup& s) {
  return "sub-" + s.participant + "_ses-" + std::to_string(s.session) + "_task-" + s.task + "_run-" +
         std::to_string(s.run);
}

fs::path sessionDir(const fs::path& root, const std::string& participant, int session) {
  return root / ("sub-" + participant) / ("ses-" + std::to_string(session));
}

int nextFreeRun(const fs::path& root, const std::string& participant, int session, const std::string& task) {
  const fs::path eeg = sessionDir(root, participant, session) / "eeg";
  for (int run = 1;; ++run) {
    RecordingSetup s;
    s.participant = participant;
    s.session = session;
    s.run = run;
    s.task = task;
    if (!fs::exists(eeg / (runStem(s) + "_eeg.bdf"))) return run;
  }
}

namespace {

std::string num(double v, int decimals = 6) {
  if (!std::isfinite(v)) return "n/a";
  const std::string t = fixedTrimmed(v, decimals);
  return t == "-0" ? "0" : t;
}

std::string cell(std::string_view s) {
  if (s.empty()) return "n/a";
  std::string t(s);
  for (char& c : t)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return t;
}

std::string cell(std::optional<MiClass> c) { return c ? std::string(name(*c)) : "n/a"; }

void line(std::FILE* f, const std::vector<std::string>& cells) {
  if (!f) return;
  std::string l;
  for (std::size_t i = 0; i < cells.size(); ++i) l += (i ? "\t" : "") + cells[i];
  l += '\n';
  std::fwrite(l.data(), 1, l.size(), f);
  std::fflush(f);
}

std::FILE* openTsv(const fs::path& p, const std::vector<std::string>& header) {
  std::FILE* f = std::fopen(p.c_str(), "w");
  if (f && !header.empty()) line(f, header);
  return f;
}

void copyIfGiven(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!from.empty() && fs::exists(from)) fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
}

std::string ticksText(const std::vector<std::pair<int, int>>& ticks) {
  std::string s;
  for (const auto& [id, t] : ticks) s += (s.empty() ? "" : ",") + std::to_string(id) + ":" + std::to_string(t);
  return s;
}

}  // namespace

Result<std::unique_ptr<Recorder>> Recorder::create(RecordingSetup setup) {
  if (setup.participant.empty() || bidsLabel(setup.participant) != setup.participant)
    return makeError(ErrorCode::kBadInput,
                     "participant \"" + setup.participant + "\": letters and digits only (BIDS label)");
  if (setup.task.empty() || bidsLabel(setup.task) != setup.task)
    return makeError(ErrorCode::kBadInput, "task \"" + setup.task + "\": letters and digits only (BIDS label)");
  if (setup.session < 1 || setup.run < 1) return makeError(ErrorCode::kBadInput, "session and run start at 1");
  std::unique_ptr<Recorder> r(new Recorder());
  r->setup_ = setup;
  const RunLayout l = runLayout(setup.root, setup.participant, setup.session, runStem(setup));
  const std::string& stem = l.stem;
  const fs::path& ses = l.ses;
  RecordedFiles& f = r->files_;
  f.eeg = l.eeg;
  if (fs::exists(f.eeg)) return makeError(ErrorCode::kBadInput, f.eeg.string() + " exists: choose another --run");
  std::error_code ec;
  for (const fs::path& d : {l.eeg_dir, l.beh_dir, l.source, l.camera}) {
    fs::create_directories(d, ec);
    if (ec) return makeError(ErrorCode::kIo, "cannot create " + d.string() + ": " + ec.message());
  }
  f.sidecar = l.sidecar;
  f.channels = l.channels;
  f.events = l.events;
  f.decisions = l.decisions;
  f.robot = l.robot;
  f.vision = l.vision;
  f.xdf = l.xdf;
  r->layout_ = l;
  r->camera_dir_ = l.camera;

  // Dataset and session level (BIDS), then the run's channels and sidecars first, so a crashed
  // run still describes itself.
  writeDatasetFiles(setup.root, setup.participant);
  writeElectrodes(l, setup.channels);
  writeEventsSidecar(l);
  {
    std::ofstream ch(f.channels);
    ch << "name\ttype\tunits\tstatus\n";
    for (const auto& c : setup.channels) ch << c << "\t" << eeg::montage::kindName(eeg::montage::kindOf(c)) << "\tuV\tgood\n";
  }
  r->writeSidecar(-1);

  // EDF+ labels: "EEG C3"; a label that names its kind already stays as it is ("HEOG")
  std::vector<BdfChannel> channels;
  for (const auto& c : setup.channels) {
    const auto kind = eeg::montage::kindOf(c);
    const std::string label = kind == eeg::montage::ChannelKind::kEeg ? "EEG " + c : c;
    channels.push_back({label, "uV", -262144, 262144, "", ""});
  }
  BdfHeaderInfo info;
  const std::time_t now = std::time(nullptr);
  localtime_r(&now, &info.start);
  {
    char acq[32];
    std::strftime(acq, sizeof acq, "%Y-%m-%dT%H:%M:%S", &info.start);
    addScan(l, acq);
  }
  info.patient = "sub-" + setup.participant + " X X X";
  info.recording_tail = "X X sabci_" + setup.task;
  auto bdf = BdfWriter::create(f.eeg, std::move(channels), setup.rate_hz, info);
  if (!bdf) return bdf.error();
  r->bdf_ = std::move(*bdf);

  // Every stream of the run in one XDF, on the session clock (offsets 0).
  auto xdf = XdfWriter::create(f.xdf);
  if (!xdf) return xdf.error();
  r->xdf_ = std::move(*xdf);
  auto stream = [&](XdfStreamInfo i) -> std::uint32_t {
    auto id = r->xdf_->addStream(i);
    return id ? *id : 0;
  };
  XdfIds& ids = r->xdf_ids_;
  ids.eeg = stream({"sabci-eeg", "EEG", static_cast<int>(setup.channels.size()), setup.rate_hz, XdfFormat::kFloat32,
                    setup.channels, "microvolts", setup.device});
  ids.markers = stream({"sabci-markers", "Markers", 1, 0, XdfFormat::kString, {}, "", "sabci-markers"});
  ids.decisions = stream({"sabci-decisions", "Markers", 1, 0, XdfFormat::kString, {}, "", "sabci-decisions"});
  ids.robot = stream({"sabci-robot", "Robot", 1, 0, XdfFormat::kString, {}, "", "sabci-robot"});
  ids.vision = stream({"sabci-vision", "Vision", 1, 0, XdfFormat::kString, {}, "", "sabci-vision"});
  if (!ids.eeg || !ids.markers || !ids.decisions || !ids.robot || !ids.vision)
    return makeError(ErrorCode::kIo, "cannot write the stream headers of " + f.xdf.string());

  r->events_ = openTsv(f.events, {"onset", "duration", "trial_type", "value", "sample", "displayed_onset"});
  r->decisions_ = openTsv(f.decisions, {});
  r->robot_ = openTsv(f.robot, {"time_s", "what", "J0_deg", "J2_deg", "J3_deg", "goal_ticks", "present_ticks", "load",
                                "temperature_c", "error"});
  r->vision_ = openTsv(f.vision,
                       {"time_s", "trial", "ok", "error", "reprojection_error_px", "stale", "disk_x_mm", "disk_y_mm",
                        "red_x_mm", "red_y_mm", "green_x_mm", "green_y_mm", "left_target", "right_target", "snapshot"});
  if (!r->events_ || !r->decisions_ || !r->robot_ || !r->vision_)
    return makeError(ErrorCode::kIo, "cannot create the files of " + stem + " in " + ses.string());
  copyIfGiven(setup.protocol_file, l.protocol_copy);
  copyIfGiven(setup.rig_file, l.rig_copy);
  copyIfGiven(setup.model_file, l.model_copy);
  r->log_ = std::fopen(l.log.c_str(), "w");
  std::FILE* lf = r->log_;
  if (lf)
    r->sink_ = log::addSink([lf](const log::Record& rec) {
      const std::string text = log::format(rec) + "\n";
      std::fwrite(text.data(), 1, text.size(), lf);
      std::fflush(lf);
    });
  log::info("session", "recording ", stem, " in ", ses.string());
  return r;
}

Recorder::~Recorder() { closeAll(); }

namespace {
std::size_t kindCount(const std::vector<std::string>& channels, eeg::montage::ChannelKind kind) {
  return static_cast<std::size_t>(std::count_if(channels.begin(), channels.end(),
                                                [kind](const auto& c) { return eeg::montage::kindOf(c) == kind; }));
}
}  // namespace

void Recorder::writeSidecar(double duration_s) {
  nlohmann::json j = {{"TaskName", setup_.task},
                      {"TaskDescription", setup_.task_description},
                      {"SamplingFrequency", setup_.rate_hz},
                      {"PowerLineFrequency", setup_.power_line_hz},
                      {"EEGReference", "n/a"},
                      {"SoftwareFilters", "n/a"},
                      {"EEGChannelCount", kindCount(setup_.channels, eeg::montage::ChannelKind::kEeg)},
                      {"EOGChannelCount", kindCount(setup_.channels, eeg::montage::ChannelKind::kEog)},
                      {"ECGChannelCount", kindCount(setup_.channels, eeg::montage::ChannelKind::kEcg)},
                      {"EMGChannelCount", kindCount(setup_.channels, eeg::montage::ChannelKind::kEmg)},
                      {"MiscChannelCount", kindCount(setup_.channels, eeg::montage::ChannelKind::kMisc)},
                      {"TriggerChannelCount", 0},
                      {"RecordingType", "continuous"},
                      {"EEGPlacementScheme", "10-20 (the rig's montage: " + std::to_string(kindCount(setup_.channels, eeg::montage::ChannelKind::kEeg)) +
                                                 " sites, see _electrodes.tsv)"},
                      {"Manufacturer", setup_.manufacturer},
                      {"ManufacturersModelName", setup_.device},
                      {"HardwareFilters", "n/a"},
                      {"SoftwareVersions", "sabci " + paths::version()},
                      {"CapManufacturer", "n/a"}};
  if (duration_s >= 0) j["RecordingDuration"] = duration_s;
  writeJsonFile(files_.sidecar, j);
}

void Recorder::writeEventRow(const protocol::SessionEvent& e, const std::string& displayed) {
  const auto sample = static_cast<long long>(std::llround(e.onset_s * setup_.rate_hz));
  line(events_, {num(e.onset_s), num(e.duration_s), std::string(name(e.type)), cell(e.value), std::to_string(sample), displayed});
}

void Recorder::flushHeld(bool all) {
  std::size_t k = 0;
  for (; k < held_.size(); ++k) {
    const Held& h = held_[k];
    // waits for its displayed onset at most 1 s of session time: by the EEG, or, when the EEG
    // stalls (lags the events by more than kEegLag_s), by the events; never more than kMaxHeld rows
    const double now_s = std::max(last_time_s_, latest_event_s_ - kEegLag_s);
    const bool ready = !shownOnScreen(h.e.type) || h.displayed >= 0 || all || now_s - h.e.onset_s > 1.0 ||
                       held_.size() - k > kMaxHeld;
    if (!ready) break;
    writeEventRow(h.e, h.displayed >= 0 ? num(h.displayed) : "n/a");
  }
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(k));
}

void Recorder::onEvent(const protocol::SessionEvent& e) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  // In the BDF+ annotations: the stimulus by its class, other events by their type (and value).
  const std::string type(name(e.type));
  const std::string text = e.type == EventType::kStimulus ? e.value : e.value.empty() ? type : type + ":" + e.value;
  bdf_->annotate(e.onset_s, e.duration_s, text);
  xdfString(xdf_ids_.markers, markerText(e), e.onset_s);
  latest_event_s_ = std::max(latest_event_s_, e.onset_s);
  if (setup_.expect_displayed) {
    held_.push_back({e, -1});
    flushHeld(false);
  } else {
    writeEventRow(e, "n/a");
  }
}

void Recorder::onDisplayed(std::int64_t id, double displayed_s) {
  std::lock_guard lock(mutex_);
  for (auto& h : held_)
    if (h.e.id == id) h.displayed = displayed_s;
  flushHeld(false);
}

Status Recorder::saveAdaptedModel(const nlohmann::json& model) {
  try {
    writeJsonFile(layout_.model_adapted, model);
  } catch (const std::exception& e) {
    return makeError(ErrorCode::kIo, "cannot write " + layout_.model_adapted.string() + ": " + e.what());
  }
  files_.adapted_model = layout_.model_adapted;
  log::info("session", "the adapted model: ", layout_.model_adapted.string());
  return {};
}

void Recorder::onEeg(const eeg::EegChunk& chunk) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  if (auto s = bdf_->write(chunk.data.data(), chunk.samples()); !s) log::error("session", s.error().message);
  if (chunk.samples() > 0 && chunk.channels == setup_.channels.size()) {
    // The XDF is one chunk behind, so that its EEG ends where the BDF's does (the run's end
    // falls inside the last chunk read).
    flushXdfEeg(-1);
    xdf_pending_.assign(chunk.data.begin(), chunk.data.end());
    xdf_pending_at_ = samples_;
  }
  if (lsl_ && lsl_started_ && xdf_) toXdf(lsl_->pump(*xdf_, lsl::lslClock()));
  samples_ += static_cast<std::int64_t>(chunk.samples());
  last_time_s_ = static_cast<double>(samples_) / setup_.rate_hz;
  flushHeld(false);
  // the tables reach the disk as often as the EEG does
  if (const std::int64_t r = bdf_->records(); r >= synced_records_ + kSyncEveryRecords) {
    syncTables();
    synced_records_ = r;
  }
}

void Recorder::onDecision(const protocol::TrialDecision& d) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  if (!decisions_header_) {
    std::vector<std::string> h = {"trial", "onset", "cue", "intent", "decision"};
    for (const auto& p : d.pairs) {
      const std::string a(name(p.a)), b(name(p.b)), pair = a + "_vs_" + b;
      h.insert(h.end(), {pair + "_winner", pair + "_votes_" + a, pair + "_votes_" + b});
    }
    h.insert(h.end(), {"rejected", "adapted"});
    line(decisions_, h);
    writeDecisionsSidecar(layout_, h);
    decisions_header_ = true;
  }
  std::vector<std::string> row = {std::to_string(d.trial), num(d.onset_s), cell(name(d.cue)), cell(d.intent),
                                  cell(name(d.decision))};
  for (const auto& p : d.pairs)
    if (p.sub_epochs == 0)  // a rejected epoch: no pair voted
      row.insert(row.end(), {"n/a", "n/a", "n/a"});
    else
      row.insert(row.end(), {cell(name(p.winner)), std::to_string(p.sub_epochs - p.votes_b), std::to_string(p.votes_b)});
  // `adapted`: what an adaptive decoder changed after the trial (decode/adaptation.hpp), else n/a
  row.insert(row.end(), {d.rejected.empty() ? "n/a" : cell(d.rejected), d.adapted.empty() ? "n/a" : cell(d.adapted)});
  line(decisions_, row);
  xdfString(xdf_ids_.decisions, decisionText(d), d.onset_s);
}

void Recorder::onStarted() {
  started_ = true;
  std::lock_guard lock(mutex_);
  if (lsl_ && xdf_) {
    lsl_started_ = true;
    toXdf(lsl_->begin(*xdf_, lsl::lslClock()));
  }
}

void Recorder::recordLsl(std::unique_ptr<LslRecording> streams) {
  std::lock_guard lock(mutex_);
  lsl_ = std::move(streams);
}

void Recorder::flushXdfEeg(std::int64_t end_sample) {
  const std::size_t nc = setup_.channels.size();
  if (!xdf_ || xdf_pending_.empty() || nc == 0) return;
  std::size_t n = xdf_pending_.size() / nc;
  if (end_sample >= 0) n = static_cast<std::size_t>(std::clamp<std::int64_t>(end_sample - xdf_pending_at_, 0, static_cast<std::int64_t>(n)));
  xdf_values_.assign(xdf_pending_.begin(), xdf_pending_.begin() + static_cast<std::ptrdiff_t>(n * nc));
  xdf_pending_.clear();
  if (n > 0) toXdf(xdf_->writeNumeric(xdf_ids_.eeg, xdf_values_, static_cast<double>(xdf_pending_at_) / setup_.rate_hz));
}

void Recorder::toXdf(const Status& s) {
  if (s || !xdf_) return;
  log::error("session", "XDF recording stopped (the BIDS files go on): ", s.error().message);
  (void)xdf_->close();
  xdf_.reset();
}

void Recorder::xdfString(std::uint32_t stream, const std::string& text, double stamp) {
  if (!xdf_) return;
  const std::string v[] = {text};
  toXdf(xdf_->writeStrings(stream, v, stamp));
}

void Recorder::recordArmCommands(robot::Arm& arm) {
  arm.addCommandListener([this](const robot::ArmCommand& c) {
    if (!started_.load()) return;  // before session zero: no session time (the run sends nothing then)
    std::lock_guard lock(mutex_);
    if (closed_) return;
    std::vector<std::string> row = {num(c.time_s), std::string(name(c.kind))};
    if (c.kind == ArmCommandKind::kMove) {
      for (double v : c.table2_rad) row.push_back(num(v * 180.0 / M_PI, 3));  // as the arm published it
    } else {
      row.insert(row.end(), {"n/a", "n/a", "n/a"});
    }
    row.insert(row.end(), {cell(ticksText(c.goal_ticks)), "n/a", "n/a", "n/a", "n/a"});
    line(robot_, row);
    xdfString(xdf_ids_.robot, row[1] + " " + row[5], c.time_s);
  });
  // the first movement after each command, from the read-back positions (stamped when read)
  arm.addMotionListener([this](const robot::ArmMotion& m) {
    if (!started_.load()) return;
    std::lock_guard lock(mutex_);
    if (closed_) return;
    const std::vector<std::string> row = {num(m.time_s), "motion", "n/a", "n/a", "n/a", "n/a", cell(ticksText(m.at_ticks)),
                                          "n/a", "n/a", "n/a"};
    line(robot_, row);
    xdfString(xdf_ids_.robot, "motion " + row[6], m.time_s);
  });
}

void Recorder::logArmState(const protocol::ActionReport& r, const Result<std::vector<robot::ServoState>>& state) {
  std::string error = r.ok ? "" : r.error;
  if (!state) error += (error.empty() ? "" : "; ") + ("state: " + state.error().message);
  std::lock_guard lock(mutex_);
  if (closed_) return;
  std::vector<std::pair<int, int>> present, load, temperature;
  std::string device_errors;
  if (state)
    for (const auto& s : *state) {
      present.push_back({s.id, s.position});
      load.push_back({s.id, s.load});
      temperature.push_back({s.id, s.temperature_c});
      if (s.error)
        device_errors += (device_errors.empty() ? "" : ",") + std::to_string(s.id) + ":" + std::to_string(s.error);
    }
  if (!device_errors.empty()) error += (error.empty() ? "" : "; ") + ("servo errors " + device_errors);
  line(robot_, {num(r.end_s), "action " + protocol::text(r.task), "n/a", "n/a", "n/a", "n/a", cell(ticksText(present)),
                cell(ticksText(load)), cell(ticksText(temperature)), cell(error)});
  xdfString(xdf_ids_.robot, "action " + protocol::text(r.task) + " present " + cell(ticksText(present)) + (error.empty() ? "" : "; " + error),
            r.end_s);
}

void Recorder::logVision(int trial, double time_s, const vision::Frame& frame, const vision::LocateResult& loc) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  std::string snapshot;
  if (!frame.bgr.empty()) {
    const std::string name = runStem(setup_) + "_trial-" + std::to_string(trial) + ".png";
    if (cv::imwrite((camera_dir_ / name).string(), frame.bgr)) snapshot = "camera/" + name;
  }
  auto xy = [](const vision::ItemDetection& d, int k) { return d.found ? num(d.robot_mm[k], 2) : "n/a"; };
  line(vision_, {num(time_s), std::to_string(trial), loc.ok ? "true" : "false", cell(loc.error),
                 num(loc.reprojection_error_px, 4), loc.stale ? "true" : "false", xy(loc.disk, 0), xy(loc.disk, 1),
                 xy(loc.red, 0), xy(loc.red, 1), xy(loc.green, 0), xy(loc.green, 1), cell(loc.left_target),
                 cell(loc.right_target), cell(snapshot)});
  xdfString(xdf_ids_.vision,
            "trial=" + std::to_string(trial) + (loc.ok ? " ok" : " error=" + cell(loc.error)) + " disk=" + xy(loc.disk, 0) +
                "," + xy(loc.disk, 1) + " left=" + cell(loc.left_target) + " right=" + cell(loc.right_target),
            time_s);
}

void Recorder::syncTables() {
  for (std::FILE* f : {events_, decisions_, robot_, vision_, log_})
    if (f && std::fflush(f) == 0) ::fsync(::fileno(f));
}

void Recorder::onFinished(double end_s, bool aborted) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  flushHeld(true);
  // the run ends at end_s: a sample taken at or after it belongs to no second of the session
  if (bdf_) bdf_->keepAtMost(std::llround(end_s * setup_.rate_hz));
  flushXdfEeg(std::llround(end_s * setup_.rate_hz));
  log::info("session", "run ", aborted ? "aborted" : "finished", " at ", end_s, " s; ", samples_, " samples");
  closeAll();
}

void Recorder::closeAll() {
  if (closed_) return;
  closed_ = true;
  if (bdf_) {
    if (auto s = bdf_->close(); !s) log::error("session", s.error().message);
    writeSidecar(bdf_->durationS());  // the samples recorded, not the padded last record
  }
  flushXdfEeg(-1);
  if (lsl_) {
    if (lsl_started_ && xdf_) toXdf(lsl_->pump(*xdf_, lsl::lslClock()));
    lsl_->close();
  }
  if (xdf_) {
    if (auto s = xdf_->close(); !s) log::error("session", s.error().message);
    xdf_.reset();
  }
  if (!decisions_header_ && decisions_) {
    const std::vector<std::string> h = {"trial", "onset", "cue", "intent", "decision", "rejected", "adapted"};
    line(decisions_, h);
    writeDecisionsSidecar(layout_, h);
    decisions_header_ = true;
  }
  if (sink_ >= 0) log::removeSink(sink_);
  sink_ = -1;
  syncTables();
  for (std::FILE** f : {&events_, &decisions_, &robot_, &vision_, &log_})
    if (*f) {
      std::fclose(*f);
      *f = nullptr;
    }
}

}  // namespace sabci::session
