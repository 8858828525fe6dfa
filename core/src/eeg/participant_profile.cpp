#include "sabci/eeg/participant_profile.hpp"

#include <algorithm>

#include "common/yaml_file.hpp"
#include "sabci/common/format.hpp"
#include "sabci/common/paths.hpp"

namespace sabci::eeg {

ParticipantProfile ParticipantProfile::forSession(int number) const {
  ParticipantProfile p = *this;
  p.session = std::max(number, 1);
  if (sessions.empty() || number < 1) return p;
  const SessionProfile& s = sessions[static_cast<std::size_t>(std::min<int>(number, static_cast<int>(sessions.size())) - 1)];
  if (s.erd_depth) p.erd_depth = *s.erd_depth;
  if (s.consistency) p.consistency = *s.consistency;
  if (s.online_consistency) p.online_consistency = *s.online_consistency;
  if (s.fatigue_amplitude_per_repetition) p.fatigue_amplitude_per_repetition = *s.fatigue_amplitude_per_repetition;
  if (s.fatigue_latency_ms_per_repetition) p.fatigue_latency_ms_per_repetition = *s.fatigue_latency_ms_per_repetition;
  return p;
}

namespace {
ParticipantProfile loadProfile(const std::filesystem::path& file, int depth) {
  const YamlFile f = YamlFile::load(file);
  const YAML::Node& r = f.root();
  f.allowOnly(r, {"name", "extends", "motor_imagery", "rhythms", "p300", "artefacts", "eyes", "sessions", "shift"}, "");
  ParticipantProfile p;
  if (r["extends"]) {
    const auto base = f.get<std::string>(r, "extends", "extends", "");
    if (depth >= 4) f.fail(r["extends"], "extends", "a chain of more than 4 profiles");
    if (base.empty() || base.find_first_of("/\\.") != std::string::npos)
      f.fail(r["extends"], "extends", "expected the name of a profile in resources/participants");
    const auto path = file.parent_path() / (base + ".yaml");
    if (!std::filesystem::exists(path)) f.fail(r["extends"], "extends", "no profile " + path.string());
    p = loadProfile(path, depth + 1);
  }
  p.name = f.get<std::string>(r, "name", "name", file.stem().string());
  auto num = [&](const YAML::Node& map, const char* key, const std::string& prefix, double fallback, double lo,
                 double hi) {
    const std::string field = prefix + "." + key;
    const double v = f.get<double>(map, key, field, fallback);
    if (!(v >= lo && v <= hi))
      f.fail(map[key] ? map[key] : map, field, "must be between " + decimal(lo) + " and " + decimal(hi));
    return v;
  };
  if (const YAML::Node m = r["motor_imagery"]) {
    f.allowOnly(m, {"erd_depth", "consistency", "online_consistency", "erd_onset_s"}, "motor_imagery");
    p.erd_depth = num(m, "erd_depth", "motor_imagery", p.erd_depth, 0, 1);
    p.consistency = num(m, "consistency", "motor_imagery", p.consistency, 0, 1);
    if (m["online_consistency"]) p.online_consistency = num(m, "online_consistency", "motor_imagery", 0.0, 0, 1);
    p.erd_onset_s = num(m, "erd_onset_s", "motor_imagery", p.erd_onset_s, 0, 3);
  }
  if (const YAML::Node m = r["rhythms"]) {
    f.allowOnly(m, {"mu_hz", "beta_hz", "alpha_hz", "background_uv", "mu_uv", "beta_uv", "alpha_uv"}, "rhythms");
    p.mu_hz = num(m, "mu_hz", "rhythms", p.mu_hz, 6, 15);
    p.beta_hz = num(m, "beta_hz", "rhythms", p.beta_hz, 14, 35);
    p.alpha_hz = num(m, "alpha_hz", "rhythms", p.alpha_hz, 7, 13);
    p.background_uv = num(m, "background_uv", "rhythms", p.background_uv, 0, 200);
    p.mu_uv = num(m, "mu_uv", "rhythms", p.mu_uv, 0, 200);
    p.beta_uv = num(m, "beta_uv", "rhythms", p.beta_uv, 0, 200);
    p.alpha_uv = num(m, "alpha_uv", "rhythms", p.alpha_uv, 0, 200);
  }
  if (const YAML::Node m = r["p300"]) {
    f.allowOnly(m, {"amplitude_uv", "latency_ms", "width_ms", "jitter_ms", "fatigue_amplitude_per_repetition",
                    "fatigue_latency_ms_per_repetition"},
                "p300");
    p.p300_uv = num(m, "amplitude_uv", "p300", p.p300_uv, 0, 100);
    p.p300_latency_ms = num(m, "latency_ms", "p300", p.p300_latency_ms, 150, 700);
    p.p300_width_ms = num(m, "width_ms", "p300", p.p300_width_ms, 20, 300);
    p.p300_jitter_ms = num(m, "jitter_ms", "p300", p.p300_jitter_ms, 0, 200);
    p.fatigue_amplitude_per_repetition =
        num(m, "fatigue_amplitude_per_repetition", "p300", p.fatigue_amplitude_per_repetition, -0.25, 0.25);
    p.fatigue_latency_ms_per_repetition =
        num(m, "fatigue_latency_ms_per_repetition", "p300", p.fatigue_latency_ms_per_repetition, -50, 100);
  }
  if (const YAML::Node m = r["artefacts"]) {
    f.allowOnly(m, {"blink_rate_hz", "blink_uv", "emg_rate_hz", "emg_uv", "line_hz", "line_uv", "drift_uv"},
                "artefacts");
    p.blink_rate_hz = num(m, "blink_rate_hz", "artefacts", p.blink_rate_hz, 0, 2);
    p.blink_uv = num(m, "blink_uv", "artefacts", p.blink_uv, 0, 500);
    p.emg_rate_hz = num(m, "emg_rate_hz", "artefacts", p.emg_rate_hz, 0, 2);
    p.emg_uv = num(m, "emg_uv", "artefacts", p.emg_uv, 0, 200);
    p.line_hz = num(m, "line_hz", "artefacts", p.line_hz, 0, 70);
    if (p.line_hz != 0 && p.line_hz != 50 && p.line_hz != 60) f.fail(m["line_hz"], "artefacts.line_hz", "must be 50 or 60 (or 0: none)");
    p.line_uv = num(m, "line_uv", "artefacts", p.line_uv, 0, 200);
    p.drift_uv = num(m, "drift_uv", "artefacts", p.drift_uv, 0, 500);
  }
  if (const YAML::Node m = r["eyes"]) {
    f.allowOnly(m, {"follow_cue", "saccade_uv", "refixation_hz"}, "eyes");
    p.eyes_follow_cue = num(m, "follow_cue", "eyes", p.eyes_follow_cue, 0, 1);
    p.saccade_uv = num(m, "saccade_uv", "eyes", p.saccade_uv, 0, 1000);
    p.refixation_hz = num(m, "refixation_hz", "eyes", p.refixation_hz, 0, 5);
  }
  if (const YAML::Node m = r["shift"]) {
    f.allowOnly(m, {"cap_deg", "gain_sd", "background_sd"}, "shift");
    p.shift.cap_deg = num(m, "cap_deg", "shift", p.shift.cap_deg, 0, 30);
    p.shift.gain_sd = num(m, "gain_sd", "shift", p.shift.gain_sd, 0, 1);
    p.shift.background_sd = num(m, "background_sd", "shift", p.shift.background_sd, 0, 1);
  }
  if (const YAML::Node list = r["sessions"]) {
    p.sessions.clear();
    if (!list.IsSequence() || list.size() > 100) f.fail(list, "sessions", "expected a list of at most 100 sessions");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node m = list[i];
      const std::string prefix = "sessions[" + std::to_string(i) + "]";
      f.requireMap(m, prefix);
      f.allowOnly(m, {"erd_depth", "consistency", "online_consistency", "fatigue_amplitude_per_repetition",
                      "fatigue_latency_ms_per_repetition"},
                  prefix);
      SessionProfile s;
      auto opt = [&](const char* key, double lo, double hi) -> std::optional<double> {
        if (!m[key]) return std::nullopt;
        return num(m, key, prefix, 0.0, lo, hi);
      };
      s.erd_depth = opt("erd_depth", 0, 1);
      s.consistency = opt("consistency", 0, 1);
      s.online_consistency = opt("online_consistency", 0, 1);
      s.fatigue_amplitude_per_repetition = opt("fatigue_amplitude_per_repetition", -0.25, 0.25);
      s.fatigue_latency_ms_per_repetition = opt("fatigue_latency_ms_per_repetition", -50, 100);
      p.sessions.push_back(s);
    }
  }
  return p;
}
}  // namespace

ParticipantProfile loadProfile(const std::filesystem::path& file) { return loadProfile(file, 0); }

ParticipantProfile loadProfileByName(const std::string& name) {
  return loadProfile(paths::resourcesDir() / "participants" / (name + ".yaml"));
}

}  // namespace sabci::eeg
