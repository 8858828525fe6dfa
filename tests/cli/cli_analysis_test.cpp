// sabci-cli p300 and report on a simulated three-session study of a participant with a fatigue
// trend (02: process-control, uncued runs) and a participant who used both BCIs (03: goal
// selection and process control, two sessions), and p300 on the shared BCI2000 speller recording.
// The report is also rendered in a real browser (Debian's chromium, headless).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kRoot = "/tmp/sabci_fatigue_" + std::to_string(::getpid());
const std::string kProtocols = std::string(SABCI_SOURCE_DIR) + "/protocols/";


class FatigueStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kRoot);
    auto run = [](const std::string& protocol, int session, const std::string& extra) {
      const CliRun r = runCli("run --protocol " + kProtocols + protocol + ".yaml --participant 02 --session " +
                              std::to_string(session) + " --out " + kRoot + " --seed 9 --sim-profile fatigued --json " +
                              extra);
      EXPECT_EQ(r.status, 0) << r.err;
      return r.status == 0 ? json::parse(r.out) : json::object();
    };
    run("training", 1, "");
    run("training", 1, "");
    const CliRun t = runCli("train " + kRoot + "/sub-02/ses-1 --pipeline paper --cv 3 --repeats 1 --out " + kRoot +
                            "/model.json");
    ASSERT_EQ(t.status, 0) << t.err;
    for (int session = 1; session <= 3; ++session) {
      cued_.push_back(run("process-cued", session, "--model " + kRoot + "/model.json"));
      for (int k = 0; k < 5; ++k) uncued_.push_back(run("process-uncued", session, "--model " + kRoot + "/model.json"));
    }
    // 03 used both BCIs, in both sessions, with 02's model (placed where used)
    for (int session = 1; session <= 2; ++session)
      for (const char* protocol : {"goal-uncued", "goal-uncued", "process-uncued", "process-uncued"}) {
        const CliRun r = runCli("run --protocol " + kProtocols + protocol + ".yaml --participant 03 --session " +
                                std::to_string(session) + " --out " + kRoot + " --seed " + std::to_string(session) +
                                " --model " + kRoot + "/model.json --json");
        EXPECT_EQ(r.status, 0) << r.err;
        if (r.status == 0) both_[protocol].push_back(json::parse(r.out));
      }
  }
  static void TearDownTestSuite() { fs::remove_all(kRoot); }
  static std::vector<json> cued_, uncued_;
  static std::map<std::string, std::vector<json>> both_;  // 03's runs by protocol
};
std::vector<json> FatigueStudy::cued_, FatigueStudy::uncued_;
std::map<std::string, std::vector<json>> FatigueStudy::both_;

std::vector<std::vector<std::string>> csvRows(const std::string& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) rows.back().push_back(cell);
  }
  return rows;
}

}  // namespace

