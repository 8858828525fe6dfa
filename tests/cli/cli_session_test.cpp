// A whole simulated study from the command line, as a new user runs it (issue 9, "must show"):
// training x5 -> train -> goal-cued, goal-uncued; process-cued, process-uncued; every run's
// reported performance recomputed here from the recorded files, and the recordings read back
// through libbiosig with their events at the protocol's times.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <edflib.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli_test_util.hpp"
#include "sabci/analysis/performance.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/eeg/xdf_file.hpp"
#include <xdf.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Row = std::map<std::string, std::string>;
using sabci::analysis::readTsv;  // the runs' files as core's performance reads them

std::vector<Row> ofType(const std::vector<Row>& rows, const std::string& type) {
  std::vector<Row> out;
  for (const auto& r : rows)
    if (r.at("trial_type") == type) out.push_back(r);
  return out;
}

double d(const Row& r, const std::string& k) { return std::stod(r.at(k)); }

const std::string kRoot = "/tmp/sabci_study_" + std::to_string(::getpid());
const std::string kProtocols = std::string(SABCI_SOURCE_DIR) + "/protocols/";

json runProtocol(const std::string& protocol, const std::string& extra = "") {
  const CliRun r = runCli("run --protocol " + kProtocols + protocol + ".yaml --participant 01 --session 1 --out " +
                          kRoot + " --seed 4 --sim-profile skilled --json " + extra);
  EXPECT_EQ(r.status, 0) << protocol << ": " << r.err;
  return r.status == 0 ? json::parse(r.out) : json::object();
}

class WholeStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kRoot);
    for (int i = 0; i < 5; ++i) training_.push_back(runProtocol("training"));
    // the model is a derivative of the training runs: BIDS' place for it is derivatives/
    fs::create_directories(kRoot + "/derivatives");
    // the cued and uncued runs use a tangent space + logistic regression model (issue 18)
    const CliRun t = runCli("train " + kRoot + "/sub-01/ses-1 --pipeline ts-lr --cv 5 --repeats 2 --out " + kRoot +
                            "/derivatives/model.json --json");
    ASSERT_EQ(t.status, 0) << t.err;
    train_ = json::parse(t.out);
    for (const char* p : {"goal-cued", "goal-uncued", "process-cued", "process-uncued"})
      runs_[p] = runProtocol(p, "--model " + kRoot + "/derivatives/model.json");
  }
  static void TearDownTestSuite() { fs::remove_all(kRoot); }
  static std::vector<json> training_;
  static json train_;
  static std::map<std::string, json> runs_;
};
std::vector<json> WholeStudy::training_;
json WholeStudy::train_;
std::map<std::string, json> WholeStudy::runs_;

}  // namespace

std::string trainingRuns(const std::vector<json>& training) {
  std::string files;
  for (const auto& t : training) files += " " + t["files"]["eeg"].get<std::string>();
  return files;
}

TEST_F(WholeStudy, TrainingRunsRecordAndTrainAModel) {
  ASSERT_EQ(training_.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(training_[i]["run"], static_cast<int>(i) + 1);  // the next free run, each time
    EXPECT_EQ(training_[i]["trials"], 30);
    EXPECT_TRUE(training_[i]["performance"].is_null());       // training runs are not classified
    EXPECT_LT(training_[i]["wall_s"].get<double>(), training_[i]["virtual_s"].get<double>());
  }
  EXPECT_EQ(train_["n_trials"], 150);
  EXPECT_EQ(train_["pipeline"], "ts-lr");
  EXPECT_GT(train_["cv_accuracy"].get<double>(), 0.45);  // chance is 1/3
}

// Online is what was validated offline (issue 18): the cued runs' accuracy with the ts-lr model
// lies within the CV estimate's spread (2 SD: the folds' SD, or the binomial SD of the 30 cued
// trials where that is larger).
TEST_F(WholeStudy, OnlineAccuracyOnCuedRunsLiesWithinTheCvSpread) {
  const double cv = train_["cv_accuracy"].get<double>(), sd = train_["cv_sd"].get<double>();
  const double online = (runs_.at("goal-cued")["performance"].get<double>() + runs_.at("process-cued")["performance"].get<double>()) / 200.0;
  const double spread = 2 * std::max(sd, std::sqrt(cv * (1 - cv) / 30.0));
  std::printf("cued runs online %.3f, CV %.3f ± %.3f (allowed ± %.3f)\n", online, cv, sd, spread);
  EXPECT_NEAR(online, cv, spread) << "online " << online << ", CV " << cv << " ± " << sd;
}

