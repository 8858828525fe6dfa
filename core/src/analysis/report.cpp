#include "sabci/analysis/report.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "sabci/analysis/p300.hpp"
#include "sabci/analysis/performance.hpp"
#include "sabci/analysis/svg_plot.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/decode/model.hpp"
#include "sabci/protocol/protocol.hpp"
#include "sabci/session/bids_files.hpp"

namespace sabci::analysis {

namespace fs = std::filesystem;

namespace {

struct Run {
  fs::path eeg, ses_dir;
  std::string stem, subject, task, kind;  // kind: training | cued | uncued
  int session = 1, run = 1;
  protocol::Protocol protocol;
  RunPerformance performance;
  session::RunLayout layout;
};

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

void meanSd(const std::vector<double>& v, double& mean, double& sd) {
  mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  sd = 0;
  for (double x : v) sd += (x - mean) * (x - mean);
  sd = v.size() > 1 ? std::sqrt(sd / static_cast<double>(v.size() - 1)) : 0.0;
}

void save(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
}

}  // namespace

Result<ReportSummary> writeReport(const fs::path& root, const fs::path& out) {
  if (!fs::is_directory(root)) return makeError(ErrorCode::kBadInput, root.string() + ": not a folder");
  static const std::regex name_re(R"(sub-([A-Za-z0-9]+)_ses-([0-9]+)_task-([A-Za-z0-9]+)_run-([0-9]+)_eeg\.bdf)");
  std::vector<Run> runs;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !std::regex_match(name, m, name_re)) continue;
    Run r;
    r.eeg = e.path();
    r.ses_dir = e.path().parent_path().parent_path();
    r.stem = name.substr(0, name.size() - 8);
    r.subject = m[1];
    r.session = std::stoi(m[2]);
    r.task = m[3];
    r.run = std::stoi(m[4]);
    r.layout = session::runLayoutOfEeg(e.path());
    const fs::path proto = r.layout.protocol_copy;
    if (!fs::exists(proto)) continue;  // not a sabci run
    try {
      r.protocol = protocol::loadProtocol(proto);
    } catch (const LoadError& err) {
      return makeError(ErrorCode::kBadInput, err.what());
    }
    r.kind = r.protocol.bci == protocol::Bci::kAny ? "training" : r.protocol.cued() ? "cued" : "uncued";
    try {
      r.performance = performanceFromFiles(r.protocol, r.layout.events, r.layout.decisions);
    } catch (const LoadError& err) {
      return makeError(ErrorCode::kBadInput, err.what());
    }
    runs.push_back(r);
  }
  if (runs.empty()) return makeError(ErrorCode::kNotFound, root.string() + ": no sabci run recordings in it");
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    return std::tie(a.subject, a.session, a.task, a.run) < std::tie(b.subject, b.session, b.task, b.run);
  });
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return makeError(ErrorCode::kIo, "cannot create " + out.string() + ": " + ec.message());

  std::set<std::string> subjects;
  for (const auto& r : runs) subjects.insert(r.subject);
  std::ostringstream page;
  page << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>sabci report</title><style>"
          "body{font-family:sans-serif;margin:2em;max-width:1200px}table{border-collapse:collapse;margin:1em 0}"
          "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
          "img{margin:4px;border:1px solid #ddd}.sig{font-weight:bold;color:#b00}</style></head><body>\n"
       << "<h1>sabci report</h1>\n<p>" << html(root.string()) << ": " << runs.size() << " runs of " << subjects.size()
       << " participant(s). Every figure has its CSV next to it.</p>\n";

  // Per-run performance (CSV), per session summaries (Figs 12-13).
  {
    std::ofstream csv(out / "performance_runs.csv");
    csv << "subject,session,task,run,kind,performance_percent,hits,stimuli\n";
    for (const auto& r : runs)
      csv << r.subject << ',' << r.session << ',' << r.task << ',' << r.run << ',' << r.kind << ','
          << (r.performance.defined() ? num(r.performance.percent(), 6) : "") << ',' << r.performance.hits << ','
          << r.performance.stimuli << '\n';
  }
  std::ofstream summary(out / "performance_sessions.csv");
  summary << "subject,session,kind,mean_percent,sd_percent,runs\n";
  std::ofstream features_csv(out / "table3_features.csv");
  features_csv << "subject,session,pair,channel,band_lo_hz,band_hi_hz,cv_accuracy\n";
  std::size_t p300_total = 0;
  std::ofstream p300_csv(out / "p300.csv");
  std::vector<P300Row> all_rows;

  for (const auto& subject : subjects) {
    page << "<h2>Participant " << html(subject) << "</h2>\n";
    std::set<int> sessions;
    for (const auto& r : runs)
      if (r.subject == subject) sessions.insert(r.session);
    std::vector<std::string> categories;
    for (int s : sessions) categories.push_back("session " + std::to_string(s));

    // Table III: the model used in each session (its features and cross-validated accuracy).
    page << "<h3>Table III: features and classifier accuracy per session</h3>\n<table><tr><th>session</th><th>pair</th>"
            "<th>features (channel: band Hz)</th><th>CV accuracy</th></tr>\n";
    std::map<int, double> training_accuracy;
    for (int s : sessions) {
      for (const auto& r : runs) {
        if (r.subject != subject || r.session != s) continue;
        const fs::path& model = r.layout.model_copy;
        if (!fs::exists(model)) continue;
        const auto m = decode::loadModel(model);
        if (!m) continue;
        const double acc = m->cv ? m->cv->mean_accuracy : NAN;
        training_accuracy[s] = acc;
        const auto& clf = *m->classifier;
        for (std::size_t i = 0; i < clf.pairs().size(); ++i) {
          const auto& names = m->layout.classes;
          const std::string pname = names[static_cast<std::size_t>(clf.pairs()[i].first)] + " vs " +
                                    names[static_cast<std::size_t>(clf.pairs()[i].second)];
          std::string feats;
          for (const auto& f : clf.pipeline(i).features()) {
            const std::string& ch = m->layout.channels[f.channel];
            feats += (feats.empty() ? "" : ", ") + ch + ": " + num(f.lo_hz) + "-" + num(f.hi_hz);
            features_csv << subject << ',' << s << ',' << pname << ',' << ch << ',' << f.lo_hz << ',' << f.hi_hz << ','
                         << num(acc, 6) << '\n';
          }
          page << "<tr><td>" << s << "</td><td>" << html(pname) << "</td><td style=\"text-align:left\">" << html(feats)
               << "</td><td>" << num(100 * acc, 3) << " %</td></tr>\n";
        }
        break;  // one model per session
      }
    }
    page << "</table>\n";

    // Figures 12-13: performance per session for training, cued and uncued runs.
    page << "<h3>Figures 12-13: performance per session (mean &plusmn; SD over runs)</h3>\n";
    for (const char* kind : {"training", "cued", "uncued"}) {
      PlotSeries series;
      series.name = kind;
      std::size_t i = 0;
      for (int s : sessions) {
        std::vector<double> v;
        for (const auto& r : runs)
          if (r.subject == subject && r.session == s && r.kind == kind && r.performance.defined())
            v.push_back(r.performance.percent());
        double mean = NAN, sd = NAN;
        bool trained_here = false;  // the training bar needs training runs in that session
        for (const auto& r : runs) trained_here |= r.subject == subject && r.session == s && r.kind == "training";
        if (v.empty() && std::string(kind) == "training" && trained_here && training_accuracy.count(s)) {
          mean = 100 * training_accuracy[s];  // the classifier's CV accuracy (Table III)
          sd = 0;
          v.push_back(mean);
        } else if (!v.empty()) {
          meanSd(v, mean, sd);
        }
        if (!v.empty())
          summary << subject << ',' << s << ',' << kind << ',' << num(mean, 6) << ',' << num(sd, 6) << ',' << v.size()
                  << '\n';
        series.x.push_back(static_cast<double>(i++));
        series.y.push_back(mean);
        series.err.push_back(sd);
      }
      PlotAxes axes;
      axes.title = std::string(kind) + " runs";
      axes.x_label = "session";
      axes.y_label = "performance (%)";
      axes.y_from_zero = true;
      axes.y_max = 100;
      axes.x_categories = categories;
      const std::string file = "fig12_performance_" + subject + "_" + kind + ".svg";
      save(out / file, barChartSvg(axes, {series}));
      page << "<img src=\"" << file << "\" alt=\"" << kind << " performance\">\n";
    }

    // P300 of the uncued runs, per uncued task (the paper: each participant used one BCI).
    std::set<std::string> tasks;
    for (const auto& r : runs)
      if (r.subject == subject && r.kind == "uncued") tasks.insert(r.task);
    if (tasks.empty()) page << "<p>No uncued runs: no P300 analysis.</p>\n";
    for (const auto& task : tasks) {
      const std::string tag = subject + "_" + task;
      page << "<h3>P300 in the " << html(task) << " runs</h3>\n";
      std::vector<fs::path> uncued;
      for (const auto& r : runs)
        if (r.subject == subject && r.task == task) uncued.push_back(r.eeg);
      P300Settings ps;
      std::map<std::string, std::vector<double>> grand;
      std::map<std::string, int> grand_n;
      std::vector<double> t_ms;
      std::vector<P300Row> rows;
      for (const auto& f : uncued) {
        auto rec = eeg::loadRecording(f);
        if (!rec) return rec.error();
        auto avg = p300Averages(*rec, {{"IMAGINE", "IMAGINE"}}, ps);
        if (!avg) continue;
        for (const auto& a : *avg) {
          auto& g = grand[a.channel];
          if (g.empty()) g.assign(a.uv.size(), 0.0);
          for (std::size_t i = 0; i < a.uv.size() && i < g.size(); ++i) g[i] += a.uv[i];
          ++grand_n[a.channel];
          if (t_ms.empty())
            for (std::size_t i = 0; i < a.uv.size(); ++i) t_ms.push_back(1000.0 * a.timeS(i));
          rows.push_back(p300Row(f.filename().string(), 0, a, ps));
        }
      }
      all_rows.insert(all_rows.end(), rows.begin(), rows.end());
      p300_total += rows.size();
      {
        std::vector<PlotSeries> lines;
        std::ofstream wcsv(out / ("fig11_p300_" + tag + ".csv"));
        wcsv << "time_ms";
        for (const auto& [ch, g] : grand) wcsv << ',' << ch << "_uv";
        wcsv << '\n';
        for (std::size_t i = 0; i < t_ms.size(); ++i) {
          wcsv << t_ms[i];
          for (const auto& [ch, g] : grand) wcsv << ',' << g[i] / grand_n[ch];
          wcsv << '\n';
        }
        for (const auto& [ch, g] : grand) {
          PlotSeries s;
          s.name = ch;
          s.x = t_ms;
          for (double v : g) s.y.push_back(v / grand_n[ch]);
          lines.push_back(s);
        }
        PlotAxes axes;
        axes.title = "P300 waveform (uncued runs, grand average)";
        axes.x_label = "time after the stimulus (ms)";
        axes.y_label = "µV (1-10 Hz)";
        const std::string file = "fig11_p300_" + tag + ".svg";
        save(out / file, lineChartSvg(axes, lines));
        page << "<h3>Figure 11: P300 waveform</h3>\n<img src=\"" << file << "\" alt=\"P300 waveform\">\n";
      }
      // Figures 14-15: amplitude and latency over trials, one line per session, at each channel.
      page << "<h3>Figures 14-15: P300 amplitude and latency over trial repetitions</h3>\n";
      std::set<std::string> channels;
      for (const auto& r : rows) channels.insert(r.channel);
      for (bool latency : {false, true}) {
        for (const auto& ch : channels) {
          std::vector<PlotSeries> lines;
          for (int s : sessions) {
            PlotSeries line;
            line.name = "session " + std::to_string(s);
            for (const auto& r : rows)
              if (r.session == s && r.channel == ch) {
                line.x.push_back(r.trial);
                line.y.push_back(latency ? r.latency_ms : r.amplitude_uv);
              }
            if (!line.x.empty()) lines.push_back(line);
          }
          PlotAxes axes;
          axes.title = std::string(latency ? "P300 latency" : "P300 amplitude") + " at " + ch;
          axes.x_label = "trial (run)";
          axes.y_label = latency ? "latency (ms)" : "amplitude (µV)";
          const std::string file =
              std::string(latency ? "fig15_latency_" : "fig14_amplitude_") + tag + "_" + ch + ".svg";
          save(out / file, lineChartSvg(axes, lines));
          page << "<img src=\"" << file << "\" alt=\"" << axes.title << "\">\n";
        }
      }
      // Tables IV-V.
      auto st = fatigueStats(rows, subject, "IMAGINE", task);
      if (!st) {
        page << "<p>No ANOVA: " << html(st.error().message) << "</p>\n";
        continue;
      }
      auto cell = [](double f, double p, int df1, int df2) {
        std::ostringstream c;
        c << "<td>" << num(f) << "</td><td" << (p < 0.05 ? " class=\"sig\"" : "") << ">" << num(p) << "</td><td>" << df1
          << ", " << df2 << "</td>";
        return c.str();
      };
      std::ofstream a2(out / ("table4_anova2_" + tag + ".csv"));
      a2 << "measure,factor,F,p,df,df_error\n";
      page << "<h3>Table IV: two-way ANOVA (trial x channel, sessions as replicates)</h3>\n<table><tr><th>measure</th>"
              "<th>factor</th><th>F</th><th>p</th><th>df</th></tr>\n";
      for (const auto& [measure, factors] : st->two_way)
        for (const char* factor : {"trial", "channel", "interaction"}) {
          const auto& f = factors.at(factor);
          a2 << measure << ',' << factor << ',' << num(f.f, 8) << ',' << num(f.p, 8) << ',' << f.df << ','
             << st->df_error_two_way << '\n';
          page << "<tr><td>" << measure << "</td><td>" << factor << "</td>"
               << cell(f.f, f.p, f.df, st->df_error_two_way) << "</tr>\n";
        }
      page << "</table>\n";
      std::ofstream a1(out / ("table5_anova1_" + tag + ".csv"));
      a1 << "channel,measure,F,p,df,df_error\n";
      page << "<h3>Table V: one-way ANOVA per channel (factor: trial)</h3>\n<table><tr><th>channel</th><th>measure</th>"
              "<th>F</th><th>p</th><th>df</th></tr>\n";
      for (const auto& [ch, c] : st->one_way) {
        a1 << ch << ",latency," << num(c.latency_f, 8) << ',' << num(c.latency_p, 8) << ',' << c.df_trial << ','
           << c.df_error << '\n';
        a1 << ch << ",amplitude," << num(c.amplitude_f, 8) << ',' << num(c.amplitude_p, 8) << ',' << c.df_trial << ','
           << c.df_error << '\n';
        page << "<tr><td>" << ch << "</td><td>latency</td>" << cell(c.latency_f, c.latency_p, c.df_trial, c.df_error)
             << "</tr>\n<tr><td>" << ch << "</td><td>amplitude</td>"
             << cell(c.amplitude_f, c.amplitude_p, c.df_trial, c.df_error) << "</tr>\n";
      }
      page << "</table>\n";
    }  // task
  }
  writeP300Csv(p300_csv, all_rows);

  page << "<h2>Runs</h2>\n<table><tr><th>participant</th><th>session</th><th>task</th><th>run</th><th>performance</th>"
          "<th>measure</th></tr>\n";
  for (const auto& r : runs)
    page << "<tr><td>" << html(r.subject) << "</td><td>" << r.session << "</td><td>" << html(r.task) << "</td><td>"
         << r.run << "</td><td>" << (r.performance.defined() ? num(r.performance.percent(), 3) + " %" : "n/a")
         << "</td><td style=\"text-align:left\">" << html(r.performance.defined() ? r.performance.measure : "")
         << "</td></tr>\n";
  page << "</table>\n</body></html>\n";
  save(out / "index.html", page.str());
  return ReportSummary{out / "index.html", static_cast<int>(runs.size()), p300_total};
}

}  // namespace sabci::analysis
