#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"

using nlohmann::json;

namespace {
const std::string kGraz = std::string(SABCI_SHARED_EEG) + "/graz/erds_sample.gdf";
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
  EXPECT_TRUE(j.contains("features"));
  EXPECT_EQ(j["model"], model);
  std::ifstream in(model);
  const json m = json::parse(in);
  EXPECT_EQ(m["pipeline"], "csp");
  EXPECT_EQ(m["pairs"].size(), 1u);
  EXPECT_TRUE(m["provenance"]["inputs"].is_array());
  std::remove(model.c_str());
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