TEST_F(FatigueStudy, P300ShowsTheTrendWithSignificantTrialEffects) {
  const std::string csv = kRoot + "/p300.csv";
  const CliRun r = runCli("p300 " + kRoot + "/sub-02 --json --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["per_trial"].size(), 45u);  // 3 sessions x 5 runs x O1, O2, Pz
  for (const auto& row : j["per_trial"]) {
    EXPECT_EQ(row["task"], "processuncued");  // training and cued runs have no "Imagine"
    EXPECT_EQ(row["epochs"], 20);
    EXPECT_GE(row["latency_ms"].get<double>(), 200);
    EXPECT_LE(row["latency_ms"].get<double>(), 500);
  }
  // CLI.md keys: anova2 {latency|amplitude: {trial|channel|interaction: {F, p, df}}}, anova1 per channel
  for (const char* m : {"latency", "amplitude"}) {
    for (const char* f : {"trial", "channel", "interaction"})
      for (const char* k : {"F", "p", "df"}) EXPECT_TRUE(j["anova2"][m][f].contains(k)) << m << f << k;
    // sessions are real replicates (new recordings), not copies: the error term is not zero
    EXPECT_TRUE(j["anova2"][m]["trial"]["F"].is_number()) << m;
    EXPECT_LT(j["anova2"][m]["trial"]["F"].get<double>(), 1e6) << m;
    EXPECT_GT(j["anova2"][m]["trial"]["p"].get<double>(), 0.0) << m;
  }
  // latency: a significant trial effect; amplitude: falling (its significance over seeds is
  // asserted in tests/analysis/p300_test.cpp, it is the noisier measure)
  EXPECT_LT(j["anova2"]["latency"]["trial"]["p"].get<double>(), 0.05);
  double first = 0, last = 0, lat_first = 0, lat_last = 0;
  for (const auto& row : j["per_trial"]) {
    if (row["trial"] == 1) first += row["amplitude_uv"].get<double>(), lat_first += row["latency_ms"].get<double>();
    if (row["trial"] == 5) last += row["amplitude_uv"].get<double>(), lat_last += row["latency_ms"].get<double>();
  }
  EXPECT_GT(first, last);
  EXPECT_GT(lat_last, lat_first);
  std::printf("two-way trial p: latency %.3g, amplitude %.3g\n", j["anova2"]["latency"]["trial"]["p"].get<double>(),
              j["anova2"]["amplitude"]["trial"]["p"].get<double>());
  std::map<int, double> pz_trial1;
  for (const auto& row : j["per_trial"])
    if (row["channel"] == "Pz" && row["trial"] == 1) pz_trial1[row["session"]] = row["amplitude_uv"];
  ASSERT_EQ(pz_trial1.size(), 3u);
  EXPECT_NE(pz_trial1[1], pz_trial1[2]);
  for (const char* ch : {"O1", "O2", "Pz"})
    for (const char* m : {"latency", "amplitude"}) EXPECT_TRUE(j["anova1"][ch][m].contains("p"));
  const std::string text = slurp(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "subject,session,trial,channel,amplitude_uv,latency_ms,class,epochs,task");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 46);
}

