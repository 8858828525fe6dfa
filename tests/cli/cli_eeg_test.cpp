#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"

using nlohmann::json;

TEST(CliEeg, InfoJsonOfARealRecording) {
  const CliRun r = runCli(std::string("eeg info --json ") + SABCI_SHARED_EEG + "/graz/erds_sample.gdf");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["channels"].size(), 4u);
  EXPECT_EQ(j["sampling_rate_hz"], 256.0);
  EXPECT_EQ(j["n_samples"], 97419);
  EXPECT_NEAR(j["duration_s"].get<double>(), 380.54, 0.01);
  EXPECT_EQ(j["events"]["769"], 20);
  EXPECT_EQ(j["events"]["770"], 20);
}

TEST(CliEeg, MissingOrBadInput) {
  EXPECT_EQ(runCli("eeg info /nonexistent.edf").status, 2);  // a missing input: usage (CLI.md)
  EXPECT_EQ(runCli(std::string("eeg info ") + SABCI_SOURCE_DIR + "/README.md").status, 2);
  EXPECT_EQ(runCli("eeg info").status, 2);
}
