// LSL from the command line, machine-local only (LSLAPICFG: ResolveScope machine, a port range
// of its own): a real-time run publishes sabci-markers, sabci-decisions and sabci-eeg; `lsl
// list` and `lsl pull` see them; a second run records from sabci-eeg through a rig with
// `eeg: lsl:sabci-eeg`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_test_util.hpp"
#include "support/sim_rig.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/eeg/xdf_file.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

TEST(CliLsl, ARunPublishesItsStreamsAndAnotherRecordsFromThem) {
  const std::string dir = machineLocalLsl("/tmp/sabci_lsl_" + std::to_string(::getpid()), 26771, 24);
  std::ofstream(dir + "/publish.yaml") << "name: publish\nbci: any\nbaseline_s: 3\nstimuli:\n  total: 6\n"
                                          "  classes: {LHIM: 3, RHIM: 3}\npre_stimulus: {cross_s: 0.5}\n"
                                          "stimulus_s: 1\ninter_stimulus_s: [0.5, 0.5]\nclassify: false\n";
  std::ofstream(dir + "/record.yaml") << "name: record\nbci: any\nbaseline_s: 2\nstimuli:\n  total: 1\n"
                                         "  classes: {REST: 1}\npre_stimulus: {cross_s: 0.5}\n"
                                         "stimulus_s: 1\ninter_stimulus_s: [0.5, 0.5]\nclassify: false\n";
  sabci::test::simRigWithEeg(dir + "/lsl_rig.yaml", "lsl:sabci-eeg");
  std::ofstream(dir + "/lsl_rig.yaml", std::ios::app) << "record: [lsl:sabci-markers]  # issue 20: into the XDF\n";
  const std::string lsl_rig = dir + "/lsl_rig.yaml";

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = dir + "/a";
    ::freopen("/dev/null", "w", stdout);
    execl(SABCI_CLI, SABCI_CLI, "run", "--protocol", (dir + "/publish.yaml").c_str(), "--participant", "01", "--speed",
          "1", "--lsl-markers", "--lsl-eeg", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // the three streams appear
  json list;
  for (int i = 0; i < 20; ++i) {
    const CliRun r = runCli("lsl list --timeout 0.5 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    list = json::parse(r.out);
    if (list.size() >= 3) break;
  }
  std::map<std::string, json> by;
  for (const auto& s : list) by[s["name"]] = s;
  ASSERT_TRUE(by.count("sabci-markers") && by.count("sabci-decisions") && by.count("sabci-eeg")) << list.dump();
  EXPECT_EQ(by["sabci-markers"]["type"], "Markers");
  EXPECT_EQ(by["sabci-markers"]["channel_format"], "string");
  EXPECT_EQ(by["sabci-eeg"]["channel_count"], 19);
  EXPECT_EQ(by["sabci-eeg"]["nominal_srate"], 1000.0);
  for (const char* k : {"name", "type", "channel_count", "nominal_srate", "source_id", "hostname"})
    EXPECT_TRUE(by["sabci-eeg"].contains(k)) << k;

  // a second run records the first one's EEG through LSL while `lsl pull` watches it
  CliRun recorded;
  std::thread second([&] {
    recorded = runCli("run --protocol " + dir + "/record.yaml --rig " + lsl_rig + " --participant 02 --speed 1 --out " +
                      dir + "/b --json");
  });
  const CliRun pull = runCli("lsl pull sabci-eeg --seconds 2 --json");
  second.join();
  ASSERT_EQ(pull.status, 0) << pull.err;
  const json p = json::parse(pull.out);
  EXPECT_EQ(p["channel_count"], 19);
  EXPECT_GT(p["samples"].get<int>(), 1500);
  EXPECT_NEAR(p["effective_srate"].get<double>(), 1000.0, 20.0);
  EXPECT_LT(std::abs(p["time_correction_s"].get<double>()), 1e-3);
  EXPECT_EQ(p["first_sample"].size(), 19u);

  ASSERT_EQ(recorded.status, 0) << recorded.err;
  const json rj = json::parse(recorded.out);
  auto rec = sabci::eeg::loadRecording(rj["files"]["eeg"].get<std::string>());
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  EXPECT_EQ(rec->info.channelCount(), 19u);
  EXPECT_EQ(rec->info.labels[0], "Fp1");  // the labels travelled in the stream's header
  // the recording holds its duration's worth of samples (real time, less what arrives late)
  EXPECT_GE(rec->samples, static_cast<std::int64_t>(rj["virtual_s"].get<double>() * 1000) - 1500);
  // the rig's `record:` stream (the first run's markers) is in the second run's XDF, on its own
  // clock with offsets that put its stamps inside the second run
  auto x = sabci::eeg::readXdf(rj["files"]["xdf"].get<std::string>());
  ASSERT_TRUE(x.ok()) << x.error().message;
  ASSERT_EQ(x->streams.size(), 6u);
  const auto& ext = x->streams[5];
  EXPECT_EQ(ext.info.name, "sabci-markers");
  EXPECT_EQ(ext.info.source_id, "sabci-markers");
  EXPECT_GE(ext.clock_offsets.size(), 1u);
  ASSERT_GE(ext.samples(), 1);
  for (std::size_t k = 0; k < ext.stamps.size(); ++k) {
    EXPECT_GT(ext.synced(ext.stamps[k]), -1.0) << ext.strings[k];
    EXPECT_LT(ext.synced(ext.stamps[k]), rj["virtual_s"].get<double>() + 1.0) << ext.strings[k];
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  fs::remove(lsl_rig);
  fs::remove_all(dir);
  ::unsetenv("LSLAPICFG");
}
