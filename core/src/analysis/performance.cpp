#include "sabci/analysis/performance.hpp"

#include <Eigen/Core>
#include <fstream>
#include <map>
#include <sstream>

#include "common/parse_number.hpp"
#include "sabci/common/load_error.hpp"

namespace sabci::analysis {

RunPerformance runPerformance(const protocol::Protocol& p, const std::vector<protocol::TrialDecision>& decisions,
                              const std::vector<protocol::ActionReport>& actions) {
  RunPerformance r;
  if (p.cued() || p.bci == protocol::Bci::kAny) {
    r.measure = "% of stimuli classified as cued";
    for (const auto& d : decisions) {
      ++r.stimuli;
      r.hits += d.decision.cls && d.decision.cls == d.cue.cls;
    }
  } else if (p.bci == protocol::Bci::kGoalSelection) {
    r.measure = "% of stimuli whose decision agrees with the stated intent";
    for (const auto& d : decisions) {
      ++r.stimuli;
      r.hits += d.intent && d.decision == *d.intent;
    }
  } else {
    r.measure = "% of stimuli that moved the effector closer to the target or changed the axis to y";
    std::map<int, const protocol::ActionReport*> by_trial;
    for (const auto& a : actions)
      if (a.trial > 0) by_trial[a.trial] = &a;
    for (const auto& d : decisions) {
      ++r.stimuli;
      auto it = by_trial.find(d.trial);
      if (it == by_trial.end()) continue;
      const auto& a = *it->second;
      const bool closer = a.ok && a.moved && a.distance_after_mm >= 0 && a.distance_after_mm < a.distance_before_mm;
      const bool to_y = a.axis_after == Axis::kY && a.axis_before != Axis::kY;
      r.hits += closer || to_y;
    }
  }
  return r;
}

std::vector<std::map<std::string, std::string>> readTsv(const std::filesystem::path& file) {
  std::vector<std::map<std::string, std::string>> rows;
  std::ifstream in(file);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, '\t')) cells.push_back(c);
    return cells;
  };
  if (!std::getline(in, line)) return rows;
  const auto header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) r[header[i]] = cells[i];
    rows.push_back(std::move(r));
  }
  return rows;
}

RunPerformance performanceFromFiles(const protocol::Protocol& p, const std::filesystem::path& events_tsv,
                                    const std::filesystem::path& decisions_tsv) {
  // Rebuild what the run knew from its files, then apply the same definition.
  std::vector<protocol::TrialDecision> decisions;
  int line = 1;  // the header
  for (const auto& r : readTsv(decisions_tsv)) {
    ++line;
    auto field = [&](const char* key) -> const std::string& {
      const auto it = r.find(key);
      if (it == r.end()) throw LoadError(decisions_tsv.string(), line, key, "missing");
      return it->second;
    };
    auto bad = [&](const char* key) { return LoadError(decisions_tsv.string(), line, key, "'" + field(key) + "' is not valid here"); };
    protocol::TrialDecision d;
    const auto trial = parse::integer(field("trial"), 0, 1000000);
    if (!trial) throw bad("trial");
    d.trial = static_cast<int>(*trial);
    const auto cue = parseCue(field("cue"));
    const auto decision = parseDecision(field("decision"));
    if (!cue) throw bad("cue");
    if (!decision) throw bad("decision");
    d.cue = *cue;
    d.decision = *decision;
    if (field("intent") != "n/a") {
      d.intent = parseMiClass(field("intent"));
      if (!d.intent) throw bad("intent");
    }
    decisions.push_back(d);
  }
  std::vector<protocol::ActionReport> actions;
  if (p.bci == protocol::Bci::kProcessControl && !p.cued()) {
    Eigen::Vector3d pos = p.home_mm.value_or(Eigen::Vector3d(0, 155.5, 284.3));
    const Eigen::Vector3d target = p.target_mm.value_or(Eigen::Vector3d(0, 300, -49));
    int trial = 0;
    for (const auto& e : readTsv(events_tsv)) {
      if (e.at("trial_type") != "action") continue;
      protocol::ActionReport a;
      a.trial = ++trial;
      const std::string v = e.at("value");
      a.distance_before_mm = (pos - target).norm();
      a.axis_before = a.axis_after = std::nullopt;
      if (v.rfind("step ", 0) == 0 && v.size() > 6) {
        a.ok = v.find(" (") == std::string::npos;  // refused steps carry their reason in brackets
        if (a.ok) {
          const int axis = v[5] == 'x' ? 0 : v[5] == 'y' ? 1 : 2;
          const auto step = parse::real(v.substr(6, v.find(' ', 6) - 6), -1000, 1000);
          if (!step) throw LoadError(events_tsv.string(), 0, "value", "'" + v + "' is not a step of the arm");
          pos[axis] += *step;
          a.moved = true;
        }
      } else if (v.rfind("axis ", 0) == 0 && v.size() >= 9) {
        a.axis_before = parseAxis(v.substr(5, 1));
        a.axis_after = parseAxis(v.substr(v.size() - 1));
      }
      a.distance_after_mm = (pos - target).norm();
      actions.push_back(a);
    }
  }
  return runPerformance(p, decisions, actions);
}

}  // namespace sabci::analysis
