#include "sabci/study/timing_check.hpp"

#include <cctype>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "sabci/session/bids_files.hpp"

namespace sabci::study {
namespace fs = std::filesystem;

std::string localDate() {
  const std::time_t now = std::time(nullptr);
  std::tm t{};
  localtime_r(&now, &t);
  char b[16];
  std::strftime(b, sizeof b, "%Y-%m-%d", &t);
  return b;
}

fs::path timingChecksDir(const fs::path& root) { return root / "derivatives" / "sabci-timing" / "checks"; }

namespace {
std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '-';
  return out.substr(0, 60);
}
}  // namespace

bool passedTimingCheckToday(const fs::path& root, const std::string& rig) {
  std::error_code ec;
  const fs::path dir = timingChecksDir(root);
  if (!fs::is_directory(dir, ec)) return false;
  const std::string prefix = localDate() + "_" + slug(rig) + "_run-";
  int seen = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (++seen > 10000) break;  // bounded
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.value("passed", false) && j.value("rig", "") == rig && j.value("date", "") == localDate()) return true;
  }
  return false;
}

nlohmann::json timingCheckJson(const TimingCheckOutcome& o) {
  nlohmann::json j = analysis::recordingTimingJson(o.timing);
  j["rig"] = o.rig;
  j["date"] = o.date;
  j["passed"] = o.passed;
  j["failures"] = o.failures;
  j["limits"] = {{"display_jitter_ms", o.display_limit_ms}, {"audio_jitter_ms", o.audio_limit_ms}};
  j["verdict_file"] = o.verdict_file.string();
  return j;
}

Result<std::unique_ptr<TimingCheck>> TimingCheck::open(const TimingCheckConfig& c) {
  std::unique_ptr<TimingCheck> t(new TimingCheck());
  t->config_ = c;
  t->rig_ = rig::loadRig(c.rig_file);
  const rig::Sensors& s = t->rig_.sensors;
  if (!s.any())
    return makeError(ErrorCode::kBadInput, "rig " + t->rig_.name + " names no photodiode or audio channel (sensors:): nothing to measure");
  if (!t->rig_.eeg.isSimulated() && !c.expect_displayed)
    return makeError(ErrorCode::kBadInput, "rig " + t->rig_.name + " has a real amplifier: the flashes need the participant "
                                           "window on its screen: run the check from the console (Timing check)");
  const int n = c.flashes > 0 ? c.flashes : s.check.flashes;
  if (n < 4 || n > 200 || n % 2) return makeError(ErrorCode::kBadInput, "--flashes: an even number of 4..200");
  std::error_code ec;
  const fs::path dir = timingChecksDir(c.root);
  fs::create_directories(dir, ec);
  if (ec) return makeError(ErrorCode::kIo, "cannot create " + dir.string() + ": " + ec.message());
  // the protocol: a beep, then the flash (a stimulus: the patch turns white on its frame)
  const fs::path protocol = dir / "timing-check.yaml";
  {
    std::ofstream o(protocol);
    o << "# written by the timing check (docs/timing.md): " << n << " flashes, each after a beep\n"
      << "name: timing-check\nbci: any\nbaseline_s: 2\nstimuli:\n  total: " << n << "\n  classes: {LHIM: " << n / 2
      << ", RHIM: " << n / 2 << "}\n  order: seeded-random\npre_stimulus:\n  cross_s: 0.4\n  beep_s: 0.3\n"
      << "stimulus_s: 0.5\ninter_stimulus_s: [0.4, 0.6]\nclassify: false\n";
    if (!o) return makeError(ErrorCode::kIo, "cannot write " + protocol.string());
  }
  RunConfig rc;
  rc.protocol_file = protocol;
  rc.rig_file = c.rig_file;
  rc.root = dir;
  rc.participant = "check";
  rc.session = 1;
  rc.speed = c.speed;
  rc.seed = c.seed;
  rc.expect_displayed = c.expect_displayed;
  rc.timing_check = true;
  rc.monitor = c.monitor;
  auto run = Run::open(rc);
  if (!run) return run.error();
  t->run_ = std::move(*run);
  return t;
}

Result<TimingCheckOutcome> TimingCheck::start() {
  auto out = run_->start();
  if (!out) return out.error();
  if (out->aborted) return makeError(ErrorCode::kAborted, "the timing check was aborted");
  TimingCheckOutcome o;
  o.rig = rig_.name;
  o.date = localDate();
  o.recording = out->files.eeg;
  if (!out->timing)  // the run measured itself (a rig with sensors: open() refused any other)
    return out->timing_error ? *out->timing_error : Error{ErrorCode::kIo, "the check's run was not measured"};
  o.timing = std::move(*out->timing);
  const rig::TimingCheckLimits& l = rig_.sensors.check;
  o.display_limit_ms = l.display_jitter_ms.value_or(1000.0 / rig_.sensors.simulated.refresh_hz);
  o.audio_limit_ms = l.audio_jitter_ms;
  char b[200];
  for (const auto& e : o.timing.events) {
    const double limit = e.event_type == "beep" ? o.audio_limit_ms : o.display_limit_ms;
    if (e.lag.n < 2) {
      o.failures.push_back(e.event_type + ": no onsets paired on " + e.channel);
      continue;
    }
    if (e.lag.sd > limit) {
      std::snprintf(b, sizeof b, "%s jitter %.2f ms (SD) over the limit of %.2f ms", e.event_type.c_str(), e.lag.sd, limit);
      o.failures.emplace_back(b);
    }
    if (e.missed > 0 || e.extra > 0) {
      std::snprintf(b, sizeof b, "%s: %d missed and %d extra onsets on %s", e.event_type.c_str(), e.missed, e.extra, e.channel.c_str());
      o.failures.emplace_back(b);
    }
  }
  if (rig_.sensors.photodiode && o.timing.events.empty()) o.failures.emplace_back("nothing measured");
  o.passed = o.failures.empty();
  o.verdict_file = timingChecksDir(config_.root) / (o.date + "_" + slug(rig_.name) + "_run-" + std::to_string(out->run) + ".json");
  try {
    session::writeJsonFile(o.verdict_file, timingCheckJson(o));
  } catch (const std::exception& e) {
    return makeError(ErrorCode::kIo, "cannot write " + o.verdict_file.string() + ": " + e.what());
  }
  return o;
}

}  // namespace sabci::study