TEST_F(FatigueStudy, ReportRecomputesEveryRunsPerformanceAndHasEveryFigure) {
  const std::string out = kRoot + "/report";
  const CliRun r = runCli("report " + kRoot + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string index = slurp(out + "/index.html");
  // numbered as in the paper, in its order
  std::size_t at = 0;
  for (const char* part : {"Figure 9:", "Table III:", "Figure 12:", "Figure 13:", "Figure 14:", "Figure 15:", "Figure 16:",
                           "Table IV:", "Table V:", "goal-selection users compared"}) {
    const std::size_t found = index.find(part, at);
    EXPECT_NE(found, std::string::npos) << part << " missing or out of order";
    if (found != std::string::npos) at = found;
  }
  for (const char* f : {"fig12_p300_02_processuncued.svg", "fig12_p300_02_processuncued.csv",
                        "fig13_performance_02_process-control_uncued.svg",
                        "fig13_performance_02_process-control_training.svg",
                        "fig15_amplitude_02_processuncued.svg", "fig15_amplitude_02_processuncued_Pz.svg",
                        "fig16_latency_02_processuncued.svg", "fig16_latency_02_processuncued_Pz.svg",
                        "table4_anova2.csv", "table5_anova1.csv", "comparison_channels.csv", "comparison_bci.csv",
                        "performance_sessions.csv", "table3_features.csv", "p300.csv", "fig9_r2_02_ses-1.svg",
                        "fig9_r2_02_ses-1.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  // Figure 9: the r² map of RHIM against rest over session 1's two training runs, 19 channels x
  // 1-70 Hz, as `sabci-cli r2` computes it from the same runs
  {
    const auto map = csvRows(out + "/fig9_r2_02_ses-1.csv");
    ASSERT_EQ(map.size(), 20u);      // the header and 19 channels
    EXPECT_EQ(map[0].size(), 71u);   // channel, 1..70 Hz
    const std::string r2csv = kRoot + "/r2-ses1.csv";
    const CliRun r2 = runCli("r2 " + kRoot + "/sub-02/ses-1/eeg/sub-02_ses-1_task-training_run-1_eeg.bdf " + kRoot +
                             "/sub-02/ses-1/eeg/sub-02_ses-1_task-training_run-2_eeg.bdf --classes RHIM,REST --out " + r2csv);
    ASSERT_EQ(r2.status, 0) << r2.err;
    const auto cli = csvRows(r2csv);
    ASSERT_EQ(cli.size(), map.size());
    for (std::size_t r = 1; r < map.size(); ++r)
      for (std::size_t c = 1; c < map[r].size(); ++c) EXPECT_NEAR(std::stod(map[r][c]), std::stod(cli[r][c]), 1e-9);
  }
  EXPECT_NE(slurp(out + "/fig12_p300_02_processuncued.svg").find("<svg"), std::string::npos);
  // Table III: the model trained on session 1's training runs, at session 1, with the paper's
  // training accuracy over the two recorded runs (an SD, not a CV figure with SD 0)
  {
    std::ifstream t3(out + "/table3_features.csv");
    std::string head, row;
    std::getline(t3, head);
    EXPECT_EQ(head, "subject,session,pair,channel,band_lo_hz,band_hi_hz,cv_accuracy,training_accuracy,training_sd,"
                    "training_runs,pair_accuracy,pair_sd");
    int rows = 0;
    std::map<std::string, std::string> pair_accuracy;  // each pair's own figure
    for (const auto& c : csvRows(out + "/table3_features.csv")) {
      if (c[0] == "subject" || c[0] == "03") continue;  // 03's row: 02's model where 03 used it
      ++rows;
      ASSERT_EQ(c.size(), 12u);
      EXPECT_EQ(c[0] + "," + c[1], "02,1");
      EXPECT_EQ(c[9], "2");  // two training runs
      pair_accuracy[c[2]] = c[10];
      EXPECT_GE(std::stod(c[10]), 0.0);
      EXPECT_LE(std::stod(c[10]), 1.0);
    }
    EXPECT_GE(rows, 3);  // three pairs, a feature or more each
    EXPECT_EQ(pair_accuracy.size(), 3u);
    // the pairs' figures are the model's per-pair training accuracy, not the general one repeated
    const json model = json::parse(slurp(kRoot + "/model.json"));
    const auto& runs = model["training_accuracy"]["runs"];
    ASSERT_EQ(runs.size(), 2u);
    for (const auto& r : runs) ASSERT_EQ(r["pair_accuracy"].size(), 3u);
    const double first_pair = (runs[0]["pair_accuracy"][0].get<double>() + runs[1]["pair_accuracy"][0].get<double>()) / 2;
    const auto& pair0 = model["pairs"][0]["classes"];
    const std::string name0 = pair0[0].get<std::string>() + " vs " + pair0[1].get<std::string>();
    ASSERT_TRUE(pair_accuracy.count(name0)) << name0;
    EXPECT_NEAR(std::stod(pair_accuracy[name0]), first_pair, 1e-6);
  }
  // the training bar is that accuracy, with its SD over the runs
  bool training_bar = false;
  {
    std::ifstream ps(out + "/performance_sessions.csv");
    std::string row;
    while (std::getline(ps, row))
      if (row.rfind("02,1,training,", 0) == 0) training_bar = row.substr(row.rfind(",2,")) == ",2,process-control";
  }
  EXPECT_TRUE(training_bar);
  // the comparison channel is the one with the lowest one-way latency p of Table V
  {
    std::ifstream a1(out + "/table5_anova1.csv"), cc(out + "/comparison_channels.csv");
    std::string row;
    std::getline(a1, row);
    std::string best;
    double best_p = 2;
    while (std::getline(a1, row)) {
      std::vector<std::string> c;
      std::stringstream ss(row);
      for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
      if (c.size() == 8 && c[3] == "latency" && std::stod(c[5]) < best_p) best_p = std::stod(c[5]), best = c[2];
    }
    std::getline(cc, row);
    std::getline(cc, row);
    EXPECT_EQ(row.substr(0, row.rfind(',')), "02,processuncued,process control," + best);
  }
  // the report's per-run performance, recomputed from the files, equals what each run reported
  std::map<std::string, double> reported;
  std::vector<json> of03;
  for (const auto& [protocol, runs] : both_) of03.insert(of03.end(), runs.begin(), runs.end());
  for (const auto* list : {&cued_, &uncued_, &of03})
    for (const auto& j : *list)
      reported[fs::path(j["files"]["eeg"].get<std::string>()).filename().string()] = j["performance"].get<double>();
  std::ifstream in(out + "/performance_runs.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "subject,session,task,run,kind,performance_percent,hits,stimuli,bci");
  int compared = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    const std::string file = "sub-" + c[0] + "_ses-" + c[1] + "_task-" + c[2] + "_run-" + c[3] + "_eeg.bdf";
    if (!reported.count(file)) continue;  // training runs
    EXPECT_NEAR(std::stod(c[5]), reported[file], 1e-3) << file;
    ++compared;
  }
  EXPECT_EQ(compared, 18 + 8);  // 02's and 03's
  // Figures 12-13 summary: mean and SD per session and kind
  const std::string sessions = slurp(out + "/performance_sessions.csv");
  EXPECT_NE(sessions.find("02,3,uncued,"), std::string::npos) << sessions;
  EXPECT_NE(sessions.find("02,1,training,"), std::string::npos) << sessions;
}

// A participant who used both BCIs (issue 29): filed under each, each figure and table with that
// BCI's runs only, every P300 row and table with its task.
TEST_F(FatigueStudy, ReportFilesAParticipantWhoUsedBothBcisUnderEach) {
  const std::string out = kRoot + "/report-both";
  const CliRun r = runCli("report " + kRoot + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string index = slurp(out + "/index.html");
  const auto fig13 = index.find("Figure 13:"), fig14 = index.find("Figure 14:"), fig15 = index.find("Figure 15:");
  ASSERT_TRUE(fig13 < fig14 && fig14 < fig15);
  EXPECT_NE(index.substr(fig13, fig14 - fig13).find("03, process control: uncued runs"), std::string::npos);
  EXPECT_NE(index.substr(fig14, fig15 - fig14).find("03, goal selection: uncued runs"), std::string::npos);
  EXPECT_EQ(index.find("No goal selection users"), std::string::npos);
  EXPECT_EQ(index.find("No process control users"), std::string::npos);
  for (const char* f : {"fig13_performance_03_process-control_uncued.svg", "fig14_performance_03_goal-selection_uncued.svg",
                        "fig12_p300_03_goaluncued.svg", "fig12_p300_03_processuncued.svg"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  // per session, the mean of that BCI's uncued runs only (each run's own reported performance)
  auto meanOf = [&](const std::string& protocol, int session) {
    double sum = 0;
    int n = 0;
    for (const auto& j : both_[protocol])
      if (j["files"]["eeg"].get<std::string>().find("_ses-" + std::to_string(session) + "_") != std::string::npos)
        sum += j["performance"].get<double>(), ++n;
    return n ? sum / n : -1;
  };
  int checked = 0;
  for (const auto& c : csvRows(out + "/performance_sessions.csv")) {
    if (c[0] != "03" || c[2] != "uncued") continue;
    ASSERT_EQ(c.size(), 7u);
    const std::string protocol = c[6] == "goal-selection" ? "goal-uncued" : "process-uncued";
    EXPECT_EQ(c[6] == "goal-selection" || c[6] == "process-control", true) << c[6];
    EXPECT_NEAR(std::stod(c[3]), meanOf(protocol, std::stoi(c[1])), 1e-3) << c[6] << " session " << c[1];
    EXPECT_EQ(c[5], "2");  // two runs of that BCI, not four
    ++checked;
  }
  EXPECT_EQ(checked, 4);  // 2 sessions x 2 BCIs
  // the comparison: 03 under each BCI with that BCI's uncued runs and P300 task
  int compared = 0;
  for (const auto& c : csvRows(out + "/comparison_bci.csv")) {
    if (c.size() < 8 || c[1] != "03") continue;
    const bool goal = c[0] == "goal selection";
    EXPECT_EQ(c[7], goal ? "goaluncued" : "processuncued");
    const std::string protocol = goal ? "goal-uncued" : "process-uncued";
    EXPECT_NEAR(std::stod(c[3]), (meanOf(protocol, 1) + meanOf(protocol, 2)) / 2, 1e-3);
    ++compared;
  }
  EXPECT_EQ(compared, 2);
  // P300: a row per task, never one trial joining both
  std::set<std::string> tasks;
  for (const auto& c : csvRows(out + "/p300.csv"))
    if (c[0] == "03") tasks.insert(c.back());
  EXPECT_EQ(tasks, (std::set<std::string>{"goaluncued", "processuncued"}));
  EXPECT_NE(index.find("<td>03</td><td>goal selection, uncued</td>"), std::string::npos);  // Tables IV-V' task column
  // the text of p300: the task in its own column, the ANOVA as a table, no JSON
  const CliRun p = runCli("p300 " + kRoot + "/sub-03");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_NE(p.out.find("goal selection, uncued"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("process control, uncued"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("ANOVA, subject 03, goal selection, uncued, IMAGINE"), std::string::npos) << p.out;
  EXPECT_EQ(p.out.find('{'), std::string::npos) << "no raw JSON without --json";
}

// The report in a real browser (issue 29, item 9): Debian's chromium, headless, loads index.html
// with a check appended that lists every missing figure, figure or table wider than the page and
// text cut off; every SVG, inlined in a page of its own, has each text inside its figure. The
// screenshot (report-1366.png beside the test's build folder) is for people to look at.
TEST_F(FatigueStudy, ReportRendersInARealBrowser) {
  const std::string out = kRoot + "/report-browser";
  ASSERT_EQ(runCli("report " + kRoot + " --out " + out).status, 0);
  const std::string check = R"(<script>
window.addEventListener('load', () => {
  const W = document.documentElement.clientWidth, problems = [];
  for (const img of document.images) {
    if (!img.complete || img.naturalWidth === 0) problems.push('missing figure ' + img.getAttribute('src'));
    if (img.getBoundingClientRect().right > W + 0.5) problems.push('figure wider than the page: ' + img.getAttribute('src'));
  }
  for (const t of document.querySelectorAll('table'))
    if (t.getBoundingClientRect().right > W + 0.5) problems.push('table wider than the page: ' + t.textContent.slice(0, 60));
  for (const el of document.querySelectorAll('td,th,p,h1,h2,h3,summary'))
    if (el.scrollWidth > el.clientWidth + 1 && getComputedStyle(el).overflow !== 'visible')
      problems.push('text cut off: ' + el.textContent.slice(0, 60));
  for (const svg of document.querySelectorAll('svg')) {
    const box = svg.getBoundingClientRect();
    for (const t of svg.querySelectorAll('text')) {
      const r = t.getBoundingClientRect();
      if (t.textContent.trim() && (r.left < box.left - 1 || r.right > box.right + 1 || r.top < box.top - 1 || r.bottom > box.bottom + 1))
        problems.push('text outside its figure ' + svg.dataset.file + ': ' + t.textContent);
    }
  }
  const pre = document.createElement('pre');
  pre.id = 'sabci-check';
  pre.textContent = JSON.stringify({images: document.images.length, svgs: document.querySelectorAll('svg').length, problems});
  document.body.appendChild(pre);
});
</script>)";
  auto render = [&](const std::string& page, const std::string& shot) {
    const std::string profile = kRoot + "/chromium-profile";
    const std::string cmd = "timeout 120 " SABCI_CHROMIUM " --headless --no-sandbox --disable-gpu --hide-scrollbars "
                            "--user-data-dir=" + profile + " --window-size=1366,768 --virtual-time-budget=10000 " +
                            (shot.empty() ? std::string("--dump-dom ") : "--screenshot=" + shot + " ") + "file://" + page;
    return runShell(cmd);
  };
  auto result = [](const CliRun& r) {
    const auto at = r.out.find("<pre id=\"sabci-check\">");
    if (at == std::string::npos) return json();
    const auto from = at + std::string("<pre id=\"sabci-check\">").size();
    std::string text = r.out.substr(from, r.out.find("</pre>", from) - from);
    for (const auto& [esc, ch] : {std::pair{"&quot;", "\""}, std::pair{"&lt;", "<"}, std::pair{"&gt;", ">"}, std::pair{"&amp;", "&"}})
      for (auto p = text.find(esc); p != std::string::npos; p = text.find(esc, p)) text.replace(p, std::string(esc).size(), ch);
    return json::parse(text, nullptr, false);
  };
  // the page as the user sees it
  std::string index = slurp(out + "/index.html");
  const std::string checked = out + "/index-checked.html";
  std::ofstream(checked) << index.insert(index.rfind("</body>"), check);
  const CliRun dom = render(checked, "");
  ASSERT_EQ(dom.status, 0) << dom.err;
  const json page = result(dom);
  ASSERT_TRUE(page.is_object()) << "no check result in the DOM: " << dom.out.substr(0, 400);
  EXPECT_GE(page["images"].get<int>(), 20);
  EXPECT_EQ(page["problems"], json::array()) << page.dump(2);
  // every figure's texts inside it
  std::string svgs = "<!doctype html><html><body>";
  int n = 0;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".svg") {
      std::string svg = slurp(e.path());
      svg.insert(4, " data-file=\"" + e.path().filename().string() + "\"");
      svgs += "<div>" + svg + "</div>";
      ++n;
    }
  const std::string figures = out + "/figures-checked.html";
  std::ofstream(figures) << svgs << check << "</body></html>";
  const json figs = result(render(figures, ""));
  ASSERT_TRUE(figs.is_object());
  EXPECT_EQ(figs["svgs"].get<int>(), n);
  EXPECT_EQ(figs["problems"], json::array()) << figs.dump(2);
  // a screenshot to look at
  const std::string shot = std::string(SABCI_BINARY_DIR) + "/report-1366.png";
  EXPECT_EQ(render(out + "/index.html", shot).status, 0);
  EXPECT_GT(fs::file_size(shot), 10000u);
}

TEST(P300Cli, TargetsVersusNonTargetsOnTheBci2000Speller) {
  const CliRun r = runCli("p300 " + std::string(SABCI_SHARED_EEG) +
                          "/bci2000/eeg3_1.dat --channels Pz --events StimulusType=1=target,StimulusType=0=nontarget --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["per_trial"].size(), 2u);
  std::map<std::string, json> by;
  for (const auto& row : j["per_trial"]) by[row["class"]] = row;
  EXPECT_EQ(by["target"]["epochs"], 120);
  EXPECT_GT(by["target"]["amplitude_uv"].get<double>(), by["nontarget"]["amplitude_uv"].get<double>() + 3.0);
  EXPECT_TRUE(j.contains("anova_error"));  // one recording: no sessions to compare
  const CliRun bad = runCli("p300 " + std::string(SABCI_SHARED_EEG) + "/bci2000/eeg3_1.dat --channels Xx9");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("no channel Xx9"), std::string::npos) << bad.err;
}

TEST_F(FatigueStudy, TrainReadsASessionsTrainingRunsByDefaultAndNamesThem) {
  const std::string ses1 = kRoot + "/sub-02/ses-1", ses2 = kRoot + "/sub-02/ses-2";
  const std::string quick = " --pipeline csp --cv 3 --repeats 1";
  const CliRun t = runCli("train " + ses1 + quick + " --json");
  ASSERT_EQ(t.status, 0) << t.err;
  const json j = json::parse(t.out);
  EXPECT_EQ(j["runs"], json({"training_run-1", "training_run-2"})) << "not the process-cued run of the same session";
  const CliRun human = runCli("train " + ses1 + quick);
  EXPECT_NE(human.out.find("trained on 2 runs: training_run-1, training_run-2"), std::string::npos) << human.out;
  const CliRun cued = runCli("train " + ses1 + quick + " --runs processcued --json");
  ASSERT_EQ(cued.status, 0) << cued.err;
  EXPECT_EQ(json::parse(cued.out)["runs"], json({"processcued_run-1"}));
  const CliRun all = runCli("train " + ses1 + quick + " --runs all --json");
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_EQ(json::parse(all.out)["runs"].size(), 8u);  // 2 training, 1 cued, 5 uncued
  const CliRun none = runCli("train " + ses2 + quick);  // session 2 has no training run
  EXPECT_EQ(none.status, 2) << none.err;
  EXPECT_NE(none.err.find("no recording of the runs training"), std::string::npos) << none.err;
  const CliRun bad = runCli("train " + ses1 + quick + " --runs 'train ing'");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--runs: 'train ing' is not a task"), std::string::npos) << bad.err;
}