// The paper chose "the classifier with the highest performance obtained at the last training
// session": train with candidates keeps the one with the best CV accuracy.
TEST_F(WholeStudy, TrainKeepsTheBestOfSeveralPipelines) {
  const CliRun t = runCli("train" + trainingRuns(training_) + " --pipeline paper,ts-lr,mdm --cv 5 --repeats 1 --json");
  ASSERT_EQ(t.status, 0) << t.err;
  const json j = json::parse(t.out);
  ASSERT_EQ(j["candidates"].size(), 3u);
  double best = -1;
  std::string chosen;
  for (const auto& c : j["candidates"]) {
    if (c["cv_accuracy"].get<double>() > best) best = c["cv_accuracy"].get<double>(), chosen = c["pipeline"];
    if (c["chosen"].get<bool>()) EXPECT_EQ(c["pipeline"], j["pipeline"]);
  }
  EXPECT_EQ(j["pipeline"], chosen);
  EXPECT_DOUBLE_EQ(j["cv_accuracy"].get<double>(), best);
}

// issue 18, item 5: the paper's Table III procedure on a simulated training session: 3-5
// features per pair, bands of 2, 4 or 6 Hz within 7-29 Hz, and the paper's training accuracy
// (the classifier re-run on each recorded run) beside the CV figure.
TEST_F(WholeStudy, ThePapersTableIIIProcedureAndTrainingAccuracy) {
  const CliRun t = runCli("train" + trainingRuns(training_) + " --pipeline paper --paper-procedure --cv 5 --repeats 1 --json");
  ASSERT_EQ(t.status, 0) << t.err;
  const json j = json::parse(t.out);
  ASSERT_EQ(j["run_accuracy"]["runs"].size(), 5u) << "one figure per recorded training run";
  for (const auto& r : j["run_accuracy"]["runs"]) {
    EXPECT_EQ(r["trials"], 30);
    EXPECT_GE(r["accuracy"].get<double>(), 0.0);
  }
  EXPECT_GE(j["run_accuracy"]["sd"].get<double>(), 0.0);
  const json m = j["model"];
  ASSERT_EQ(m["pairs"].size(), 3u);
  for (const auto& p : m["pairs"]) {
    const auto n = p["features"].size();
    EXPECT_GE(n, 3u);
    EXPECT_LE(n, 5u);
    for (const auto& f : p["features"]) {
      const double lo = f["band_hz"][0], hi = f["band_hz"][1];
      EXPECT_GE(lo, 7.0);
      EXPECT_LE(hi, 29.0);
      const double w = hi - lo;
      EXPECT_TRUE(w == 2.0 || w == 4.0 || w == 6.0) << w;
    }
  }
  EXPECT_EQ(runCli("train " + kRoot + "/sub-01/ses-1 --pipeline csp --paper-procedure").status, 2);
}

