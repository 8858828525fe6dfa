#include "sabci/protocol/protocol.hpp"

#include <algorithm>
#include <random>

#include "common/yaml_file.hpp"

namespace sabci::protocol {

int Protocol::stimulusCount() const {
  int n = 0;
  for (const auto& [c, k] : classes) n += k;
  return n;
}

std::string_view paneName(ParticipantPane p) {
  switch (p) {
    case ParticipantPane::kStimulus: return "stimulus";
    case ParticipantPane::kAxis: return "axis";
    case ParticipantPane::kRobot: return "robot";
    case ParticipantPane::kCamera: return "camera";
  }
  return "?";
}

std::vector<ParticipantPane> defaultParticipantView(Bci bci) {
  using P = ParticipantPane;
  switch (bci) {
    case Bci::kProcessControl: return {P::kStimulus, P::kAxis, P::kRobot};  // Figure 10
    case Bci::kGoalSelection: return {P::kStimulus, P::kCamera};            // Figure 11
    case Bci::kAny: break;
  }
  return {P::kStimulus};  // training: the stimulus only (section 3.1)
}

bool Protocol::cued() const {
  return std::all_of(classes.begin(), classes.end(), [](const auto& c) { return c.first.cued(); });
}

Protocol parseProtocol(const std::string& text, const std::string& name) {
  const YamlFile f = YamlFile::parse(text, name);
  const YAML::Node& r = f.root();
  f.allowOnly(r, {"name", "bci", "baseline_s", "runs_per_session", "stimuli", "pre_stimulus", "stimulus_s",
                  "inter_stimulus_s", "classify", "ask_intent", "home_mm", "target_mm", "participant_view",
                  "participant_coordinates"},
              "");
  Protocol p;
  p.file = name;
  p.name = f.get<std::string>(r, "name", "name");
  const auto bci = f.get<std::string>(r, "bci", "bci");
  if (const auto b = parseBci(bci)) p.bci = *b;
  else f.fail(r["bci"], "bci", "expected any, process-control or goal-selection");
  auto duration = [&](const YAML::Node& map, const char* key, const std::string& field, double fallback) {
    const double v = f.get<double>(map, key, field, fallback);
    if (!(v >= 0)) f.fail(map[key] ? map[key] : map, field, "must not be negative");
    if (!(v <= kMaxDuration_s))
      f.fail(map[key] ? map[key] : map, field, "must be at most " + std::to_string(static_cast<int>(kMaxDuration_s)) + " s");
    return v;
  };
  p.baseline_s = duration(r, "baseline_s", "baseline_s", p.baseline_s);
  p.runs_per_session = f.get<int>(r, "runs_per_session", "runs_per_session", 1);
  if (p.runs_per_session < 1 || p.runs_per_session > kMaxRuns)
    f.fail(r["runs_per_session"], "runs_per_session", "must be 1.." + std::to_string(kMaxRuns));

  const YAML::Node st = f.require(r, "stimuli", "stimuli");
  f.allowOnly(st, {"total", "classes", "order"}, "stimuli");
  const YAML::Node cl = f.require(st, "classes", "stimuli.classes");
  f.requireMap(cl, "stimuli.classes");
  for (const auto& kv : cl) {
    const std::string c = kv.first.Scalar(), field = "stimuli.classes." + c;
    const std::optional<Cue> cue = parseCue(c);
    if (!cue) f.fail(kv.first, field, "unknown class (LHIM, RHIM, REST, IMAGINE)");
    const int n = f.as<int>(kv.second, field);
    if (n < 0) f.fail(kv.second, field, "must not be negative");
    if (n > kMaxStimuli) f.fail(kv.second, field, "must be at most " + std::to_string(kMaxStimuli));
    p.classes.emplace_back(*cue, n);
    if (p.stimulusCount() > kMaxStimuli)
      f.fail(kv.second, field, "the classes add up to more than " + std::to_string(kMaxStimuli) + " stimuli");
  }
  if (p.stimulusCount() == 0) f.fail(cl, "stimuli.classes", "no stimuli");
  if (!p.cued() && p.classes.size() > 1) f.fail(cl, "stimuli.classes", "IMAGINE (uncued) cannot be mixed with cued classes");
  if (st["total"]) {
    const int total = f.get<int>(st, "total", "stimuli.total");
    if (total != p.stimulusCount())
      f.fail(st["total"], "stimuli.total",
             "is " + std::to_string(total) + " but the classes add up to " + std::to_string(p.stimulusCount()));
  }
  const auto order = f.get<std::string>(st, "order", "stimuli.order", "seeded-random");
  if (order == "seeded-random") p.order = Order::kSeededRandom;
  else if (order == "fixed") p.order = Order::kFixed;
  else f.fail(st["order"], "stimuli.order", "expected seeded-random or fixed");

  if (const YAML::Node pre = r["pre_stimulus"]) {
    f.allowOnly(pre, {"cross_s", "beep_s"}, "pre_stimulus");
    p.cross_s = duration(pre, "cross_s", "pre_stimulus.cross_s", p.cross_s);
    p.beep_s = duration(pre, "beep_s", "pre_stimulus.beep_s", 0.0);
  }
  p.stimulus_s = duration(r, "stimulus_s", "stimulus_s", p.stimulus_s);
  if (p.stimulus_s <= 0) f.fail(r["stimulus_s"], "stimulus_s", "must be positive");
  if (const YAML::Node isi = r["inter_stimulus_s"]) {
    if (isi.IsSequence()) {
      if (isi.size() != 2) f.fail(isi, "inter_stimulus_s", "expected [min, max] seconds");
      p.inter_stimulus_min_s = f.as<double>(isi[0], "inter_stimulus_s");
      p.inter_stimulus_max_s = f.as<double>(isi[1], "inter_stimulus_s");
    } else {
      p.inter_stimulus_min_s = p.inter_stimulus_max_s = f.as<double>(isi, "inter_stimulus_s");
    }
    if (!(p.inter_stimulus_min_s >= 0)) f.fail(isi, "inter_stimulus_s", "must not be negative");
    if (!(p.inter_stimulus_max_s <= kMaxDuration_s))
      f.fail(isi, "inter_stimulus_s", "must be at most " + std::to_string(static_cast<int>(kMaxDuration_s)) + " s");
    if (p.inter_stimulus_max_s < p.inter_stimulus_min_s) f.fail(isi, "inter_stimulus_s", "max is below min");
  }
  p.classify = f.get<bool>(r, "classify", "classify", false);
  p.ask_intent = f.get<bool>(r, "ask_intent", "ask_intent", false);
  if (p.ask_intent && p.cued()) f.fail(r["ask_intent"], "ask_intent", "only uncued (IMAGINE) protocols ask for the intent");
  auto point = [&](const char* key) -> std::optional<Eigen::Vector3d> {
    const YAML::Node n = r[key];
    if (!n) return std::nullopt;
    if (!n.IsSequence() || n.size() != 3) f.fail(n, key, "expected [x, y, z] mm");
    const Eigen::Vector3d v(f.as<double>(n[0], key), f.as<double>(n[1], key), f.as<double>(n[2], key));
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > 10000) f.fail(n, key, "expected finite coordinates within ±10 m");
    return v;
  };
  p.home_mm = point("home_mm");
  p.target_mm = point("target_mm");

