#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_test_util.hpp"
#include "sabci/analysis/performance.hpp"
#include "sabci/eeg/montage.hpp"

using nlohmann::json;

namespace {
const std::string kShared = SABCI_SHARED_EEG;
const std::string kGraz = kShared + "/graz/erds_sample.gdf";
}

TEST(CliDecode, TrainJsonHasTheContractKeysAndWritesAModel) {
  const std::string model = "/tmp/sabci_cli_model_" + std::to_string(::getpid()) + ".json";
  const CliRun r = runCli("train " + kGraz + " --pipeline csp --events 769=LHIM,770=RHIM --window 0.5,3.5 --cv 5 --repeats 2 --seed 0 --json --out " + model);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["pipeline"], "csp");
  EXPECT_EQ(j["n_trials"], 40);
  EXPECT_EQ(j["classes"], json::array({"LHIM", "RHIM"}));
  EXPECT_GT(j["cv_accuracy"].get<double>(), 0.85);  // the Graz sample is an easy one (reference CSP+LDA ~0.95)
  EXPECT_EQ(j["cv_folds"], 5);
  EXPECT_EQ(j["cv_repeats"], 2);
  ASSERT_TRUE(j["cv_auc"].is_number()) << "two classes: ROC-AUC";
  EXPECT_GE(j["cv_auc"].get<double>(), j["cv_accuracy"].get<double>() - 0.05);
  EXPECT_LE(j["cv_auc"].get<double>(), 1.0);
  EXPECT_TRUE(j.contains("features"));
  EXPECT_EQ(j["model"], model);
  std::ifstream in(model);
  const json m = json::parse(in);
  EXPECT_EQ(m["pipeline"], "csp");
  EXPECT_EQ(m["pairs"].size(), 1u);
  EXPECT_TRUE(m["provenance"]["inputs"].is_array());
  std::remove(model.c_str());
}

TEST(CliDecode, ThreeClassesHaveNoAuc) {
  const CliRun r = runCli("train " + kShared + "/eegmmidb/S001R04.edf --pipeline csp --events T0=REST,T1=LHIM,T2=RHIM --cv 3 --repeats 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(json::parse(r.out)["cv_auc"].is_null());
}

// issue 18, item 4: MOABB's within-session evaluation, JSON as in CLI.md, a table, a plot
TEST(CliDecode, EvaluateComparesPipelinesWithinSession) {
  const std::string png = "/tmp/sabci_cli_eval_" + std::to_string(::getpid()) + ".png";
  const CliRun r = runCli("evaluate " + kGraz + " --events 769=LHIM,770=RHIM --pipelines paper,ts-lr,mdm --json --png " + png);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* p : {"paper", "ts-lr", "mdm"}) {
    SCOPED_TRACE(p);
    const json& e = j["pipelines"][p];
    for (const char* k : {"accuracy", "roc_auc"}) {
      ASSERT_TRUE(e[k].is_object()) << k;
      EXPECT_EQ(e[k]["folds"], 5);
      EXPECT_GT(e[k]["mean"].get<double>(), 0.75);  // an easy sample
      EXPECT_LE(e[k]["mean"].get<double>(), 1.0);
      EXPECT_GE(e[k]["sd"].get<double>(), 0.0);
    }
    ASSERT_EQ(e["sessions"].size(), 1u);
    EXPECT_EQ(e["sessions"][0]["n_trials"], 40);
  }
  EXPECT_EQ(j["evaluation"]["kind"], "within-session");
  const cv::Mat img = cv::imread(png);
  EXPECT_GT(img.cols, 300);
  std::remove(png.c_str());
  const CliRun table = runCli("evaluate " + kGraz + "+" + kGraz + " --events 769=LHIM,770=RHIM --pipelines csp --cv 4");
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("csp"), std::string::npos);
  EXPECT_NE(table.out.find("4-fold"), std::string::npos);
  EXPECT_EQ(runCli("evaluate " + kGraz + " --events 769=LHIM,770=RHIM --pipelines deep").status, 2);
  EXPECT_EQ(runCli("evaluate " + kGraz + " --pipelines csp").status, 2) << "no --events";
}