TEST_F(WholeStudy, ReportedPerformanceIsRecomputedFromTheRecordedFiles) {
  for (const char* p : {"goal-cued", "process-cued"}) {
    const json& j = runs_.at(p);
    const auto rows = readTsv(j["files"]["decisions"].get<std::string>());
    ASSERT_EQ(rows.size(), 15u) << p;
    int hits = 0;
    for (const auto& r : rows) hits += r.at("cue") == r.at("decision");
    EXPECT_NEAR(j["performance"].get<double>(), 100.0 * hits / 15.0, 1e-9) << p;
  }
  {
    const json& j = runs_.at("goal-uncued");
    const auto rows = readTsv(j["files"]["decisions"].get<std::string>());
    ASSERT_EQ(rows.size(), 15u);
    int hits = 0;
    for (const auto& r : rows) {
      EXPECT_NE(r.at("intent"), "n/a");
      hits += r.at("intent") == r.at("decision");
    }
    EXPECT_NEAR(j["performance"].get<double>(), 100.0 * hits / 15.0, 1e-9);
    // the intent is in the events too, between the decision and the robot's action
    const auto ev = readTsv(j["files"]["events"].get<std::string>());
    EXPECT_EQ(ofType(ev, "intent").size(), 15u);
  }
  {
    // Process uncued: replay the recorded actions from home; a stimulus counts when its step
    // brought the effector closer to [0, 300, -49] or its axis change went to y.
    const json& j = runs_.at("process-uncued");
    const auto actions = ofType(readTsv(j["files"]["events"].get<std::string>()), "action");
    ASSERT_EQ(actions.size(), 20u);
    double pos[3] = {0, 155.5, 284.3};
    const double target[3] = {0, 300, -49};
    auto dist = [&] { return std::hypot(pos[0] - target[0], pos[1] - target[1], pos[2] - target[2]); };
    int hits = 0;
    for (const auto& a : actions) {
      const std::string v = a.at("value");
      if (v.rfind("step ", 0) == 0 && v.find('(') == std::string::npos) {
        const int axis = v[5] == 'x' ? 0 : v[5] == 'y' ? 1 : 2;
        const double before = dist();
        pos[axis] += v[6] == '+' ? 10 : -10;
        hits += dist() < before;
      } else if (v.rfind("axis ", 0) == 0) {
        hits += v.back() == 'y';
      }
    }
    EXPECT_NEAR(j["performance"].get<double>(), 100.0 * hits / 20.0, 1e-9);
  }
}

TEST_F(WholeStudy, EventsAreAtTheProtocolsTimesWithExactCounts) {
  struct Expect {
    const char* protocol;
    double cross, beep, isi_min, isi_max;
    std::map<std::string, int> counts;
  };
  const std::vector<Expect> expects = {
      {"training", 2, 0, 2, 4, {{"LHIM", 10}, {"RHIM", 10}, {"REST", 10}}},
      {"goal-cued", 2, 1, 27, 1e9, {{"LHIM", 5}, {"RHIM", 5}, {"REST", 5}}},
      {"goal-uncued", 2, 1, 27, 1e9, {{"IMAGINE", 15}}},
      {"process-cued", 2, 0, 2, 4, {{"LHIM", 5}, {"RHIM", 5}, {"REST", 5}}},
      {"process-uncued", 2, 0, 2, 4, {{"IMAGINE", 20}}}};
  for (const auto& x : expects) {
    const json& j = std::string(x.protocol) == "training" ? training_[0] : runs_.at(x.protocol);
    const auto ev = readTsv(j["files"]["events"].get<std::string>());
    const auto cross = ofType(ev, "cross"), stim = ofType(ev, "stimulus"), beep = ofType(ev, "beep");
    ASSERT_EQ(cross.size(), stim.size()) << x.protocol;
    EXPECT_EQ(d(ofType(ev, "baseline").at(0), "duration"), 15.0);
    EXPECT_EQ(d(cross[0], "onset"), 15.0) << x.protocol;
    std::map<std::string, int> counts;
    for (std::size_t i = 0; i < stim.size(); ++i) {
      ++counts[stim[i].at("value")];
      EXPECT_NEAR(d(stim[i], "onset") - d(cross[i], "onset"), x.cross + x.beep, 1e-6) << x.protocol << " " << i;
      EXPECT_EQ(d(stim[i], "duration"), 4.0);
      EXPECT_EQ(std::stoll(stim[i].at("sample")), std::llround(d(stim[i], "onset") * 1000));
      if (x.beep > 0) EXPECT_NEAR(d(beep.at(i), "onset"), d(cross[i], "onset") + x.cross, 1e-6);
      if (i + 1 < stim.size()) {
        const double rest = d(cross[i + 1], "onset") - d(stim[i], "onset") - 4.0;
        EXPECT_GE(rest, x.isi_min - 1e-6) << x.protocol << " " << i;
        EXPECT_LE(rest, x.isi_max + 1e-6) << x.protocol << " " << i;
      }
    }
    EXPECT_EQ(counts, x.counts) << x.protocol;
  }
}

