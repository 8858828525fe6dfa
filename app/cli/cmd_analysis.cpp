// sabci-cli p300 | report (CLI.md, "EEG, training, sessions"; the paper's section 3.6).
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli.hpp"
#include "sabci/analysis/p300.hpp"
#include "sabci/analysis/report.hpp"
#include "sabci/common/vocabulary.hpp"
#include "sabci/decode/epochs.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

json anovaJson(const analysis::FatigueStats& st) {
  json one = json::object(), two = json::object();
  for (const auto& [ch, c] : st.one_way)
    one[ch] = {{"latency", {{"F", c.latency_f}, {"p", c.latency_p}, {"df", {c.df_trial, c.df_error}}}},
               {"amplitude", {{"F", c.amplitude_f}, {"p", c.amplitude_p}, {"df", {c.df_trial, c.df_error}}}}};
  for (const auto& [measure, factors] : st.two_way)
    for (const auto& [factor, f] : factors)
      two[measure][factor] = {{"F", f.f}, {"p", f.p}, {"df", {f.df, st.df_error_two_way}}};
  return {{"anova1", one}, {"anova2", two}};
}

int runP300(const Args& a) {
  analysis::P300Settings s;
  s.channels = splitList(a.get("channels", "O1,O2,Pz"));
  if (s.channels.empty()) throw UsageError("--channels: at least one channel");
  auto map = decode::parseEventMap(a.get("events", "IMAGINE=IMAGINE"));
  if (!map) throw UsageError("--events: " + map.error().message);
  auto inputs = eeg::expandInputs(a.positional());
  if (!inputs) throw UsageError(inputs.error().message);

  auto rows = analysis::p300Rows(*inputs, *map, s);
  if (!rows) return fail(a, rows.error());
  if (rows->empty()) return fail(a, kUsage, "no recording holds the mapped events (" + a.get("events", "IMAGINE=IMAGINE") + ")");
  if (const auto csv = a.get("csv")) {
    std::ofstream out(*csv);
    if (out) analysis::writeP300Csv(out, *rows);
    if (!out) return fail(a, kRuntime, "cannot write " + *csv);
  }
  // ANOVA per subject and class (the paper: per subject; sessions are the replicates).
  // Per subject, task and class (a subject's uncued runs of one BCI, as in the paper).
  std::set<std::tuple<std::string, std::string, std::string>> groups;
  for (const auto& r : *rows) groups.insert({r.subject, r.task, r.cls});
  json subjects = json::object(), first;
  std::string anova_error;
  struct Group {
    std::string subject, task, cls;
    Result<analysis::FatigueStats> stats;
  };
  std::vector<Group> stats;
  for (const auto& [subject, task, cls] : groups) {
    const std::string key = task.empty() ? cls : task + ":" + cls;
    auto st = analysis::fatigueStats(*rows, subject, cls, task);
    if (!st) {
      subjects[subject][key] = {{"error", st.error().message}};
      if (anova_error.empty()) anova_error = st.error().message;
    } else {
      subjects[subject][key] = anovaJson(*st);
      if (first.is_null()) first = anovaJson(*st);
    }
    stats.push_back({subject, task, cls, std::move(st)});
  }
  if (a.json()) {
    json per = json::array();
    for (const auto& r : *rows)
      per.push_back({{"subject", r.subject},
                     {"session", r.session},
                     {"trial", r.trial},
                     {"channel", r.channel},
                     {"class", r.cls},
                     {"task", r.task},
                     {"amplitude_uv", r.amplitude_uv},
                     {"latency_ms", r.latency_ms},
                     {"epochs", r.epochs}});
    json j = {{"per_trial", per}, {"subjects", subjects}};
    j["anova1"] = first.is_null() ? json::object() : first["anova1"];
    j["anova2"] = first.is_null() ? json::object() : first["anova2"];
    if (first.is_null()) j["anova_error"] = anova_error;
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  // A table people read: each row with its task; then the ANOVAs, one block per subject, task and
  // class, as a paper reports them (F(df, df) and p), never raw JSON (--json gives that).
  std::printf("%-8s %-16s %-7s %-5s %-8s %-9s %12s %10s %6s\n", "subject", "task", "session", "trial", "channel",
              "class", "amplitude_uv", "latency_ms", "epochs");
  for (const auto& r : *rows)
    std::printf("%-8s %-16s %-7d %-5d %-8s %-9s %12.2f %10.0f %6d\n", r.subject.c_str(),
                taskText(r.task).c_str(), r.session, r.trial, r.channel.c_str(), r.cls.c_str(),
                r.amplitude_uv, r.latency_ms, r.epochs);
  for (const auto& g : stats) {
    std::printf("\nANOVA, subject %s, %s, %s:", g.subject.c_str(), taskText(g.task).c_str(), g.cls.c_str());
    if (!g.stats) {
      std::printf(" none (%s)\n", g.stats.error().message.c_str());
      continue;
    }
    const analysis::FatigueStats& st = *g.stats;
    std::printf(" trials as factor, %zu sessions as replicates\n", st.sessions.size());
    std::printf("  %-10s %-22s %-22s\n", "one-way", "latency", "amplitude");
    for (const auto& [ch, c] : st.one_way) {
      char lat[64], amp[64];
      std::snprintf(lat, sizeof lat, "F(%d,%d) = %.2f, p = %.3f", c.df_trial, c.df_error, c.latency_f, c.latency_p);
      std::snprintf(amp, sizeof amp, "F(%d,%d) = %.2f, p = %.3f", c.df_trial, c.df_error, c.amplitude_f, c.amplitude_p);
      std::printf("  %-10s %-22s %-22s\n", ch.c_str(), lat, amp);
    }
    for (const auto& [measure, factors] : st.two_way)
      for (const auto& [factor, f] : factors)
        std::printf("  two-way, %s: %-12s F(%d,%d) = %.2f, p = %.3f\n", measure.c_str(), factor.c_str(), f.df,
                    st.df_error_two_way, f.f, f.p);
  }
  return kOk;
}

int runReport(const Args& a) {
  const auto out = a.get("out");
  if (!out) throw UsageError("--out DIR is required");
  auto r = analysis::writeReport(a.positional()[0], *out);
  if (!r) return fail(a, r.error());
  std::printf("%s (%d runs, %zu P300 rows)\n", r->index.c_str(), r->runs, r->p300_rows);
  return kOk;
}

}  // namespace

Command analysisP300() {
  Command c;
  c.name = "p300";
  c.summary = "P300 amplitude and latency per trial, one- and two-way ANOVA (mental fatigue)";
  c.usage = "INPUT... [--channels O1,O2,Pz] [--events MAP] [--csv OUT.csv] [--json]";
  c.options = {{"channels", "LIST", "channels to measure (default O1,O2,Pz)"},
               {"events", "MAP", "events to epoch at -> class (default IMAGINE=IMAGINE, the uncued stimuli)"},
               {"csv", "OUT.csv", "subject,session,trial,channel,amplitude_uv,latency_ms,class,epochs,task"},
               {"json", "", "JSON output"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runP300;
  return c;
}

Command analysisReport() {
  Command c;
  c.name = "report";
  c.summary = "HTML report of a study: performance per session, P300 waveforms and fatigue statistics";
  c.usage = "ROOT --out DIR";
  c.options = {{"out", "DIR", "folder for index.html, its figures (SVG) and the CSV behind each"}};
  c.minPositional = c.maxPositional = 1;
  c.positionalInputs = true;
  c.run = runReport;
  return c;
}

}  // namespace sabci::cli