  p.participant_coordinates = f.get<bool>(r, "participant_coordinates", "participant_coordinates", false);
  p.participant_view = defaultParticipantView(p.bci);
  if (const YAML::Node v = r["participant_view"]) {
    if (!v.IsSequence() || v.size() == 0) f.fail(v, "participant_view", "expected a list of panes, the stimulus first");
    p.participant_view.clear();
    for (const auto& n : v) {
      const std::string pane = f.as<std::string>(n, "participant_view");
      std::optional<ParticipantPane> which;
      for (auto c : {ParticipantPane::kStimulus, ParticipantPane::kAxis, ParticipantPane::kRobot, ParticipantPane::kCamera})
        if (pane == paneName(c)) which = c;
      if (!which) f.fail(n, "participant_view", "unknown pane '" + pane + "' (stimulus, axis, robot, camera)");
      if (std::find(p.participant_view.begin(), p.participant_view.end(), *which) != p.participant_view.end())
        f.fail(n, "participant_view", "'" + pane + "' is listed twice");
      if (*which == ParticipantPane::kAxis && p.bci != Bci::kProcessControl)
        f.fail(n, "participant_view", "the axis pane belongs to process-control protocols");
      if (*which != ParticipantPane::kStimulus && p.bci == Bci::kAny)
        f.fail(n, "participant_view", "a training (bci: any) protocol opens no robot or camera: only 'stimulus'");
      p.participant_view.push_back(*which);
    }
    if (p.participant_view.front() != ParticipantPane::kStimulus)
      f.fail(v, "participant_view", "the stimulus comes first (it is always shown)");
  }
  return p;
}

Protocol loadProtocol(const std::filesystem::path& file) { return parseProtocol(YamlFile::readText(file), file.string()); }

std::vector<Cue> stimulusOrder(const Protocol& p, std::uint64_t seed) {
  std::vector<Cue> s;
  for (const auto& [c, n] : p.classes)
    for (int i = 0; i < n; ++i) s.push_back(c);
  if (p.order == Order::kSeededRandom) {
    std::mt19937_64 rng(seed);
    std::shuffle(s.begin(), s.end(), rng);
  }
  return s;
}

}  // namespace sabci::protocol
