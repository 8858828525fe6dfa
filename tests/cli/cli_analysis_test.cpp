// sabci-cli p300 and report on a simulated three-session study of a participant with a fatigue
// trend (process-control, uncued runs), and p300 on the shared BCI2000 speller recording.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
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
  }
  static void TearDownTestSuite() { fs::remove_all(kRoot); }
  static std::vector<json> cued_, uncued_;
};
std::vector<json> FatigueStudy::cued_, FatigueStudy::uncued_;

}  // namespace

TEST_F(FatigueStudy, P300ShowsTheTrendWithSignificantTrialEffects) {
  const std::string csv = kRoot + "/p300.csv";
  const CliRun r = runCli("p300 " + kRoot + " --json --csv " + csv);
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
  for (const char* part : {"Table III:", "Figure 12:", "Figure 13:", "Figure 14:", "Figure 15:", "Figure 16:",
                           "Table IV:", "Table V:", "goal-selection users compared"}) {
    const std::size_t found = index.find(part, at);
    EXPECT_NE(found, std::string::npos) << part << " missing or out of order";
    if (found != std::string::npos) at = found;
  }
  EXPECT_NE(index.find("No goal selection users in this study"), std::string::npos);  // Figure 14 for this study
  for (const char* f : {"fig12_p300_02_processuncued.svg", "fig12_p300_02_processuncued.csv",
                        "fig13_performance_02_uncued.svg", "fig13_performance_02_training.svg",
                        "fig15_amplitude_02_processuncued.svg", "fig15_amplitude_02_processuncued_Pz.svg",
                        "fig16_latency_02_processuncued.svg", "fig16_latency_02_processuncued_Pz.svg",
                        "table4_anova2.csv", "table5_anova1.csv", "comparison_channels.csv", "comparison_bci.csv",
                        "performance_sessions.csv", "table3_features.csv", "p300.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_NE(slurp(out + "/fig12_p300_02_processuncued.svg").find("<svg"), std::string::npos);
  // Table III: the model trained on session 1's training runs, at session 1, with the paper's
  // training accuracy over the two recorded runs (an SD, not a CV figure with SD 0)
  {
    std::ifstream t3(out + "/table3_features.csv");
    std::string head, row;
    std::getline(t3, head);
    EXPECT_EQ(head, "subject,session,pair,channel,band_lo_hz,band_hi_hz,cv_accuracy,training_accuracy,training_sd,training_runs");
    int rows = 0;
    while (std::getline(t3, row)) {
      ++rows;
      EXPECT_EQ(row.substr(0, 5), "02,1,") << row;
      EXPECT_EQ(row.substr(row.rfind(',')), ",2") << row;  // two training runs
    }
    EXPECT_GE(rows, 3);  // three pairs, a feature or more each
  }
  // the training bar is that accuracy, with its SD over the runs
  bool training_bar = false;
  {
    std::ifstream ps(out + "/performance_sessions.csv");
    std::string row;
    while (std::getline(ps, row))
      if (row.rfind("02,1,training,", 0) == 0) training_bar = row.substr(row.rfind(',')) == ",2";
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
  for (const auto* list : {&cued_, &uncued_})
    for (const auto& j : *list)
      reported[fs::path(j["files"]["eeg"].get<std::string>()).filename().string()] = j["performance"].get<double>();
  std::ifstream in(out + "/performance_runs.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "subject,session,task,run,kind,performance_percent,hits,stimuli");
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
  EXPECT_EQ(compared, 18);
  // Figures 12-13 summary: mean and SD per session and kind
  const std::string sessions = slurp(out + "/performance_sessions.csv");
  EXPECT_NE(sessions.find("02,3,uncued,"), std::string::npos) << sessions;
  EXPECT_NE(sessions.find("02,1,training,"), std::string::npos) << sessions;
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