TEST_F(WholeStudy, RecordingsOpenInLibbiosigWithMatchingSamplesAndAnnotations) {
  for (const auto& [name, j] : runs_) {
    const fs::path eeg = j["files"]["eeg"].get<std::string>();
    auto rec = sabci::eeg::loadRecording(eeg);
    ASSERT_TRUE(rec.ok()) << rec.error().message;
    EXPECT_EQ(rec->info.channelCount(), 19u);
    EXPECT_EQ(rec->info.sampling_rate_hz, 1000.0);
    // sample count = duration (whole seconds, the sidecar's RecordingDuration and the run's virtual time)
    std::ifstream sc(fs::path(eeg).replace_filename(eeg.filename().string().replace(
        eeg.filename().string().find("_eeg.bdf"), 8, "_eeg.json")));
    const json sidecar = json::parse(sc);
    EXPECT_EQ(rec->samples, std::llround(sidecar["RecordingDuration"].get<double>() * 1000)) << name;
    EXPECT_EQ(sidecar["RecordingDuration"].get<double>(), std::ceil(j["virtual_s"].get<double>() - 1e-9)) << name;
    // EDFlib, which refuses files that break the EDF+/BDF+ specification, reads it whole, with
    // every event of _events.tsv as an annotation
    edf_hdr_struct hdr{};
    ASSERT_EQ(edfopen_file_readonly(eeg.c_str(), &hdr, EDFLIB_READ_ALL_ANNOTATIONS), 0) << name << ": " << hdr.filetype;
    EXPECT_EQ(hdr.filetype, EDFLIB_FILETYPE_BDFPLUS);
    EXPECT_EQ(hdr.datarecords_in_file, rec->samples / 1000);
    EXPECT_EQ(static_cast<std::size_t>(hdr.annotations_in_file), readTsv(j["files"]["events"].get<std::string>()).size());
    edfclose_file(hdr.handle);
    // every stimulus of _events.tsv is a BDF+ annotation at the same time within one sample
    const auto stim = ofType(readTsv(j["files"]["events"].get<std::string>()), "stimulus");
    std::vector<sabci::eeg::EegEvent> annotated;
    for (const auto& e : rec->events)
      if (e.label == "LHIM" || e.label == "RHIM" || e.label == "REST" || e.label == "IMAGINE") annotated.push_back(e);
    ASSERT_EQ(annotated.size(), stim.size()) << name;
    for (std::size_t i = 0; i < stim.size(); ++i) {
      EXPECT_EQ(annotated[i].label, stim[i].at("value"));
      EXPECT_LE(std::abs(annotated[i].onset_s - d(stim[i], "onset")), 1e-3) << name << " " << i;
    }
  }
}

TEST_F(WholeStudy, GoalSelectionLogsVisionRobotAndSnapshots) {
  const json& j = runs_.at("goal-cued");
  const auto vision = readTsv(j["files"]["vision"].get<std::string>());
  const auto decisions = readTsv(j["files"]["decisions"].get<std::string>());
  int acting = 0;
  for (const auto& r : decisions) acting += r.at("decision") == "LHIM" || r.at("decision") == "RHIM";
  EXPECT_EQ(static_cast<int>(vision.size()), acting);  // the camera is read at each pick-and-place decision
  // sabci's own logs, snapshots and copies live in sourcedata/, beside the run's XDF
  const fs::path source = fs::path(j["files"]["vision"].get<std::string>()).parent_path();
  EXPECT_EQ(source, fs::path(kRoot) / "sourcedata" / "sub-01" / "ses-1");
  for (const auto& v : vision) {
    EXPECT_EQ(v.at("ok"), "true");
    EXPECT_LT(d(v, "reprojection_error_px"), 2.0);
    EXPECT_TRUE(fs::exists(source / v.at("snapshot"))) << v.at("snapshot");
  }
  const auto robot = readTsv(j["files"]["robot"].get<std::string>());
  int moves = 0, grips = 0;
  for (const auto& r : robot) {
    moves += r.at("what") == "move";
    grips += r.at("what") == "gripper close";
  }
  EXPECT_EQ(grips, acting);
  EXPECT_GT(moves, 10 * acting);  // straight segments sampled every 10 mm
  for (const char* copy : {"_protocol.yaml", "_rig.yaml", "_model.json", "_log.txt"})
    EXPECT_TRUE(fs::exists(source / ("sub-01_ses-1_task-goalcued_run-1" + std::string(copy)))) << copy;
  EXPECT_TRUE(fs::exists(kRoot + "/dataset_description.json"));
  EXPECT_EQ(readTsv(kRoot + "/participants.tsv").size(), 1u);
}

