// One time base in every file of a recording (issue 17): on a real-time run whose EEG device
// takes seconds to open (an LSL stream that appears late), the arm's commands in _robot.tsv,
// the events and the decisions are all in session time: each command lies inside its trial.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_test_util.hpp"
#include "support/sim_rig.hpp"
#include "sabci/analysis/performance.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

TEST(CliTimeBase, ARunWhoseDevicesOpenLateKeepsEveryFileOnSessionTime) {
  const std::string dir = machineLocalLsl("/tmp/sabci_timebase_" + std::to_string(::getpid()), 26871, 24);
  std::ofstream(dir + "/publish.yaml") << "name: publish\nbci: any\nbaseline_s: 2\nstimuli:\n  total: 30\n"
                                          "  classes: {LHIM: 15, RHIM: 15}\npre_stimulus: {cross_s: 0.5}\n"
                                          "stimulus_s: 1\ninter_stimulus_s: [0.5, 0.5]\nclassify: false\n";
  std::ofstream(dir + "/steps.yaml") << "name: steps\nbci: process-control\nbaseline_s: 2\nstimuli:\n  total: 3\n"
                                        "  classes: {LHIM: 1, RHIM: 1, REST: 1}\npre_stimulus: {cross_s: 0.5}\n"
                                        "stimulus_s: 3.5\ninter_stimulus_s: [1.5, 1.5]\nclassify: true\n";
  sabci::test::simRigWithEeg(dir + "/lsl_rig.yaml", "lsl:sabci-eeg");
  // The run starts first and waits (up to 5 s) for its EEG stream, which appears 2.5 s later.
  CliRun recorded;
  std::thread run([&] {
    recorded = runCli("run --protocol " + dir + "/steps.yaml --rig " + dir + "/lsl_rig.yaml --model " +
                      SABCI_SOURCE_DIR + "/resources/models/sim-default.json --participant 01 --speed 1 --out " +
                      dir + "/data --json");
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const pid_t publisher = fork();
  ASSERT_GE(publisher, 0);
  if (publisher == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    execl(SABCI_CLI, SABCI_CLI, "run", "--protocol", (dir + "/publish.yaml").c_str(), "--participant", "09", "--speed",
          "1", "--lsl-eeg", "--out", (dir + "/pub").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  run.join();
  ::kill(publisher, SIGINT);
  int status = 0;
  waitpid(publisher, &status, 0);
  ASSERT_EQ(recorded.status, 0) << recorded.err;
  const json out = json::parse(recorded.out);
  const double end_s = out["virtual_s"].get<double>();
  EXPECT_GT(out["wall_s"].get<double>(), 13.0);

  // the trials as the events give them: [cross onset, next cross onset)
  std::vector<std::pair<double, double>> trials;  // (stimulus end, next trial's cross or the end)
  for (const auto& e : sabci::analysis::readTsv(out["files"]["events"].get<std::string>()))
    if (e.at("trial_type") == "stimulus")
      trials.push_back({std::stod(e.at("onset")) + std::stod(e.at("duration")), end_s});
  ASSERT_EQ(trials.size(), 3u);
  for (std::size_t k = 0; k + 1 < trials.size(); ++k) trials[k].second = trials[k + 1].first - 2.0 - 0.5;
  const auto robot = sabci::analysis::readTsv(out["files"]["robot"].get<std::string>());
  int commands = 0;
  std::vector<double> motions, moves;
  for (const auto& r : robot) {
    const double t = std::stod(r.at("time_s"));
    const std::string what = r.at("what");
    if (what.rfind("action", 0) == 0) continue;  // the rows after each action: its end time
    if (what == "motion") {                       // a read-back: where the command it follows moved the arm
      motions.push_back(t);
      continue;
    }
    ++commands;
    if (what == "move") moves.push_back(t);
    bool inside = t >= 0 && t <= 2.0;  // the robot goes home during the baseline
    for (const auto& [from, to] : trials) inside = inside || (t >= from - 1e-3 && t <= to);
    EXPECT_TRUE(inside) << what << " at " << t << " s lies in no trial's action window";
  }
  EXPECT_GE(commands, 1);
  // each first movement read back follows its move by about one poll (20 ms): the simulated servos
  // keep time across session zero (they froze for as long as the EEG took to open, 2.5 s here)
  for (const double m : motions) {
    double last = -1e9;
    for (const double v : moves)
      if (v <= m) last = std::max(last, v);
    EXPECT_GE(m - last, 0.0) << "motion at " << m << " s";
    EXPECT_LT(m - last, 0.2) << "motion at " << m << " s, the move before it at " << last << " s";
  }
  // the decisions at their stimuli
  const auto decisions = sabci::analysis::readTsv(out["files"]["decisions"].get<std::string>());
  ASSERT_EQ(decisions.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(decisions[k].at("onset")) + 3.5, trials[k].first, 1e-3);
  fs::remove_all(dir);
  ::unsetenv("LSLAPICFG");
}
