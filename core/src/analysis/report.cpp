#include "sabci/analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "report_study.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/decode/r2_map.hpp"
#include "sabci/analysis/svg_plot.hpp"

namespace sabci::analysis {

namespace fs = std::filesystem;
using report::RunKind;
using report::Study;
using report::Subject;
using report::TaskP300;

namespace {

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

std::string num(double v, int precision = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string pct(double fraction) { return std::isfinite(fraction) ? num(100 * fraction, 3) + " %" : "n/a"; }

// the mean of `v` (NaN when empty), as decode::meanSd computes it
double mean(const std::vector<double>& v) { return decode::meanSd(v).first; }

void save(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
}

std::string bciText(protocol::Bci b) {
  return b == protocol::Bci::kAny ? std::string(text(b)) + " only" : std::string(text(b));
}

std::string pSpan(double p) { return std::string(p < 0.05 ? "<b class=\"sig\">" : "<span>") + "p=" + num(p) + (p < 0.05 ? "</b>" : "</span>"); }

// Figure 9: the r² map of RHIM against rest (the paper's representative map, l.257: 19 channels,
// 1-70 Hz, from a session's training runs), for every training session: the first of each
// participant shown, the others folded.
void r2Figures(std::ostream& page, const Study& st, const fs::path& out) {
  page << "<h2>Figure 9: r&sup2; maps, RHIM against rest, of each training session (Laplacian, 1-70 Hz, "
          "0.5-3.5 s after the cue)</h2>\n";
  std::map<std::string, std::map<int, std::vector<std::string>>> training;  // subject -> session -> runs
  for (const auto& r : st.runs)
    if (r.kind == RunKind::kTraining) training[r.subject][r.session].push_back(r.eeg.string());
  if (training.empty()) page << "<p>No training runs.</p>\n";
  for (const auto& [subject, sessions] : training) {
    std::vector<std::string> images;
    for (const auto& [session, files] : sessions) {
      auto loaded = decode::loadEpochs(files, decode::kDefaultEventMap, 0.5, 3.5, {"RHIM", "REST"});
      const std::string tag = subject + "_ses-" + std::to_string(session);
      if (!loaded || loaded->epochs.classes.size() != 2) {
        page << "<p>" << html(tag) << ": no r&sup2; map (" << (loaded ? "not both classes" : html(loaded.error().message))
             << ")</p>\n";
        continue;
      }
      const auto& e = loaded->epochs;
      const auto& cls = e.classes;
      const int rhim = static_cast<int>(std::find(cls.begin(), cls.end(), "RHIM") - cls.begin());
      const decode::R2Map m = decode::r2Map(e, rhim, 1 - rhim);
      std::ofstream csv(out / ("fig9_r2_" + tag + ".csv"));
      csv << "channel";
      for (double f : m.freqs_hz) csv << ',' << f;
      csv << '\n';
      std::vector<double> values;
      for (std::size_t c = 0; c < m.channels.size(); ++c) {
        csv << m.channels[c];
        for (Eigen::Index f = 0; f < m.r2.cols(); ++f) {
          const double v = m.r2(static_cast<Eigen::Index>(c), f);
          csv << ',' << v;
          values.push_back(v);
        }
        csv << '\n';
      }
      PlotAxes axes;
      axes.title = subject + ", session " + std::to_string(session) + ": r² RHIM vs rest (" +
                   std::to_string(files.size()) + " training runs, " + std::to_string(e.size()) + " trials)";
      axes.x_label = "frequency (Hz)";
      axes.y_label = "channel";
      const std::string file = "fig9_r2_" + tag + ".svg";
      save(out / file, heatmapSvg(axes, m.channels, m.freqs_hz, values, "r²"));
      images.push_back("<img src=\"" + file + "\" alt=\"" + html(axes.title) + "\">\n");
    }
    for (std::size_t i = 0; i < images.size(); ++i) {
      if (i == 1) page << "<details><summary>" << html(subject) << ": the other sessions</summary>\n";
      page << images[i];
    }
    if (images.size() > 1) page << "</details>\n";
  }
}

// Table III: per participant and training session, each pairwise classifier's features and
// accuracy (the paper, l.261: each pair tested on the recorded training runs, over the trials of its
// two classes), and the general classifier's (the 2-of-3 vote over every trial; mean ± SD over the
// runs, as the paper reports it; beside it the cross-validated accuracy).
void table3(std::ostream& page, const Study& st, const fs::path& out) {
  std::ofstream csv(out / "table3_features.csv");
  csv << "subject,session,pair,channel,band_lo_hz,band_hi_hz,cv_accuracy,training_accuracy,training_sd,training_runs,"
         "pair_accuracy,pair_sd\n";
  page << "<h2>Table III: features (channel, band in Hz) and mean accuracy of the classifiers per training "
          "session</h2>\n<p>Each pairwise classifier tested on the recorded training runs over the trials of its two "
          "classes, and the general classifier (2-of-3 vote) over every trial: mean &plusmn; SD over the runs, as the "
          "paper reports it; the general classifier's cross-validated accuracy beside it.</p>\n"
          "<table><tr><th>participant</th><th>session</th><th>classifier</th><th>features</th><th>training accuracy</th>"
          "<th>CV accuracy</th><th>pipeline</th></tr>\n";
  if (st.models.empty()) page << "<tr><td colspan=\"7\">no run used a model</td></tr>\n";
  auto acc = [](double m, double sd, int runs) {
    return std::isfinite(m) ? pct(m) + " &plusmn; " + num(100 * sd, 3) + " (" + std::to_string(runs) + " runs)"
                            : std::string("n/a");
  };
  for (const auto& sm : st.models) {
    const auto& m = sm.model;
    const auto& clf = *m.classifier;
    const std::size_t np = clf.pairs().size();
    const std::string session = std::to_string(sm.session) + (sm.from_training_runs ? "" : " (used; not trained here)");
    const int rows = static_cast<int>(np) + 1;
    for (std::size_t i = 0; i < np; ++i) {
      const auto& names = m.layout.classes;
      const std::string pname = names[static_cast<std::size_t>(clf.pairs()[i].first)] + " vs " +
                                names[static_cast<std::size_t>(clf.pairs()[i].second)];
      const auto [pm, psd] = decode::meanSdOfPair(m.training_runs, i);
      std::string feats;
      for (const auto& f : clf.pipeline(i).features()) {
        const std::string& ch = m.layout.channels[f.channel];
        feats += (feats.empty() ? "" : ", ") + ch + " (" + num(f.lo_hz) + "-" + num(f.hi_hz) + ")";
        csv << sm.subject << ',' << sm.session << ',' << pname << ',' << ch << ',' << f.lo_hz << ',' << f.hi_hz << ','
            << num(sm.cv_mean, 6) << ',' << num(sm.train_mean, 6) << ',' << num(sm.train_sd, 6) << ',' << sm.train_runs
            << ',' << num(pm, 6) << ',' << num(psd, 6) << '\n';
      }
      if (feats.empty()) feats = "(" + m.pipeline() + ": spatial filters, no band features)";
      page << "<tr>";
      if (i == 0)
        page << "<td rowspan=\"" << rows << "\">" << html(sm.subject) << "</td><td rowspan=\"" << rows << "\">"
             << session << "</td>";
      page << "<td>" << html(pname) << "</td><td style=\"text-align:left\">" << html(feats) << "</td><td>"
           << (sm.train_runs ? acc(pm, psd, sm.train_runs) : std::string("n/a")) << "</td><td>-</td>";
      if (i == 0) page << "<td rowspan=\"" << rows << "\">" << html(m.pipeline()) << "</td>";
      page << "</tr>\n";
    }
    page << "<tr><td><b>general (2 of 3)</b></td><td style=\"text-align:left\">the three above</td><td><b>"
         << (sm.train_runs ? acc(sm.train_mean, sm.train_sd, sm.train_runs) : std::string("n/a")) << "</b></td><td>"
         << pct(sm.cv_mean) << "</td></tr>\n";
  }
  page << "</table>\n";
}

// Figures 13-14: performance per session (mean ± SD over runs) for training, cued and uncued
// runs; Figure 13 the process-control users, Figure 14 the goal-selection users, each participant
// under every BCI they used with only that BCI's runs (training runs under each). The training
// bar is Table III's accuracy at the training session.
void performanceFigures(std::ostream& page, const Study& st, const std::vector<report::Use>& uses, const fs::path& out) {
  {
    std::ofstream csv(out / "performance_runs.csv");
    csv << "subject,session,task,run,kind,performance_percent,hits,stimuli,bci\n";
    for (const auto& r : st.runs)
      csv << r.subject << ',' << r.session << ',' << r.task << ',' << r.run << ',' << report::kindName(r.kind) << ','
          << (r.performance.defined() ? num(r.performance.percent(), 6) : "") << ',' << r.performance.hits << ','
          << r.performance.stimuli << ',' << name(r.protocol.bci) << '\n';
  }
  std::ofstream summary(out / "performance_sessions.csv");
  summary << "subject,session,kind,mean_percent,sd_percent,runs,bci\n";
  std::ostringstream table;
  table << "<h3>Mean performance per session (the numbers of Figures 13-14)</h3>\n<table><tr><th>participant</th>"
           "<th>BCI</th><th>session</th><th>training</th><th>cued</th><th>uncued</th></tr>\n";
  for (const auto bci : {protocol::Bci::kProcessControl, protocol::Bci::kGoalSelection, protocol::Bci::kAny}) {
    const bool training_only = bci == protocol::Bci::kAny;
    const std::string fig = bci == protocol::Bci::kProcessControl ? "13" : bci == protocol::Bci::kGoalSelection ? "14" : "";
    bool any = false;
    for (const auto& u : uses) any |= u.bci == bci;
    if (training_only && !any) continue;  // no heading for participants nobody is
    if (training_only)
      page << "<h2>Participants with training runs only: classifier accuracy per session</h2>\n";
    else
      page << "<h2>Figure " << fig << ": performance of the " << text(bci)
           << " users during training, cued and uncued manipulation runs (mean &plusmn; SD over runs)</h2>\n";
    for (const auto& u : uses) {
      if (u.bci != bci) continue;
      const Subject& s = *u.subject;
      std::vector<std::string> categories;
      for (int k : u.sessions) categories.push_back("session " + std::to_string(k));
      std::map<int, std::map<std::string, std::string>> cells;
      const std::string who = training_only ? s.id : u.label();
      for (const RunKind kind : {RunKind::kTraining, RunKind::kCued, RunKind::kUncued}) {
        if (training_only && kind != RunKind::kTraining) continue;
        const std::string kname = report::kindName(kind);
        PlotSeries series;
        series.name = kname;
        std::size_t i = 0;
        for (int k : u.sessions) {
          std::vector<double> v;
          for (const auto& r : st.runs)
            if (u.covers(r) && r.session == k && r.kind == kind && r.performance.defined())
              v.push_back(r.performance.percent());
          double m = NAN, sd = NAN;
          int n = static_cast<int>(v.size());
          if (kind == RunKind::kTraining) {
            // a bar where the participant trained: a model from this session's training runs (or,
            // for a model that names none, training runs recorded in this session)
            bool trained_here = false;
            for (const auto& r : st.runs) trained_here |= r.subject == s.id && r.session == k && r.kind == RunKind::kTraining;
            const auto* sm = st.model(s.id, k);
            if (sm && (sm->from_training_runs || trained_here) && std::isfinite(sm->accuracy())) {
              m = 100 * sm->accuracy();
              sd = std::isfinite(sm->accuracySd()) ? 100 * sm->accuracySd() : 0.0;
              n = sm->train_runs;
            }
          } else if (!v.empty()) {
            std::tie(m, sd) = decode::meanSd(v);
          }
          if (std::isfinite(m)) {
            summary << s.id << ',' << k << ',' << kname << ',' << num(m, 6) << ',' << num(sd, 6) << ',' << n << ','
                    << name(bci) << '\n';
            cells[k][kname] = num(m, 3) + " &plusmn; " + num(sd, 3);
          }
          series.x.push_back(static_cast<double>(i++));
          series.y.push_back(m);
          series.err.push_back(sd);
        }
        PlotAxes axes;
        axes.title = who + ": " + kname + (kind == RunKind::kTraining ? " (classifier accuracy)" : " runs");
        axes.x_label = "session";
        axes.y_label = "performance (%)";
        axes.y_from_zero = true;
        axes.y_max = 100;
        axes.x_categories = categories;
        const std::string file = "fig" + (training_only ? std::string("13") : fig) + "_performance_" + s.id + "_" +
                                 std::string(name(bci)) + "_" + kname + ".svg";
        save(out / file, barChartSvg(axes, {series}));
        page << "<img src=\"" << file << "\" alt=\"" << html(axes.title) << "\">\n";
      }
      for (int k : u.sessions) {
        auto& c = cells[k];
        auto get = [&](const char* key) { return c.count(key) ? c[key] : std::string("-"); };
        table << "<tr><td>" << html(s.id) << "</td><td>" << bciText(bci) << "</td><td>" << k << "</td><td>"
              << get("training") << "</td><td>" << get("cued") << "</td><td>" << get("uncued") << "</td></tr>\n";
      }
    }
    if (!any) page << "<p>No " << text(bci) << " users in this study.</p>\n";
  }
  table << "</table>\n";
  page << table.str();
}

// Figure 12: the P300 waveform at each channel (grand average of a participant's uncued runs).
void waveform(std::ostream& page, const Subject& s, const TaskP300& t, const fs::path& out) {
  const std::string tag = s.id + "_" + t.task;
  std::ofstream csv(out / ("fig12_p300_" + tag + ".csv"));
  csv << "time_ms";
  for (const auto& [ch, g] : t.grand) csv << ',' << ch << "_uv";
  csv << '\n';
  for (std::size_t i = 0; i < t.t_ms.size(); ++i) {
    csv << t.t_ms[i];
    for (const auto& [ch, g] : t.grand) csv << ',' << g[i];
    csv << '\n';
  }
  std::vector<PlotSeries> lines;
  for (const auto& [ch, g] : t.grand) lines.push_back({ch, t.t_ms, g, {}});
  PlotAxes axes;
  axes.title = s.id + ", " + taskText(t.task) + ": P300 waveform (grand average of the uncued runs)";
  axes.x_label = "time after the stimulus (ms)";
  axes.y_label = "µV (1-10 Hz)";
  const std::string file = "fig12_p300_" + tag + ".svg";
  save(out / file, lineChartSvg(axes, lines));
  page << "<img src=\"" << file << "\" alt=\"" << html(axes.title) << "\">\n";
}

// One line per session of `measure` over trials at `channel`.
std::string trendSvg(const Subject& s, const TaskP300& t, const std::string& channel, bool latency) {
  std::vector<PlotSeries> lines;
  for (int k : s.sessions) {
    PlotSeries line;
    line.name = "session " + std::to_string(k);
    for (const auto& r : t.rows)
      if (r.session == k && r.channel == channel) {
        line.x.push_back(r.trial);
        line.y.push_back(latency ? r.latency_ms : r.amplitude_uv);
      }
    if (!line.x.empty()) lines.push_back(line);
  }
  PlotAxes axes;
  axes.title = s.id + ", " + taskText(t.task) + ": P300 " + (latency ? "latency" : "amplitude") + " at " + channel;
  axes.x_label = "trial (run)";
  axes.x_integer = true;
  axes.y_label = latency ? "latency (ms)" : "amplitude (µV)";
  return lineChartSvg(axes, lines);
}

// Figures 15 (amplitude) and 16 (latency) over trial repetitions, one panel per participant at
// the channel with its lowest one-way latency p, one line per session; every channel below.
void trends(std::ostream& page, const Study& st, const fs::path& out) {
  std::ofstream chosen(out / "comparison_channels.csv");
  chosen << "subject,task,bci,channel,latency_p\n";
  for (const Subject& s : st.subjects)
    for (const auto& t : s.p300) {
      const double p = t.stats && t.stats->one_way.count(t.best_channel) ? t.stats->one_way.at(t.best_channel).latency_p : NAN;
      chosen << s.id << ',' << t.task << ',' << bciText(t.bci) << ',' << t.best_channel << ',' << num(p, 8) << '\n';
    }
  for (const bool latency : {false, true}) {
    const char* fig = latency ? "16" : "15";
    const std::string what = latency ? "latency" : "amplitude";
    page << "<h2>Figure " << fig << ": P300 " << what
         << " over the trials of every session, per participant (uncued runs; each at its channel with the lowest "
            "one-way latency p)</h2>\n";
    for (const Subject& s : st.subjects)
      for (const auto& t : s.p300) {
        if (t.best_channel.empty()) continue;
        const std::string file = "fig" + std::string(fig) + "_" + what + "_" + s.id + "_" + t.task + ".svg";
        save(out / file, trendSvg(s, t, t.best_channel, latency));
        page << "<img src=\"" << file << "\" alt=\"" << html(s.id) << ", " << html(taskText(t.task)) << ": " << what << "\">\n";
      }
    page << "<details><summary>every channel</summary>\n";
    for (const Subject& s : st.subjects)
      for (const auto& t : s.p300)
        for (const auto& [ch, g] : t.grand) {
          const std::string file = "fig" + std::string(fig) + "_" + what + "_" + s.id + "_" + t.task + "_" + ch + ".svg";
          save(out / file, trendSvg(s, t, ch, latency));
          page << "<img src=\"" << file << "\" alt=\"" << html(s.id) << ", " << html(taskText(t.task)) << ": " << what
               << " at " << ch << "\">\n";
        }
    page << "</details>\n";
  }
}

// Tables IV (two-way ANOVA: trial x channel, sessions as replicates) and V (one-way per
// channel, factor trial), one row per participant as in the paper.
void anovaTables(std::ostream& page, const Study& st, const fs::path& out) {
  std::ofstream a2(out / "table4_anova2.csv"), a1(out / "table5_anova1.csv");
  a2 << "subject,task,measure,factor,F,p,df,df_error\n";
  a1 << "subject,task,channel,measure,F,p,df,df_error\n";
  std::set<std::string> channels;
  for (const Subject& s : st.subjects)
    for (const auto& t : s.p300)
      if (t.stats)
        for (const auto& [ch, c] : t.stats->one_way) channels.insert(ch);
  page << "<h2>Table IV: two-way ANOVA results for P300 latency and amplitude (trial x channel, sessions as "
          "replicates)</h2>\n<table><tr><th rowspan=\"2\">participant</th><th rowspan=\"2\">task</th><th colspan=\"3\">latency</th><th "
          "colspan=\"3\">amplitude</th></tr><tr><th>trial</th><th>channel</th><th>interaction</th><th>trial</th>"
          "<th>channel</th><th>interaction</th></tr>\n";
  std::ostringstream t5;
  t5 << "<h2>Table V: one-way ANOVA results for P300 latency and amplitude per channel (factor: trial)</h2>\n"
        "<table><tr><th rowspan=\"2\">participant</th><th rowspan=\"2\">task</th><th colspan=\""
     << channels.size() << "\">latency</th><th colspan=\"" << channels.size() << "\">amplitude</th></tr><tr>";
  for (int k = 0; k < 2; ++k)
    for (const auto& ch : channels) t5 << "<th>" << ch << "</th>";
  t5 << "</tr>\n";
  for (const Subject& s : st.subjects)
    for (const auto& t : s.p300) {
      const std::string who = html(s.id) + "</td><td>" + html(taskText(t.task));
      if (!t.stats) {
        page << "<tr><td>" << who << "</td><td colspan=\"6\">" << html(t.stats_error) << "</td></tr>\n";
        t5 << "<tr><td>" << who << "</td><td colspan=\"" << 2 * channels.size() << "\">" << html(t.stats_error)
           << "</td></tr>\n";
        continue;
      }
      page << "<tr><td>" << who << "</td>";
      for (const char* measure : {"latency", "amplitude"})
        for (const char* factor : {"trial", "channel", "interaction"}) {
          const auto& f = t.stats->two_way.at(measure).at(factor);
          a2 << s.id << ',' << t.task << ',' << measure << ',' << factor << ',' << num(f.f, 8) << ',' << num(f.p, 8)
             << ',' << f.df << ',' << t.stats->df_error_two_way << '\n';
          page << "<td>F(" << f.df << ", " << t.stats->df_error_two_way << ")=" << num(f.f, 3) << "<br>" << pSpan(f.p)
               << "</td>";
        }
      page << "</tr>\n";
      t5 << "<tr><td>" << who << "</td>";
      for (const bool latency : {true, false})
        for (const auto& ch : channels) {
          if (!t.stats->one_way.count(ch)) {
            t5 << "<td>-</td>";
            continue;
          }
          const auto& c = t.stats->one_way.at(ch);
          const double f = latency ? c.latency_f : c.amplitude_f, p = latency ? c.latency_p : c.amplitude_p;
          a1 << s.id << ',' << t.task << ',' << ch << ',' << (latency ? "latency" : "amplitude") << ',' << num(f, 8)
             << ',' << num(p, 8) << ',' << c.df_trial << ',' << c.df_error << '\n';
          t5 << "<td>F(" << c.df_trial << ", " << c.df_error << ")=" << num(f, 3) << "<br>" << pSpan(p) << "</td>";
        }
      t5 << "</tr>\n";
    }
  page << "</table>\n" << t5.str() << "</table>\n";
}

// The paper's comparison (Discussion): within each BCI, the users by uncued performance with
// their P300 amplitude and latency at the chosen channel; and the two BCIs side by side. A
// participant who used both appears under each, with that BCI's runs only.
void comparison(std::ostream& page, const Study& st, const std::vector<report::Use>& uses, const fs::path& out) {
  std::ofstream csv(out / "comparison_bci.csv");
  csv << "bci,subject,cued_percent,uncued_percent,channel,amplitude_uv,latency_ms,task\n";
  page << "<h2>Process-control and goal-selection users compared</h2>\n<p>Per participant and BCI: mean performance "
          "of that BCI's manipulation runs and the mean P300 amplitude and latency of its uncued runs at the channel of "
          "Figures 15-16.</p>\n<table><tr><th>BCI</th><th>participant</th><th>cued</th><th>uncued</th><th>P300 task</th>"
          "<th>channel</th><th>amplitude (µV)</th><th>latency (ms)</th></tr>\n";
  std::map<std::string, std::vector<double>> by_bci_perf, by_bci_amp, by_bci_lat;
  for (const auto bci : {protocol::Bci::kProcessControl, protocol::Bci::kGoalSelection})
    for (const auto& u : uses) {
      if (u.bci != bci) continue;
      const Subject& s = *u.subject;
      std::vector<double> cued, uncued;
      for (const auto& r : st.runs)
        if (u.covers(r) && r.performance.defined() && r.kind != RunKind::kTraining)
          (r.kind == RunKind::kCued ? cued : uncued).push_back(r.performance.percent());
      std::vector<double> amp, lat;
      const TaskP300* t = u.p300.empty() ? nullptr : u.p300.front();
      const std::string channel = t ? t->best_channel : "";
      if (t)
        for (const auto& r : t->rows)
          if (r.channel == channel) amp.push_back(r.amplitude_uv), lat.push_back(r.latency_ms);
      const std::string b = bciText(bci);
      csv << b << ',' << s.id << ',' << num(mean(cued), 6) << ',' << num(mean(uncued), 6) << ',' << channel << ','
          << num(mean(amp), 6) << ',' << num(mean(lat), 6) << ',' << (t ? t->task : "") << '\n';
      page << "<tr><td>" << b << "</td><td>" << html(s.id) << "</td><td>" << num(mean(cued), 3) << " %</td><td>"
           << num(mean(uncued), 3) << " %</td><td>" << (t ? html(taskText(t->task)) : "-") << "</td><td>" << channel
           << "</td><td>" << num(mean(amp), 3) << "</td><td>" << num(mean(lat), 3) << "</td></tr>\n";
      by_bci_perf[b].push_back(mean(uncued));
      by_bci_amp[b].push_back(mean(amp));
      by_bci_lat[b].push_back(mean(lat));
    }
  page << "</table>\n";
  if (by_bci_perf.empty()) return;
  std::vector<std::string> cats;
  for (const auto& [b, v] : by_bci_perf) cats.push_back(b);
  for (const auto& [title, data, unit, file] :
       {std::tuple{"uncued performance", &by_bci_perf, "performance (%)", "comparison_performance.svg"},
        std::tuple{"P300 amplitude", &by_bci_amp, "amplitude (µV)", "comparison_amplitude.svg"},
        std::tuple{"P300 latency", &by_bci_lat, "latency (ms)", "comparison_latency.svg"}}) {
    PlotSeries s;
    s.name = "mean ± SD";
    std::size_t i = 0;
    for (const auto& c : cats) {
      std::vector<double> v;
      for (double x : data->at(c))
        if (std::isfinite(x)) v.push_back(x);
      double m = NAN, sd = NAN;
      if (!v.empty()) std::tie(m, sd) = decode::meanSd(v);
      s.x.push_back(static_cast<double>(i++));
      s.y.push_back(m);
      s.err.push_back(sd);
    }
    PlotAxes axes;
    axes.title = std::string(title) + " by BCI (mean ± SD over users)";
    axes.y_label = unit;
    axes.y_from_zero = true;
    axes.x_categories = cats;
    save(out / file, barChartSvg(axes, {s}));
    page << "<img src=\"" << file << "\" alt=\"" << title << "\">\n";
  }
}

}  // namespace

Result<ReportSummary> writeReport(const fs::path& root, const fs::path& out) {
  auto study = report::collectStudy(root);
  if (!study) return study.error();
  const Study& st = *study;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return makeError(ErrorCode::kIo, "cannot create " + out.string() + ": " + ec.message());

  std::ostringstream page;
  page << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>sabci report</title><style>"
          "body{font-family:sans-serif;margin:2em;max-width:1200px}table{border-collapse:collapse;margin:1em 0}"
          "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
          "img{margin:4px;border:1px solid #ddd}.sig{font-weight:bold;color:#b00}</style></head><body>\n"
       << "<h1>sabci report</h1>\n<p>" << html(root.string()) << ": " << st.runs.size() << " runs of "
       << st.subjects.size()
       << " participant(s). Figures and tables are numbered as in the paper; every figure and table has its CSV "
          "next to it.</p>\n";
  r2Figures(page, st, out);
  table3(page, st, out);
  page << "<h2>Figure 12: P300 waveform at O1, O2 and Pz</h2>\n";
  bool any_p300 = false;
  for (const Subject& s : st.subjects)
    for (const auto& t : s.p300) {
      any_p300 = true;
      waveform(page, s, t, out);
    }
  if (!any_p300) page << "<p>No uncued runs: no P300 analysis.</p>\n";
  const std::vector<report::Use> uses = st.uses();
  performanceFigures(page, st, uses, out);
  std::vector<P300Row> all_rows;
  for (const Subject& s : st.subjects)
    for (const auto& t : s.p300) all_rows.insert(all_rows.end(), t.rows.begin(), t.rows.end());
  if (any_p300) {
    trends(page, st, out);
    anovaTables(page, st, out);
  }
  comparison(page, st, uses, out);
  {
    std::ofstream p300_csv(out / "p300.csv");
    writeP300Csv(p300_csv, all_rows);
  }

  // every run with its task; a training run with the accuracy its session's classifier has on it
  page << "<h2>Runs</h2>\n<table><tr><th>participant</th><th>session</th><th>task</th><th>run</th><th>performance</th>"
          "<th>measure</th></tr>\n";
  for (const auto& r : st.runs) {
    std::string perf = "-", measure;
    if (r.performance.defined()) {
      perf = num(r.performance.percent(), 3) + " %";
      measure = r.performance.measure;
    } else if (r.kind == RunKind::kTraining) {
      const double a = st.trainingAccuracy(r);
      perf = std::isfinite(a) ? pct(a) : "-";
      measure = std::isfinite(a) ? "the session's classifier on this run (Table III)" : "no classifier trained on this run";
    }
    page << "<tr><td>" << html(r.subject) << "</td><td>" << r.session << "</td><td>" << html(taskText(r.task))
         << "</td><td>" << r.run << "</td><td>" << perf << "</td><td style=\"text-align:left\">" << html(measure)
         << "</td></tr>\n";
  }
  page << "</table>\n</body></html>\n";
  save(out / "index.html", page.str());
  return ReportSummary{out / "index.html", static_cast<int>(st.runs.size()), all_rows.size()};
}

}  // namespace sabci::analysis