// Issue 20: the study's dataset, every protocol in it, passes the BIDS validator (npm
// bids-validator 1.15, installed by scripts/setup-deps) with no error.
TEST_F(WholeStudy, TheDatasetPassesTheBidsValidatorWithNoError) {
  const std::string validator = SABCI_BIDS_VALIDATOR;
  ASSERT_TRUE(fs::exists(validator)) << "no bids-validator at '" << validator << "': scripts/setup-deps installs it";
  const CliRun r = runShell("cd /tmp && " + validator + " " + kRoot + " --json");
  json j;
  ASSERT_NO_THROW(j = json::parse(r.out)) << r.out.substr(0, 2000) << r.err;
  std::string errors;
  for (const auto& e : j["issues"]["errors"]) {
    errors += e["key"].get<std::string>() + ":";
    for (const auto& f : e["files"]) errors += " " + f["file"].value("relativePath", "?");
    errors += "\n";
  }
  EXPECT_EQ(j["issues"]["errors"].size(), 0u) << errors;
  std::set<std::string> warnings;
  for (const auto& w : j["issues"]["warnings"]) warnings.insert(w["key"].get<std::string>());
  // the one warning left is the lab's to fix: dataset_description.json's Authors
  EXPECT_EQ(warnings, std::set<std::string>{"TOO_FEW_AUTHORS"});
  EXPECT_EQ(j["summary"]["tasks"].size(), 5u);
  EXPECT_EQ(r.status, 0);
}

// Issue 20: each run's XDF, read by libxdf, holds every stream with the BIDS files' counts.
TEST_F(WholeStudy, EveryRunsXdfHoldsItsBidsFilesStreamByStream) {
  std::vector<json> all = training_;
  for (const auto& [name, j] : runs_) all.push_back(j);
  for (const json& j : all) {
    const std::string xdf = j["files"]["xdf"].get<std::string>();
    SCOPED_TRACE(xdf);
    Xdf x;
    ASSERT_EQ(x.load_xdf(xdf), 0);
    ASSERT_EQ(x.streams.size(), 5u);
    auto rec = sabci::eeg::loadRecording(j["files"]["eeg"].get<std::string>());
    ASSERT_TRUE(rec.ok()) << rec.error().message;
    std::map<std::string, std::size_t> markers;
    for (const auto& [event, s] : x.eventMap) ++markers[x.streams[static_cast<std::size_t>(s)].info.name];
    EXPECT_EQ(x.streams[0].info.name, "sabci-eeg");
    EXPECT_EQ(static_cast<std::int64_t>(x.streams[0].time_stamps.size()), rec->samples);
    EXPECT_EQ(markers["sabci-markers"], readTsv(j["files"]["events"].get<std::string>()).size());
    EXPECT_EQ(markers["sabci-decisions"], readTsv(j["files"]["decisions"].get<std::string>()).size());
    EXPECT_EQ(markers["sabci-robot"], readTsv(j["files"]["robot"].get<std::string>()).size());
    EXPECT_EQ(markers["sabci-vision"], readTsv(j["files"]["vision"].get<std::string>()).size());
  }
}

TEST(Run, BadProtocolsAreRefusedWithFileLineFieldAndNothingStarts) {
  const std::string dir = "/tmp/sabci_badproto_" + std::to_string(::getpid());
  fs::create_directories(dir);
  std::ifstream in(kProtocols + "training.yaml");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"classify: false", "classify: false\ncolour: red", ":16: colour: unknown field"},
      {"stimulus_s: 4 ", "stimulus_s: -4 ", ":13: stimulus_s: must not be negative"},
      {"total: 30", "total: 31", ":8: stimuli.total: is 31 but the classes add up to 30"}};
  for (const auto& c : cases) {
    std::string text = good;
    ASSERT_NE(text.find(c.from), std::string::npos) << c.from;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const std::string file = dir + "/bad.yaml";
    std::ofstream(file) << text;
    const std::string out = dir + "/out";
    const CliRun r = runCli("run --protocol " + file + " --participant 01 --session 1 --out " + out);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("bad.yaml" + c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing may start on a bad protocol";
  }
  const CliRun r = runCli("run --protocol " + kProtocols + "goal-cued.yaml --participant 01 --out " + dir + "/out");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  const CliRun bad_id = runCli("run --protocol training --participant s-1 --out " + dir + "/out");
  EXPECT_EQ(bad_id.status, 2);
  fs::remove_all(dir);
}

