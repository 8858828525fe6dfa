// Issue 33: a simulated dataset (simulate-dataset) evaluated as a whole (evaluate DATASET_DIR):
// subjects and sessions found, the same table from --jobs 1 and --jobs 2, from a resumed
// evaluation, from `evaluate merge` of the per-subject files and from the Slurm job array's
// tasks (the written script run task by task, as Slurm runs it: SLURM_ARRAY_TASK_ID 0..N-1), and
// bad input refused with the file that is at fault.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_test_util.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path& dataset() {  // 3 participants x 2 sessions x 2 training runs, made once
  static const fs::path root = [] {
    const fs::path r = fs::temp_directory_path() / ("sabci_dataset_" + std::to_string(::getpid()));
    fs::remove_all(r);
    const CliRun s = runCli("simulate-dataset --participants 3 --sessions 2 --out " + r.string() + " --seed 5 --json");
    EXPECT_EQ(s.status, 0) << s.err;
    return r;
  }();
  return root;
}

json evaluate(const std::string& extra) {
  const CliRun r = runCli("evaluate " + dataset().string() + " --pipelines csp,mdm --json " + extra);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? json::parse(r.out) : json();
}

}  // namespace

TEST(CliDataset, SimulateDatasetWritesEveryParticipantsSessionsAndProfile) {
  const fs::path& root = dataset();
  for (const char* s : {"001", "002", "003"}) {
    for (const char* ses : {"ses-1", "ses-2"})
      for (const char* run : {"run-1", "run-2"})
        EXPECT_TRUE(fs::exists(root / ("sub-" + std::string(s)) / ses / "eeg" /
                               ("sub-" + std::string(s) + "_" + ses + "_task-training_" + run + "_eeg.bdf")));
    // the profile is on record and is a profile `run --sim-profile FILE` reads
    const fs::path profile = root / "sourcedata" / "sabci-profiles" / ("sub-" + std::string(s) + ".yaml");
    ASSERT_TRUE(fs::exists(profile));
    EXPECT_NE(slurp(profile).find("erd_depth"), std::string::npos);
  }
  // the participants differ (spread), and the same seed draws the same ones
  EXPECT_NE(slurp(root / "sourcedata/sabci-profiles/sub-001.yaml"), slurp(root / "sourcedata/sabci-profiles/sub-002.yaml"));
  const fs::path again = root.string() + "_again";
  fs::remove_all(again);
  ASSERT_EQ(runCli("simulate-dataset --participants 1 --sessions 1 --runs 1 --out " + again.string() + " --seed 5").status, 0);
  const std::string a = slurp(root / "sourcedata/sabci-profiles/sub-001.yaml"), b = slurp(again / "sourcedata/sabci-profiles/sub-001.yaml");
  // session 1's draw is the same; the 2-session dataset adds its later-session lines
  EXPECT_EQ(a.substr(0, a.find("shift:")), b.substr(0, b.find("shift:") == std::string::npos ? b.size() : b.find("shift:")));
  // a folder that already holds the subjects is refused, nothing written over
  const CliRun twice = runCli("simulate-dataset --participants 1 --sessions 1 --out " + again.string());
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("sub-001"), std::string::npos) << twice.err;
  fs::remove_all(again);
}

TEST(CliDataset, EveryJobsCountResumeMergeAndTheSlurmArrayGiveOneTable) {
  const fs::path root = dataset();
  const fs::path r1 = root.string() + "_r1", r2 = root.string() + "_r2", rs = root.string() + "_slurm";
  for (const auto& d : {r1, r2, rs}) fs::remove_all(d);
  const json one = evaluate("--jobs 1 --results " + r1.string());
  const json two = evaluate("--jobs 2 --results " + r2.string());
  ASSERT_TRUE(one.contains("pipelines"));
  EXPECT_EQ(one["subjects"], json({"001", "002", "003"}));
  EXPECT_EQ(one["evaluated"], 3);
  EXPECT_EQ(one["pipelines"], two["pipelines"]);  // identical numbers whatever the threads
  EXPECT_EQ(one["pipelines"]["csp"]["accuracy"]["per_subject"].size(), 3u);
  // each subject's file holds its two sessions
  const json f = json::parse(slurp(r1 / "sub-002.json"));
  EXPECT_EQ(f["sessions"].size(), 2u);
  EXPECT_EQ(f["pipelines"]["mdm"]["sessions"].size(), 2u);

  // interrupted after two subjects: the third alone is evaluated, the table the same
  fs::remove(r1 / "sub-003.json");
  const json resumed = evaluate("--results " + r1.string());
  EXPECT_EQ(resumed["evaluated"], 1);
  EXPECT_EQ(resumed["resumed"], 2);
  EXPECT_EQ(resumed["pipelines"], one["pipelines"]);
  // other settings are not resumed from these files
  const json other = evaluate("--results " + r1.string() + " --repeats 2");
  EXPECT_EQ(other["evaluated"], 3);

  // the Slurm array: the script names one task per subject; each task run as Slurm runs it
  const CliRun script = runCli("evaluate " + root.string() + " --pipelines csp,mdm --slurm " + rs.string() + " --results " +
                               (rs / "results").string() + " --json");
  ASSERT_EQ(script.status, 0) << script.err;
  const std::string text = slurp(rs / "evaluate.sbatch");
  EXPECT_NE(text.find("#SBATCH --array=0-2"), std::string::npos) << text;
  EXPECT_NE(text.find("#SBATCH --cpus-per-task=1"), std::string::npos);
  for (int task = 0; task < 3; ++task) {
    const CliRun t = runShell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " + (rs / "evaluate.sbatch").string());
    ASSERT_EQ(t.status, 0) << t.err;
  }
  const CliRun merged = runCli("evaluate merge " + (rs / "results/sub-001.json").string() + " " +
                               (rs / "results/sub-002.json").string() + " " + (rs / "results/sub-003.json").string() + " --json");
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_EQ(json::parse(merged.out)["pipelines"], one["pipelines"]);
  for (const auto& d : {r1, r2, rs}) fs::remove_all(d);
}

