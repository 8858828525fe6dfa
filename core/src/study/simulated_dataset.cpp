#include "sabci/study/simulated_dataset.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "sabci/common/paths.hpp"
#include "sabci/study/run.hpp"

namespace sabci::study {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

std::string subjectLabel(int index, int participants) {
  const int digits = std::max(3, static_cast<int>(std::to_string(participants).size()));
  std::string s = std::to_string(index);
  return std::string(static_cast<std::size_t>(std::max(0, digits - static_cast<int>(s.size()))), '0') + s;
}

eeg::ParticipantProfile spreadProfile(const eeg::ParticipantProfile& base, int index, std::uint64_t seed, int sessions) {
  // one stream per participant: adding participants does not change the earlier ones
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) * 0xBF58476D1CE4E5B9ull);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto around = [&](double mean, double sd, double lo, double hi) { return std::clamp(mean + sd * n01(rng), lo, hi); };
  auto scaled = [&](double v, double sd) { return v * std::exp(sd * n01(rng)); };
  eeg::ParticipantProfile p = base;
  p.name = "sub-" + std::to_string(index);
  // motor-imagery skill: about one in six with an ERD too weak or too rare to decode (the field's
  // 15-30 % without control), most moderate, a few strong
  p.erd_depth = around(base.erd_depth, 0.2, 0.0, 0.9);
  p.consistency = around(base.consistency, 0.12, 0.3, 0.98);
  p.mu_hz = around(base.mu_hz, 1.0, 8.0, 13.0);
  p.beta_hz = around(base.beta_hz, 2.5, 16.0, 30.0);
  p.alpha_hz = around(base.alpha_hz, 0.8, 8.0, 12.0);
  p.background_uv = scaled(base.background_uv, 0.2);
  p.mu_uv = scaled(base.mu_uv, 0.25);
  p.beta_uv = scaled(base.beta_uv, 0.25);
  p.alpha_uv = scaled(base.alpha_uv, 0.3);
  p.p300_uv = scaled(base.p300_uv, 0.25);
  p.p300_latency_ms = around(base.p300_latency_ms, 30, 250, 450);
  p.sessions.clear();
  if (sessions > 1) {
    // later days: the cap elsewhere, the skill a little different
    p.shift.cap_deg = around(5.0, 2.0, 1.0, 10.0);
    p.shift.gain_sd = 0.1;
    p.shift.background_sd = 0.1;
    p.sessions.emplace_back();  // session 1 as drawn
    for (int s = 2; s <= sessions; ++s) {
      eeg::SessionProfile sp;
      sp.erd_depth = std::clamp(p.erd_depth * std::exp(0.15 * n01(rng)), 0.0, 0.9);
      p.sessions.push_back(sp);
    }
  }
  return p;
}

std::string profileYaml(const eeg::ParticipantProfile& p) {
  std::string y = "# A simulated participant of sabci-cli simulate-dataset (study/simulated_dataset.hpp)\n";
  y += "name: " + p.name + "\n";
  y += "motor_imagery: {erd_depth: " + num(p.erd_depth) + ", consistency: " + num(p.consistency) +
       (p.online_consistency >= 0 ? ", online_consistency: " + num(p.online_consistency) : std::string()) +
       ", erd_onset_s: " + num(p.erd_onset_s) + "}\n";
  y += "rhythms: {mu_hz: " + num(p.mu_hz) + ", beta_hz: " + num(p.beta_hz) + ", alpha_hz: " + num(p.alpha_hz) +
       ", background_uv: " + num(p.background_uv) + ", mu_uv: " + num(p.mu_uv) + ", beta_uv: " + num(p.beta_uv) +
       ", alpha_uv: " + num(p.alpha_uv) + "}\n";
  y += "p300: {amplitude_uv: " + num(p.p300_uv) + ", latency_ms: " + num(p.p300_latency_ms) + ", width_ms: " +
       num(p.p300_width_ms) + ", jitter_ms: " + num(p.p300_jitter_ms) + ", fatigue_amplitude_per_repetition: " +
       num(p.fatigue_amplitude_per_repetition) + ", fatigue_latency_ms_per_repetition: " +
       num(p.fatigue_latency_ms_per_repetition) + "}\n";
  y += "artefacts: {blink_rate_hz: " + num(p.blink_rate_hz) + ", blink_uv: " + num(p.blink_uv) + ", emg_rate_hz: " +
       num(p.emg_rate_hz) + ", emg_uv: " + num(p.emg_uv) + ", line_hz: " + num(p.line_hz) + ", line_uv: " +
       num(p.line_uv) + ", drift_uv: " + num(p.drift_uv) + "}\n";
  y += "eyes: {follow_cue: " + num(p.eyes_follow_cue) + ", saccade_uv: " + num(p.saccade_uv) +
       ", refixation_hz: " + num(p.refixation_hz) + "}\n";
  if (p.shift.any())
    y += "shift: {cap_deg: " + num(p.shift.cap_deg) + ", gain_sd: " + num(p.shift.gain_sd) + ", background_sd: " +
         num(p.shift.background_sd) + "}\n";
  if (!p.sessions.empty()) {
    y += "sessions:\n";
    for (const auto& s : p.sessions) {
      std::string e;
      auto add = [&](const char* k, const std::optional<double>& v) {
        if (v) e += (e.empty() ? "" : ", ") + std::string(k) + ": " + num(*v);
      };
      add("erd_depth", s.erd_depth);
      add("consistency", s.consistency);
      add("online_consistency", s.online_consistency);
      add("fatigue_amplitude_per_repetition", s.fatigue_amplitude_per_repetition);
      add("fatigue_latency_ms_per_repetition", s.fatigue_latency_ms_per_repetition);
      y += "  - {" + e + "}\n";
    }
  }
  return y;
}