TEST(CliDecode, PaperFeaturesAndR2Csv) {
  const CliRun r = runCli("train " + kGraz + " --pipeline paper --events 769=LHIM,770=RHIM --cv 5 --repeats 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["features"].size(), 4u);
  EXPECT_EQ(j["features"][0]["band_hz"].size(), 2u);
  const std::string csv = "/tmp/sabci_cli_r2_" + std::to_string(::getpid()) + ".csv";
  ASSERT_EQ(runCli("r2 " + kGraz + " --classes LHIM,RHIM --events 769=LHIM,770=RHIM --out " + csv).status, 0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("channel,1,2,3", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 4);
  std::remove(csv.c_str());
  EXPECT_EQ(runCli("train " + kGraz + " --pipeline nonsense").status, 2);
  EXPECT_EQ(runCli("train " + kGraz + " --events 1=A").status, 2);  // no trials of two classes
}

// Issue 18 (item 3): `decode` replays a recorded run through the online decoder, the code the
// run itself ran: its decisions and every pair's votes come out again, from the XDF (the very
// samples the decoder saw) and from the BDF+ (those samples to 1/32 µV).
TEST(CliDecode, ARecordedRunsDecisionsComeOutAgainFromItsRecording) {
  const std::string dir = "/tmp/sabci_cli_replay_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const std::string model = std::string(SABCI_SOURCE_DIR) + "/resources/models/sim-default.json";
  const CliRun run = runCli("run --protocol goal-uncued --participant 01 --model " + model + " --out " + dir + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json files = json::parse(run.out)["files"];
  auto rows = sabci::analysis::readTsv(files["decisions"].get<std::string>());
  ASSERT_GE(rows.size(), 10u);
  for (const char* source : {"xdf", "eeg"}) {
    SCOPED_TRACE(source);
    const CliRun d = runCli("decode " + files[source].get<std::string>() + " --model " + model + " --json");
    ASSERT_EQ(d.status, 0) << d.err;
    const json epochs = json::parse(d.out)["epochs"];
    ASSERT_EQ(epochs.size(), rows.size());
    // The XDF holds the float samples the decoder saw: every vote comes out again. The BDF+ holds
    // them to 1/32 µV: a sub-epoch whose decision value lies within that rounding of 0 may vote
    // the other way (at most one vote of a pair, in at most two pair-epochs of the run).
    const bool exact = std::string(source) == "xdf";
    int off_by_one = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(epochs[i]["cue"], rows[i]["cue"]) << i;
      EXPECT_EQ(epochs[i]["decision"], rows[i]["decision"]) << i;
      EXPECT_NEAR(epochs[i]["onset"].get<double>(), std::stod(rows[i]["onset"]), 1e-3) << "the stimulus onset";
      for (const auto& p : epochs[i]["pairs"]) {
        const std::string a = p["classes"][0], b = p["classes"][1], pair = a + "_vs_" + b;
        EXPECT_EQ(p["winner"], rows[i][pair + "_winner"]) << i << " " << pair;
        const int votes_a = p["votes"][a].get<int>(), votes_b = p["votes"][b].get<int>();
        const int diff = std::abs(votes_b - std::stoi(rows[i][pair + "_votes_" + b]));
        EXPECT_EQ(votes_a + votes_b, std::stoi(rows[i][pair + "_votes_" + a]) + std::stoi(rows[i][pair + "_votes_" + b]));
        if (exact) {
          EXPECT_EQ(diff, 0) << i << " " << pair;
        } else {
          EXPECT_LE(diff, 1) << i << " " << pair;
          off_by_one += diff;
        }
      }
    }
    EXPECT_LE(off_by_one, 2);
  }
  EXPECT_EQ(runCli("decode " + files["eeg"].get<std::string>()).status, 2) << "no --model";
  std::filesystem::remove_all(dir);
}

// A zero-phase model reads 0.5 s after its window: a session refuses it when that outlasts the
// stimulus (the decision would come after the stimulus ends), and says why; the same window
// filtered causally reads nothing after it and passes that check.
TEST(CliDecode, ARunRefusesAModelWhoseMarginAfterOutlastsTheStimulus) {
  const std::string dir = "/tmp/sabci_cli_margin_after_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  json m = json::parse(slurp(std::string(SABCI_SOURCE_DIR) + "/tests/fuzz/corpus/model_json/graz-ts-lr-zero-phase.json"));
  ASSERT_EQ(m["margin_after_s"], 0.5);
  m["window_s"] = {0.5, 3.8};
  std::ofstream(dir + "/zero-phase.json") << m.dump();
  const CliRun r = runCli("run --protocol goal-cued --participant 01 --session 1 --speed max --model " + dir +
                          "/zero-phase.json --out " + dir + "/out");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("window 0.5-3.8 s and 0.5 s after it does not lie within protocol goal-cued's trial"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/sub-01")) << "nothing recorded";
  m["margin_after_s"] = 0.0;
  m["pairs"][0]["filter"] = "causal";
  std::ofstream(dir + "/causal.json") << m.dump();
  const CliRun c = runCli("run --protocol goal-cued --participant 01 --session 1 --speed max --model " + dir +
                          "/causal.json --out " + dir + "/out");
  EXPECT_EQ(c.err.find("does not lie within"), std::string::npos) << c.err;  // refused later: Graz's channels
  EXPECT_NE(c.status, 0);
  std::filesystem::remove_all(dir);
}

// On a terminal (script(1) gives one) train shows its folds as it goes; --quiet, --json and no
// terminal keep stderr to the result.
TEST(CliDecode, TrainShowsItsFoldsOnATerminal) {
  const std::string train = std::string(SABCI_CLI) + " train " + kGraz +
                            " --pipeline csp --events 769=LHIM,770=RHIM --cv 3 --repeats 2";
  const CliRun r = runShell("script -qec '" + train + "' /dev/null", "");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("train: csp: fold "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(6 of 6 folds in all)"), std::string::npos) << r.out;  // 3 folds x 2 repeats
  const CliRun quiet = runShell("script -qec '" + train + " --quiet' /dev/null", "");
  ASSERT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find("folds in all"), std::string::npos) << quiet.out;
  const CliRun plain = runCli("train " + kGraz + " --pipeline csp --events 769=LHIM,770=RHIM --cv 3 --repeats 2");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.err.find("folds in all"), std::string::npos) << plain.err;
}

// --paper-setup (issue 30): the paper's decoder as one configuration, its acquisition chain
// (l.254) on the continuous signal and its sub-epochs as its OpenViBE design runs them online
// (l.261: a 2 s window every 0.0625 s over the 4 s stimulus): the model says so, a run with it
// votes 64 sub-epochs a pair, and the run's XDF replays to the same decisions and votes (online =
// offline, the chain run on the replayed stream from its first sample as the run ran it).
TEST(CliDecode, ThePaperSetupVotes64SubEpochsOnlineAsOffline) {
  const std::string dir = "/tmp/sabci_cli_setup_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(runCli("run --protocol training --participant 01 --out " + dir + " --seed " + std::to_string(k + 1)).status, 0);
  const std::string model = dir + "/setup.json";
  const CliRun t = runCli("train " + dir + "/sub-01/ses-1 --paper-setup --cv 2 --repeats 1 --out " + model + " --json");
  ASSERT_EQ(t.status, 0) << t.err;
  const json m = json::parse(slurp(model));
  EXPECT_EQ(m["window_s"], json({0.0, 4.0}));
  const std::string text = m.dump();
  EXPECT_NE(text.find("\"anchor\":\"ending\""), std::string::npos) << "the sub-epochs end every 0.0625 s";
  ASSERT_TRUE(m.contains("acquisition")) << "the paper's 1-100 Hz + 60 Hz notch chain, online too";
  EXPECT_EQ(m["acquisition"]["notch_hz"], 60.0);
  EXPECT_EQ(runCli("train " + dir + "/sub-01/ses-1 --pipeline csp --paper-setup").status, 2);  // paper's only
  // Table III read as one set per session: the three pairs share it; --feature-set per-pair undoes it
  ASSERT_EQ(m["pairs"].size(), 3u);
  for (const auto& p : m["pairs"]) EXPECT_EQ(p["features"], m["pairs"][0]["features"]);
  EXPECT_EQ(m["provenance"]["procedure"], "paper (Table III procedure, one feature set per session)");
  const CliRun own = runCli("train " + dir + "/sub-01/ses-1 --paper-setup --feature-set per-pair --cv 2 --repeats 1 --json");
  ASSERT_EQ(own.status, 0) << own.err;
  EXPECT_EQ(json::parse(own.out)["model"]["provenance"]["procedure"], "paper (Table III procedure)");
  const CliRun bad = runCli("train " + dir + "/sub-01/ses-1 --paper-setup --feature-set per-trial");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--feature-set: expected per-pair or per-session"), std::string::npos) << bad.err;
  EXPECT_EQ(runCli("train " + dir + "/sub-01/ses-1 --pipeline paper --feature-set per-session").status, 2);  // Table III's only
  const CliRun run = runCli("run --protocol goal-uncued --participant 01 --model " + model + " --out " + dir + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json files = json::parse(run.out)["files"];
  const CliRun d = runCli("decode " + files["xdf"].get<std::string>() + " --model " + model + " --json");
  ASSERT_EQ(d.status, 0) << d.err;
  const json epochs = json::parse(d.out)["epochs"];
  ASSERT_EQ(epochs.size(), 15u);
  auto rows = sabci::analysis::readTsv(files["decisions"].get<std::string>());
  ASSERT_EQ(rows.size(), epochs.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto& r = rows[i];
    EXPECT_EQ(epochs[i]["decision"], r["decision"]) << i;
    for (const auto& p : epochs[i]["pairs"]) {
      const std::string a = p["classes"][0], b = p["classes"][1];
      EXPECT_EQ(p["votes"][a].get<int>() + p["votes"][b].get<int>(), 64) << i << " " << a << " vs " << b;
      EXPECT_EQ(std::to_string(p["votes"][b].get<int>()), r[a + "_vs_" + b + "_votes_" + b]) << i;
    }
  }
  std::filesystem::remove_all(dir);
}

// Issue 31, the artefact gate: a simulated participant with no motor imagery whose eyes follow the
// cue (resources/participants/eyes-only.yaml), on the rig with HEOG/VEOG. Without the gate the
// paper's pipeline "decodes" imagery vs rest from bands of the HEOG channel; with it (the default)
// the EOG is never a feature, it is regressed out of the EEG, and imagery vs rest is at chance;
// online, cued runs are not above chance (the binomial 95 % interval's top; NONE, an answer the
// 2-of-3 vote gives on noise, counts as wrong, so chance is below 1/3) and every decision row says
// whether the gate rejected it.
TEST(CliDecode, EyesThatFollowTheCueDecodeWithoutTheGateAndNotWithIt) {
  const std::string dir = "/tmp/sabci_cli_eyes_" + std::to_string(::getpid());
  const std::string rig = " --rig " + std::string(SABCI_SOURCE_DIR) + "/resources/rigs/sim-eog.yaml --sim-profile eyes-only";
  std::filesystem::remove_all(dir);
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(runCli("run --protocol training --participant 01 --out " + dir + rig + " --seed " + std::to_string(k + 1)).status, 0);
  const std::string ses = dir + "/sub-01/ses-1";
  // the recording says which channels are EOG, and the BIDS validator accepts it
  const auto channels = sabci::analysis::readTsv(ses + "/eeg/sub-01_ses-1_task-training_run-1_channels.tsv");
  ASSERT_EQ(channels.size(), 21u);
  EXPECT_EQ(channels[19].at("name"), "HEOG");
  EXPECT_EQ(channels[19].at("type"), "EOG");
  EXPECT_EQ(channels[4].at("type"), "EEG");
  const json sidecar = json::parse(slurp(ses + "/eeg/sub-01_ses-1_task-training_run-1_eeg.json"));
  EXPECT_EQ(sidecar["EEGChannelCount"], 19);
  EXPECT_EQ(sidecar["EOGChannelCount"], 2);
  // the montage's go/no-go over the first run's rest: the HEOG's gaze steps are the eyes', not a fault
  const CliRun quality = runCli("eeg quality " + ses + "/eeg/sub-01_ses-1_task-training_run-1_eeg.bdf --json");
  ASSERT_EQ(quality.status, 0) << quality.err;
  const json qj = json::parse(quality.out);
  EXPECT_EQ(qj["go"], true) << qj["summary"];
  ASSERT_EQ(qj["channels"].size(), 21u);
  EXPECT_EQ(qj["channels"][19]["type"], "EOG");
  EXPECT_EQ(qj["channels"][19]["quality"], "good");
  // and live, before a session: the rig's EEG read for 2 s (study::MontageCheck)
  const CliRun live = runCli("eeg check" + rig + " --seconds 2 --json");
  ASSERT_EQ(live.status, 0) << live.err;
  const json lj = json::parse(live.out);
  EXPECT_EQ(lj["go"], true) << lj["summary"];
  EXPECT_EQ(lj["channels"].size(), 21u);
  EXPECT_NEAR(lj["seconds"].get<double>(), 2.0, 0.05);
  const CliRun valid = runShell("cd /tmp && " + std::string(SABCI_BIDS_VALIDATOR) + " " + dir + " --json");
  json report;
  ASSERT_NO_THROW(report = json::parse(valid.out)) << valid.out.substr(0, 2000) << valid.err;
  EXPECT_EQ(report["issues"]["errors"].size(), 0u) << report["issues"]["errors"].dump().substr(0, 2000);
  const std::string two = " --events LHIM=MI,RHIM=MI,REST=REST --pipeline paper --cv 5 --repeats 2 --json";
  const CliRun off = runCli("train " + ses + two + " --no-artefact-gate");
  ASSERT_EQ(off.status, 0) << off.err;
  const json o = json::parse(off.out);
  EXPECT_GT(o["cv_auc"].get<double>(), 0.8) << "the eyes decode";
  EXPECT_EQ(o["artefact_gate"]["on"], false);
  bool heog = false;
  for (const auto& f : o["features"]) heog = heog || f["channel"] == "HEOG";
  EXPECT_TRUE(heog) << o["features"].dump();
  const CliRun on = runCli("train " + ses + two);
  ASSERT_EQ(on.status, 0) << on.err;
  const json g = json::parse(on.out);
  EXPECT_LT(g["cv_auc"].get<double>(), 0.65) << "with the gate, imagery vs rest is not decoded";
  EXPECT_EQ(g["artefact_gate"]["on"], true);
  EXPECT_EQ(g["artefact_gate"]["eog_regression"], json({"HEOG", "VEOG"}));
  EXPECT_EQ(g["artefact_gate"]["trials_loaded"].get<std::size_t>(),
            g["n_trials"].get<std::size_t>() + g["artefact_gate"]["trials_rejected"].get<std::size_t>());
  for (const auto& f : g["features"]) EXPECT_EQ(sabci::eeg::montage::kindOf(f["channel"]), sabci::eeg::montage::ChannelKind::kEeg);
  // online: the gated model in two cued runs (30 trials at 1/3: 5..15 correct is the binomial 95 % interval)
  const std::string model = dir + "/gated.json";
  ASSERT_EQ(runCli("train " + ses + " --pipeline csp --cv 2 --repeats 1 --out " + model).status, 0);
  int correct = 0, rows = 0;
  for (int k = 0; k < 2; ++k) {
    const CliRun run = runCli("run --protocol goal-cued --participant 01 --model " + model + " --out " + dir + rig +
                              " --seed " + std::to_string(20 + k) + " --json");
    ASSERT_EQ(run.status, 0) << run.err;
    for (auto& r : sabci::analysis::readTsv(json::parse(run.out)["files"]["decisions"].get<std::string>())) {
      ++rows;
      correct += r["decision"] == r["cue"];
      ASSERT_TRUE(r.count("rejected") && r.count("adapted"));
      if (r["rejected"] != "n/a") EXPECT_EQ(r["decision"], "NONE") << "a rejected epoch moves nothing";
    }
  }
  EXPECT_EQ(rows, 30);
  EXPECT_LE(correct, 15) << "not above chance: the binomial 95 % interval for 30 trials at 1/3 is 5..15";
  std::printf("eyes-only, gate on: imagery vs rest CV AUC %.3f (off: %.3f); online cued %d of %d\n",
              g["cv_auc"].get<double>(), o["cv_auc"].get<double>(), correct, rows);
  std::filesystem::remove_all(dir);
}

// Issue 31, items 1 and 5: train --transfer, evaluate --protocol cross-session|transfer with
// calibration runs, decode with a transfer model, on a small simulated study whose second session
// is recorded through a shifted cap (paper-s4-shifted).
TEST(CliDecode, ASessionShiftIsTransferredByReCentering) {
  const std::string dir = "/tmp/sabci_cli_transfer_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  for (int ses = 1; ses <= 2; ++ses)
    for (int run = 1; run <= 2; ++run) {
      const CliRun r = runCli("run --protocol training --participant T1 --session " + std::to_string(ses) +
                              " --sim-profile paper-s4-shifted --seed 5 --out " + dir);
      ASSERT_EQ(r.status, 0) << r.err;
    }
  auto runFile = [&](int ses, int run) {
    return dir + "/sub-T1/ses-" + std::to_string(ses) + "/eeg/sub-T1_ses-" + std::to_string(ses) +
           "_task-training_run-" + std::to_string(run) + "_eeg.bdf";
  };
  const std::string ses1 = runFile(1, 1) + "+" + runFile(1, 2), ses2 = runFile(2, 1) + "+" + runFile(2, 2);
  // a transfer model says so; the paper pipeline refuses (its electrode band powers do not transfer)
  const std::string model = dir + "/transfer.json";
  const CliRun t = runCli("train " + dir + "/sub-T1/ses-1 --pipeline mdm --transfer --repeats 1 --json --out " + model);
  ASSERT_EQ(t.status, 0) << t.err;
  std::ifstream in(model);
  const json m = json::parse(in);
  EXPECT_TRUE(m["transfer"]["recentre"].get<bool>());
  EXPECT_EQ(m["transfer"]["band_hz"], json::array({8.0, 30.0}));
  EXPECT_EQ(m["provenance"]["transfer"]["sessions_with_trials"], 1);
  const CliRun paper = runCli("train " + dir + "/sub-T1/ses-1 --pipeline paper --transfer");
  EXPECT_EQ(paper.status, 2);
  EXPECT_NE(paper.err.find("does not transfer"), std::string::npos) << paper.err;
  // decode: the new session's run decided from its stream, re-centred as it goes
  const CliRun d = runCli("decode " + runFile(2, 1) + " --model " + model + " --json");
  ASSERT_EQ(d.status, 0) << d.err;
  const json dj = json::parse(d.out);
  ASSERT_EQ(dj["epochs"].size(), 30u);
  int right = 0;
  for (const auto& e : dj["epochs"]) right += e["decision"] == e["cue"];
  EXPECT_GE(right, 14) << "well above chance (10 of 30)";
  // evaluate across sessions: the JSON of within-session per k, with the fresh figure beside
  const std::string png = dir + "/transfer.png";
  const CliRun ev = runCli("evaluate " + ses1 + " " + ses2 +
                           " --pipelines mdm --protocol transfer --train-on earlier --calibration-runs 0,1 --json --png " + png);
  ASSERT_EQ(ev.status, 0) << ev.err;
  const json j = json::parse(ev.out);
  EXPECT_EQ(j["evaluation"]["kind"], "transfer");
  EXPECT_EQ(j["evaluation"]["calibration_runs"], json::array({0, 1}));
  EXPECT_TRUE(j["evaluation"]["transfer"]["recentre"].get<bool>());
  const json& p = j["pipelines"]["mdm"];
  EXPECT_EQ(p["accuracy"]["folds"], 1) << "one tested session: the second (train on earlier)";
  EXPECT_EQ(p["sessions"][0]["session"], ses2);
  EXPECT_EQ(p["sessions"][0]["n_trials"], 60);
  ASSERT_EQ(p["calibration_runs"].size(), 2u);
  EXPECT_TRUE(p["calibration_runs"][0]["fresh"].is_null()) << "no runs of its own: no fresh model";
  EXPECT_TRUE(p["calibration_runs"][1]["fresh"]["accuracy"]["mean"].is_number());
  EXPECT_GT(p["accuracy"]["mean"].get<double>(), 0.45);
  EXPECT_FALSE(cv::imread(png).empty());
  const CliRun cross = runCli("evaluate " + ses1 + " " + ses2 + " --pipelines mdm --protocol cross-session --json");
  ASSERT_EQ(cross.status, 0) << cross.err;
  EXPECT_EQ(json::parse(cross.out)["pipelines"]["mdm"]["accuracy"]["folds"], 2) << "each session tested (MOABB's)";
  // refused, naming why
  const CliRun most = runCli("evaluate " + ses1 + " " + ses2 + " --pipelines mdm --protocol transfer --calibration-runs 2");
  EXPECT_EQ(most.status, 2);
  EXPECT_NE(most.err.find("has 2 run(s)"), std::string::npos) << most.err;
  EXPECT_EQ(runCli("evaluate " + ses1 + " --pipelines mdm --calibration-runs 1").status, 2) << "within-session has no calibration runs";
  EXPECT_EQ(runCli("evaluate " + ses1 + " " + ses2 + " --pipelines mdm --protocol leave-one-out").status, 2);
  std::filesystem::remove_all(dir);
}

// Issue 31, item 2: an adaptive model's run replays exactly with decode (decisions and every
// logged change), and frozen it decides as the model without adaptation.
TEST(CliDecode, AnAdaptiveRunReplaysExactlyAndFrozenItDecidesAsTrained) {
  const std::string dir = "/tmp/sabci_cli_adaptive_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  for (int run = 1; run <= 2; ++run)
    ASSERT_EQ(runCli("run --protocol training --participant A1 --session 1 --sim-profile paper-s4-shifted --seed 9 --out " + dir).status, 0);
  const std::string model = dir + "/adaptive.json", plain = dir + "/plain.json";
  // with transfer: without re-centering the shifted cap moves every covariance, and the gate's potato
  // rejects most of the next session's epochs (nothing to adapt on)
  ASSERT_EQ(runCli("train " + dir + "/sub-A1/ses-1 --pipeline ts-lr --transfer --adaptive --repeats 1 --quiet --out " + model).status, 0);
  json m;
  {
    std::ifstream in(model);
    m = json::parse(in);
  }
  ASSERT_EQ(m["adaptation"]["on"], true);
  ASSERT_EQ(m["adaptation"]["pairs"].size(), 3u);
  json without = m;
  without.erase("adaptation");
  std::ofstream(plain) << without.dump();
  // a cued run of the next session (another cap) with the adaptive model
  const CliRun run = runCli("run --protocol goal-cued --participant A1 --session 2 --sim-profile paper-s4-shifted --seed 9 --model " +
                            model + " --out " + dir + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json rj = json::parse(run.out);
  // the XDF holds the stream as the decoder read it (float32); the BDF quantises it to 24 bits
  const std::string eeg = rj["files"]["xdf"], bdf = rj["files"]["eeg"], decisions = rj["files"]["decisions"];
  std::ifstream tsv(decisions);
  std::string header;
  std::getline(tsv, header);
  std::vector<std::string> columns;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, '\t');) columns.push_back(c);
  }
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  ASSERT_LT(col("adapted"), columns.size());
  std::vector<std::string> live_decision, live_adapted;
  for (std::string row; std::getline(tsv, row);) {
    std::vector<std::string> cells;
    std::stringstream rs(row);
    for (std::string c; std::getline(rs, c, '\t');) cells.push_back(c);
    ASSERT_EQ(cells.size(), columns.size()) << row;
    live_decision.push_back(cells[col("decision")]);
    live_adapted.push_back(cells[col("adapted")]);
  }
  ASSERT_GE(live_decision.size(), 10u);
  int changed = 0;
  for (const auto& a : live_adapted) changed += a != "n/a";
  EXPECT_GE(changed, static_cast<int>(live_adapted.size()) - 3) << "nearly every cued trial moves a bias";
  EXPECT_NE(live_adapted[1].find("supervised"), std::string::npos) << live_adapted[1];
  // decode replays the run: the same decisions, the same changes, trial for trial
  const CliRun replay = runCli("decode " + eeg + " --model " + model + " --json");
  ASSERT_EQ(replay.status, 0) << replay.err;
  const json ep = json::parse(replay.out)["epochs"];
  ASSERT_EQ(ep.size(), live_decision.size());
  for (std::size_t t = 0; t < ep.size(); ++t) {
    EXPECT_EQ(ep[t]["decision"], live_decision[t]) << "trial " << t + 1;
    EXPECT_EQ(ep[t]["adapted"].is_null() ? std::string("n/a") : ep[t]["adapted"].get<std::string>(), live_adapted[t])
        << "trial " << t + 1;
  }
  // from the BDF (24-bit samples) the same decisions; the logged values may differ in the last digit
  const json from_bdf = json::parse(runCli("decode " + bdf + " --model " + model + " --json").out)["epochs"];
  ASSERT_EQ(from_bdf.size(), ep.size());
  for (std::size_t t = 0; t < ep.size(); ++t) EXPECT_EQ(from_bdf[t]["decision"], ep[t]["decision"]) << "trial " << t + 1;
  // frozen: exactly the model without adaptation, and nothing logged
  const json frozen = json::parse(runCli("decode " + eeg + " --model " + model + " --freeze-adaptation --json").out)["epochs"];
  const json as_trained = json::parse(runCli("decode " + eeg + " --model " + plain + " --json").out)["epochs"];
  ASSERT_EQ(frozen.size(), as_trained.size());
  int differ = 0;
  for (std::size_t t = 0; t < frozen.size(); ++t) {
    EXPECT_EQ(frozen[t]["decision"], as_trained[t]["decision"]);
    EXPECT_EQ(frozen[t]["pairs"], as_trained[t]["pairs"]);
    EXPECT_TRUE(frozen[t]["adapted"].is_null());
    differ += frozen[t]["decision"] != ep[t]["decision"];
  }
  std::printf("adaptive run: %zu trials, %d decisions differ from the frozen model's\n", ep.size(), differ);
  // a frozen live run logs nothing
  const CliRun still = runCli("run --protocol goal-cued --participant A1 --session 2 --sim-profile paper-s4-shifted --seed 9 --model " +
                              model + " --freeze-adaptation --out " + dir + " --json");
  ASSERT_EQ(still.status, 0) << still.err;
  std::ifstream st(json::parse(still.out)["files"]["decisions"].get<std::string>());
  std::string line;
  std::getline(st, line);
  while (std::getline(st, line)) EXPECT_EQ(line.substr(line.rfind('\t') + 1), "n/a") << line;
  EXPECT_TRUE(json::parse(still.out)["files"]["adapted_model"].is_null()) << "frozen: nothing adapted, no model written";

  // the adaptive run wrote its model where it left it: provenance, and each pair's state at the last
  // logged change (the log's "%+.4g")
  ASSERT_TRUE(rj["files"]["adapted_model"].is_string()) << run.out;
  json adapted;
  {
    std::ifstream in(rj["files"]["adapted_model"].get<std::string>());
    adapted = json::parse(in);
  }
  EXPECT_EQ(adapted["provenance"]["adapted"]["from"], "adaptive.json");
  EXPECT_EQ(adapted["provenance"]["adapted"]["trials_adapted"], changed);
  EXPECT_EQ(adapted["provenance"]["adapted"]["run"], std::filesystem::path(bdf).filename().string());
  EXPECT_EQ(adapted["provenance"]["inputs"], m["provenance"]["inputs"]) << "the training provenance kept";
  const auto shown = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%+.4g", v);
    return std::string(b);
  };
  for (std::size_t p = 0; p < 3; ++p) {
    const auto ab = adapted["pairs"][p]["classes"];
    const std::string name = ab[0].get<std::string>() + "-" + ab[1].get<std::string>() + " ";
    std::string last;
    for (const auto& a : live_adapted)
      for (std::size_t at = a.find(name); at != std::string::npos; at = a.find(name, at + 1)) {
        const std::size_t arrow = a.find("-> ", at);
        last = a.substr(arrow + 3, a.find(' ', arrow + 3) - arrow - 3);
      }
    ASSERT_FALSE(last.empty()) << name << "never adapted";
    EXPECT_EQ(shown(adapted["adaptation"]["pairs"][p]["state"]["offset"].get<double>()), last) << name;
  }
  // the next run continues from there: its first change of each pair starts at that offset
  const std::string adapted_file = dir + "/adapted.json";
  std::filesystem::copy_file(rj["files"]["adapted_model"].get<std::string>(), adapted_file);
  const CliRun next = runCli("run --protocol goal-cued --participant A1 --session 2 --sim-profile paper-s4-shifted --seed 9 --model " +
                             adapted_file + " --out " + dir + " --json");
  ASSERT_EQ(next.status, 0) << next.err;
  std::ifstream nt(json::parse(next.out)["files"]["decisions"].get<std::string>());
  std::getline(nt, line);
  std::getline(nt, line);
  const std::string first = line.substr(line.rfind('\t') + 1);
  ASSERT_NE(first, "n/a");
  const std::size_t dash = first.find(' ');
  const std::string pair_name = first.substr(0, dash + 1), from = first.substr(dash + 1, first.find(' ', dash + 1) - dash - 1);
  int matched = 0;
  for (std::size_t p = 0; p < 3; ++p) {
    const auto ab = adapted["pairs"][p]["classes"];
    if (ab[0].get<std::string>() + "-" + ab[1].get<std::string>() + " " != pair_name) continue;
    ++matched;
    EXPECT_EQ(from, shown(adapted["adaptation"]["pairs"][p]["state"]["offset"].get<double>())) << first;
    EXPECT_NE(from, "+0") << "not training's start";
  }
  EXPECT_EQ(matched, 1) << first;
  // a state beyond the cap is refused, naming the field
  json beyond = adapted;
  beyond["adaptation"]["pairs"][0]["state"]["offset"] = 1e6;
  std::ofstream(dir + "/beyond.json") << beyond.dump();
  const CliRun refused = runCli("decode " + eeg + " --model " + dir + "/beyond.json --json");
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("adaptation.pairs[0].state.offset"), std::string::npos) << refused.err;
  std::filesystem::remove_all(dir);
}