TEST(CliDataset, CrossSessionOverTheDatasetTestsEachSubjectsSessions) {
  const fs::path res = dataset().string() + "_cross";
  fs::remove_all(res);
  const json j = evaluate("--protocol cross-session --results " + res.string());
  ASSERT_TRUE(j.contains("pipelines"));
  EXPECT_EQ(j["evaluation"]["kind"], "cross-session");
  const json f = json::parse(slurp(res / "sub-001.json"));
  EXPECT_EQ(f["pipelines"]["csp"]["accuracy"]["per_session"].size(), 2u);  // both sessions tested
  fs::remove_all(res);
}

TEST(CliDataset, BadInputIsRefusedNamingWhatIsWrong) {
  const fs::path root = dataset();
  const CliRun nobody = runCli("evaluate " + root.string() + " --pipelines csp --subject 042 --results /tmp/sabci_nobody");
  EXPECT_EQ(nobody.status, 2);
  EXPECT_NE(nobody.err.find("sub-042"), std::string::npos) << nobody.err;
  // a file that is not a subject's result, and two of other settings, named with the field
  const fs::path d = root.string() + "_bad";
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "junk.json") << "{\"not\": 1}";
  CliRun m = runCli("evaluate merge " + (d / "junk.json").string());
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.err.find("junk.json:1: subject"), std::string::npos) << m.err;
  ASSERT_EQ(runCli("evaluate " + root.string() + " --pipelines csp --subject 001 --results " + (d / "a").string()).status, 0);
  ASSERT_EQ(runCli("evaluate " + root.string() + " --pipelines csp --subject 002 --repeats 2 --results " + (d / "b").string()).status, 0);
  m = runCli("evaluate merge " + (d / "a/sub-001.json").string() + " " + (d / "b/sub-002.json").string());
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.err.find("sub-002.json:1: evaluation"), std::string::npos) << m.err;
  // options of a dataset on sessions
  const CliRun not_dataset = runCli("evaluate " + (root / "sub-001/ses-1").string() + " --pipelines csp --slurm /tmp/x");
  EXPECT_EQ(not_dataset.status, 2);
  fs::remove_all(d);
}

// Any BIDS-EEG dataset, not only sabci's: EEGMMIDB's S001 imagery runs laid out as BIDS
// (sub-S001/eeg/..._run-N_eeg.edf) evaluate to the figures of the same runs given as one session.
TEST(CliDataset, ABidsLayoutOfOtherRecordingsEvaluatesAsItsRunsDo) {
  const fs::path root = fs::temp_directory_path() / ("sabci_bids_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "sub-S001/eeg");
  std::ofstream(root / "dataset_description.json") << R"({"Name": "EEGMMIDB S001", "BIDSVersion": "1.8.0"})";
  const std::string shared = SABCI_SHARED_EEG;
  fs::create_symlink(shared + "/eegmmidb/S001R04.edf", root / "sub-S001/eeg/sub-S001_task-imagery_run-1_eeg.edf");
  fs::create_symlink(shared + "/eegmmidb/S001R08.edf", root / "sub-S001/eeg/sub-S001_task-imagery_run-2_eeg.edf");
  const CliRun d = runCli("evaluate " + root.string() + " --events T1=LHIM,T2=RHIM --pipelines ts-lr --repeats 10 --json --results " +
                          (root / "results").string());
  ASSERT_EQ(d.status, 0) << d.err;
  const CliRun s = runCli("evaluate " + shared + "/eegmmidb/S001R04.edf+" + shared +
                          "/eegmmidb/S001R08.edf --events T1=LHIM,T2=RHIM --pipelines ts-lr --repeats 10 --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const json dj = json::parse(d.out), sj = json::parse(s.out);
  EXPECT_EQ(dj["subjects"], json({"S001"}));
  EXPECT_DOUBLE_EQ(dj["pipelines"]["ts-lr"]["accuracy"]["mean"].get<double>(), sj["pipelines"]["ts-lr"]["accuracy"]["mean"].get<double>());
  EXPECT_DOUBLE_EQ(dj["pipelines"]["ts-lr"]["roc_auc"]["mean"].get<double>(), sj["pipelines"]["ts-lr"]["roc_auc"]["mean"].get<double>());
  fs::remove_all(root);
}