TEST(Run, KillNineInARealTimeRunThenRecoverKeepsAllButTheLastSecond) {
  // A short real-time protocol: 3 s baseline, then 1 s stimuli.
  const std::string dir = "/tmp/sabci_kill_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/short.yaml") << "name: short\nbci: any\nbaseline_s: 3\nstimuli:\n  total: 20\n"
                                        "  classes: {LHIM: 10, RHIM: 10}\npre_stimulus: {cross_s: 0.5}\n"
                                        "stimulus_s: 1\ninter_stimulus_s: [0.5, 0.5]\nclassify: false\n";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = dir + "/out";
    execl(SABCI_CLI, SABCI_CLI, "run", "--protocol", (dir + "/short.yaml").c_str(), "--participant", "01", "--speed",
          "1", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path events = dir + "/out/sub-01/ses-1/eeg/sub-01_ses-1_task-short_run-1_events.tsv";
  for (int i = 0; i < 500 && !fs::exists(events); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(events));
  const auto started = std::chrono::steady_clock::now();  // the recording began before this
  std::this_thread::sleep_for(std::chrono::milliseconds(6500));
  const double alive_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));

  const std::string ses = dir + "/out/sub-01/ses-1";
  const CliRun r = runCli("recover " + ses + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_TRUE(j["runs"][0]["repaired"].get<bool>());
  auto rec = sabci::eeg::loadRecording(j["runs"][0]["eeg"].get<std::string>());
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  // at most the last second is lost
  EXPECT_GE(rec->durationS(), alive_s - 1.0) << "alive " << alive_s << " s";
  // the XDF the kill left had no footers: recover wrote one per stream, and libxdf reads the file
  const std::string xdf = j["runs"][0]["xdf"].get<std::string>();
  EXPECT_EQ(xdf, dir + "/out/sourcedata/sub-01/ses-1/sub-01_ses-1_task-short_run-1.xdf");
  EXPECT_EQ(j["runs"][0]["xdf_footers_added"].get<int>(), 5);
  auto x = sabci::eeg::readXdf(xdf);
  ASSERT_TRUE(x.ok()) << x.error().message;
  EXPECT_FALSE(x->cut);
  for (const auto& s : x->streams) EXPECT_FALSE(s.footer_xml.empty()) << s.info.name;
  EXPECT_GE(static_cast<double>(x->streams[0].samples()) / x->streams[0].info.nominal_srate, alive_s - 1.0);
  Xdf other;
  ASSERT_EQ(other.load_xdf(xdf), 0);
  EXPECT_EQ(other.streams[0].time_stamps.size(), static_cast<std::size_t>(x->streams[0].samples()));
  // every event the run wrote is a complete row, at or before the kill
  const auto rows = readTsv(events);
  ASSERT_FALSE(rows.empty());
  int stimuli = 0;
  for (const auto& e : rows) {
    EXPECT_EQ(e.size(), 6u);
    EXPECT_LE(d(e, "onset"), alive_s + 0.5);
    stimuli += e.at("trial_type") == "stimulus";
  }
  // 3 s baseline + 2 s per trial: about (alive - 3) / 2 stimuli happened
  EXPECT_GE(stimuli, static_cast<int>((alive_s - 3.0) / 2.0) - 1);
  // the BDF+ holds the stimuli of every whole second on disk
  int annotated = 0;
  for (const auto& e : rec->events) annotated += e.label == "LHIM" || e.label == "RHIM";
  EXPECT_GE(annotated, stimuli - 1);
  const CliRun again = runCli("recover " + ses + " --json");
  EXPECT_FALSE(json::parse(again.out)["runs"][0]["repaired"].get<bool>());
  fs::remove_all(dir);
}
