// scripts/reproduce-paper and scripts/paper-comparison (issue 19, item 3): the comparison marks
// exactly the cells where a reproduction disagrees with the paper; a reproduction of S1 over two
// sessions runs end to end through the real sabci-cli and writes the report and the comparison.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;

namespace {

std::string lineStarting(const std::string& text, const std::string& start) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(start, 0) == 0) return line;
  return "";
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

int shell(const std::string& cmd) { return runShell(cmd).status; }

}  // namespace

TEST(PaperComparison, MarksExactlyTheDisagreements) {
  const fs::path dir = fs::temp_directory_path() / ("sabci_cmp_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // S1 session 1: training 66 (paper 65: agrees), cued 40 (paper 18: more than 10 apart)
  write(dir / "performance_sessions.csv",
        "subject,session,kind,mean_percent,sd_percent,runs\nS1,1,training,66,5,5\nS1,1,cued,40,3,3\n");
  // S1 latency trial p 0.01 (paper 0.0147: both significant), amplitude trial 0.01 (paper 0.0676: not)
  write(dir / "table4_anova2.csv",
        "subject,task,measure,factor,F,p,df,df_error\nS1,processuncued,latency,trial,4,0.01,4,30\n"
        "S1,processuncued,amplitude,trial,4,0.01,4,30\n");
  // S4 Pz amplitude p 0.5 (paper 0.0019: significant there)
  write(dir / "table5_anova1.csv",
        "subject,task,channel,measure,F,p,df,df_error\nS4,goaluncued,Pz,amplitude,1,0.5,4,10\n");
  write(dir / "comparison_channels.csv", "subject,task,bci,channel,latency_p\nS1,processuncued,process control,Pz,0.01\n");
  // S1 session 1 at the paper's channel O1 (l.309): amplitude lower at the last trial than at the
  // first (as the paper) though its least-squares slope rises (+0.8); latency falling (the paper:
  // rising). Pz, sabci's own lowest-p channel, is not the one compared.
  std::string p300 = "subject,session,trial,channel,amplitude_uv,latency_ms,class,epochs,task\n";
  const int amplitude[] = {10, 2, 2, 12, 9};
  for (int t = 1; t <= 5; ++t) {
    p300 += "S1,1," + std::to_string(t) + ",O1," + std::to_string(amplitude[t - 1]) + "," +
            std::to_string(400 - 10 * t) + ",IMAGINE,20,processuncued\n";
    p300 += "S1,1," + std::to_string(t) + ",Pz,1," + std::to_string(300 + 10 * t) + ",IMAGINE,20,processuncued\n";
  }
  write(dir / "p300.csv", p300);
  const fs::path md = dir / "cmp.md";
  ASSERT_EQ(shell(std::string(SABCI_SOURCE_DIR) + "/scripts/paper-comparison " + dir.string() + " > " + md.string()), 0);
  const std::string text = slurp(md);
  EXPECT_EQ(lineStarting(text, "| S1 | training"), "| S1 | training | 65 | 66 | 64 | - | 63 | - |");
  EXPECT_EQ(lineStarting(text, "| S1 | cued"), "| S1 | cued | 18 | **40** | 25 | - | 29 | - |");
  // F and p of each, the paper's first
  const std::string t4 = lineStarting(text, "| S1 | F 3.69, p 0.0147");
  EXPECT_NE(t4.find("F 3.69, p 0.0147 / F 4, p 0.01 |"), std::string::npos) << t4;
  EXPECT_NE(t4.find("F 2.45, p 0.0676 / **F 4, p 0.01**"), std::string::npos) << t4;
  const std::string t5 = lineStarting(text, "| S4 | F 1.68, p 0.2311");
  EXPECT_NE(t5.find("F 9.5, p 0.0019 / **F 1, p 0.5**"), std::string::npos) << t5;
  const std::string tr = lineStarting(text, "| S1 | O1");
  EXPECT_NE(tr.find("| - / - (slope 0.8)"), std::string::npos) << tr;      // amplitude s1: last below first, as the paper
  EXPECT_NE(tr.find("| + / **-** (slope -10)"), std::string::npos) << tr;  // latency s1: the other sign
  EXPECT_EQ(tr.substr(tr.size() - 6), "| Pz |") << tr;                      // sabci's own choice, shown
  // a missing file is refused by name
  fs::remove(dir / "p300.csv");
  EXPECT_EQ(shell(std::string(SABCI_SOURCE_DIR) + "/scripts/paper-comparison " + dir.string() + " > /dev/null 2>&1"), 2);
  fs::remove_all(dir);
}

TEST(ReproducePaper, S1OverTwoSessionsEndToEnd) {
  const fs::path out = fs::temp_directory_path() / ("sabci_paper_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string(SABCI_SOURCE_DIR) + "/scripts/reproduce-paper --cli " + SABCI_CLI +
                          " --subjects S1 --sessions 2 --out " + out.string() + " 2> " + out.string() + ".err";
  ASSERT_EQ(shell(cmd), 0) << slurp(out.string() + ".err") << slurp(out / "reproduce.log");
  // 2 sessions x (5 training + 3 cued + 5 uncued) runs, a model per session
  int bdf = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) bdf += e.path().extension() == ".bdf";
  EXPECT_EQ(bdf, 26);
  const fs::path models = out / "derivatives" / "sabci-models";
  EXPECT_TRUE(fs::exists(models / "sub-S1_ses-1_model.json"));
  EXPECT_TRUE(fs::exists(models / "sub-S1_ses-2_model.json"));
  // one classifier per participant (the paper, l.261, l.322): the last training session's, in
  // every BCI run of both sessions
  const std::string last = slurp(models / "sub-S1_ses-2_model.json");
  int bci_runs = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (!name.ends_with("_model.json") || e.path().string().find("/sourcedata/") == std::string::npos) continue;
    ++bci_runs;
    EXPECT_EQ(slurp(e.path()), last) << e.path();
  }
  EXPECT_EQ(bci_runs, 16);
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  const std::string md = slurp(out / "paper-comparison.md");
  for (const char* part : {"## Performance per session", "## Table IV", "## Table V", "## Figures 15-16"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
  // the training row: the paper's per-run training accuracy of each session's classifier
  const std::string training = lineStarting(md, "| S1 | training");
  EXPECT_EQ(training.rfind("| S1 | training | 65 | ", 0), 0u) << training;
  EXPECT_TRUE(training.size() > 10 && training.substr(training.size() - 10) == "| 63 | - |") << training;  // no session 3
  std::istringstream cells(training);
  std::string cell;
  std::vector<std::string> c;
  while (std::getline(cells, cell, '|')) c.push_back(cell);
  ASSERT_GE(c.size(), 7u);
  for (const std::size_t k : {4u, 6u}) {  // sabci s1, s2
    std::string v = c[k];
    v.erase(std::remove(v.begin(), v.end(), '*'), v.end());
    const double pct = std::stod(v);
    EXPECT_GT(pct, 40.0) << training;  // 3 classes: chance is 33 %
    EXPECT_LE(pct, 100.0) << training;
  }
  // the two-way ANOVA had sessions as replicates: a p for S1's latency trial effect
  const std::string t4 = lineStarting(md, "| S1 | F 3.69, p 0.0147");
  EXPECT_EQ(t4.find("0.0147 / - "), std::string::npos) << t4;
  EXPECT_TRUE(t4.find("0.0147 / F ") != std::string::npos || t4.find("0.0147 / **F ") != std::string::npos)
      << t4;  // sabci's F beside the paper's (bold where they disagree)
  // the trends at the paper's channel (O1 for S1), first trial against the last, the slope beside
  const std::string trend = lineStarting(md, "| S1 | O1 |");
  EXPECT_NE(trend.find("(slope "), std::string::npos) << md;
  fs::remove_all(out);
  fs::remove(out.string() + ".err");
}

// docs/paper.md's side-by-side tables are exactly what scripts/paper-comparison makes of the
// reproduction's CSVs stored beside them (scripts/reproduce-paper --docs writes both), and every
// figure it shows is there.
TEST(PaperDoc, TheTablesAreTheComparisonOfTheStoredReproduction) {
  const fs::path src = SABCI_SOURCE_DIR;
  const std::string doc = slurp(src / "docs" / "paper.md");
  const std::string begin = "<!-- paper-comparison: begin -->\n", end = "<!-- paper-comparison: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos && b < e) << "docs/paper.md has no generated block";
  const std::string block = doc.substr(b + begin.size(), e - b - begin.size());
  const CliRun made = runShell((src / "scripts" / "paper-comparison").string() + " " +
                               (src / "docs" / "figures" / "paper" / "data").string() + " | sed -n '/^## /,$p'");
  ASSERT_EQ(made.status, 0) << made.err;
  EXPECT_EQ(block, made.out);
  for (std::size_t at = doc.find("](figures/"); at != std::string::npos; at = doc.find("](figures/", at + 1)) {
    const std::string link = doc.substr(at + 2, doc.find(')', at) - at - 2);
    EXPECT_TRUE(fs::exists(src / "docs" / link)) << link;
  }
}