Result<std::unique_ptr<SimulatedDataset>> SimulatedDataset::open(const SimulatedDatasetConfig& c) {
  if (c.participants < 1 || c.participants > 1000) return makeError(ErrorCode::kBadInput, "participants: 1..1000");
  if (c.sessions < 1 || c.sessions > 20) return makeError(ErrorCode::kBadInput, "sessions: 1..20");
  if (c.runs < 1 || c.runs > 20) return makeError(ErrorCode::kBadInput, "runs: 1..20");
  if (c.root.empty()) return makeError(ErrorCode::kBadInput, "no dataset folder given");
  std::unique_ptr<SimulatedDataset> d(new SimulatedDataset());
  d->config_ = c;
  try {
    d->base_ = eeg::loadProfileByName(c.base_profile);
  } catch (const std::exception& e) {
    return makeError(ErrorCode::kBadInput, std::string("base profile: ") + e.what());
  }
  std::error_code ec;
  for (int i = 1; i <= c.participants; ++i)
    if (std::filesystem::exists(c.root / ("sub-" + subjectLabel(i, c.participants)), ec))
      return makeError(ErrorCode::kBadInput, (c.root / ("sub-" + subjectLabel(i, c.participants))).string() +
                                                 " exists: simulate into an empty folder (or one without these subjects)");
  d->progress_.total = c.participants * c.sessions * c.runs;
  d->progress_.step = "not started";
  return d;
}

JobProgress SimulatedDataset::jobProgress() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

Result<SimulatedDatasetOutcome> SimulatedDataset::start() {
  const auto t0 = std::chrono::steady_clock::now();
  SimulatedDatasetOutcome out;
  const auto& c = config_;
  const auto profiles = c.root / "sourcedata" / "sabci-profiles";
  std::error_code ec;
  std::filesystem::create_directories(profiles, ec);
  if (ec) return makeError(ErrorCode::kIo, profiles.string() + ": " + ec.message());
  for (int i = 1; i <= c.participants && !aborted_; ++i) {
    const std::string label = subjectLabel(i, c.participants);
    eeg::ParticipantProfile p = spreadProfile(base_, i, c.seed, c.sessions);
    p.name = "sub-" + label;
    const auto file = profiles / ("sub-" + label + ".yaml");
    {
      std::ofstream f(file);
      f << profileYaml(p);
      if (!f) return makeError(ErrorCode::kIo, "cannot write " + file.string());
    }
    out.subjects.push_back(label);
    out.profile_files.push_back(file);
    ++out.participants;
    for (int s = 1; s <= c.sessions && !aborted_; ++s) {
      for (int r = 1; r <= c.runs && !aborted_; ++r) {
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          progress_.step = "sub-" + label + " ses-" + std::to_string(s) + " run " + std::to_string(r);
        }
        RunConfig rc;
        rc.protocol_file = paths::protocolsDir() / "training.yaml";
        rc.rig_file = paths::defaultRig();
        rc.root = c.root;
        rc.participant = label;
        rc.session = s;
        rc.run = r;
        rc.speed = Speed::kMax;
        rc.seed = c.seed * 1000003ull + static_cast<std::uint64_t>(i) * 1009ull + static_cast<std::uint64_t>(s) * 31ull +
                  static_cast<std::uint64_t>(r);
        rc.sim_profile = file.string();
        auto run = Run::open(rc);
        if (!run) return makeError(run.error().code, "sub-" + label + " ses-" + std::to_string(s) + ": " + run.error().message);
        auto o = (*run)->start();
        if (!o) return makeError(o.error().code, "sub-" + label + " ses-" + std::to_string(s) + ": " + o.error().message);
        ++out.runs;
        const std::lock_guard<std::mutex> lock(mutex_);
        ++progress_.done;
      }
      if (!aborted_) ++out.sessions;
    }
  }
  out.aborted = aborted_;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::lock_guard<std::mutex> lock(mutex_);
  progress_.step = out.aborted ? "aborted" : "done";
  return out;
}

}  // namespace sabci::study
