// sabci-cli robot against `sabci-cli robot sim-bus --pty` (two processes, a real pty between them).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli/cli_test_util.hpp"

using nlohmann::json;

namespace {
struct SimBusProcess {
  pid_t pid = -1;
  std::string path;
  explicit SimBusProcess(const std::string& extra = "") {
    int out[2];
    EXPECT_EQ(pipe(out), 0);
    pid = fork();
    if (pid == 0) {
      dup2(out[1], 1);
      close(out[0]);
      const std::string cmd = std::string(SABCI_CLI) + " robot sim-bus --pty " + extra + " 2>/dev/null";
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    char c;
    while (read(out[0], &c, 1) == 1 && c != '\n') path += c;  // the first line is the pty path
    close(out[0]);
  }
  ~SimBusProcess() {
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
  }
};
}  // namespace

TEST(CliRobot, ScanMoveAndRefuseOverAPty) {
  SimBusProcess sim;
  ASSERT_EQ(sim.path.rfind("/dev/pts/", 0), 0u) << sim.path;
  const CliRun scan = runCli("robot scan --max-id 8 --timeout 100 --json --port " + sim.path);
  ASSERT_EQ(scan.status, 0) << scan.err;
  const json servos = json::parse(scan.out);
  ASSERT_EQ(servos.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(servos[i]["id"], i + 1);
    EXPECT_EQ(servos[i]["model"], 18);  // AX-18A
    EXPECT_TRUE(servos[i].contains("position"));
  }
  const CliRun move = runCli("robot move 0 300 -49 --speed 400 --timeout 100 --json --port " + sim.path);
  EXPECT_EQ(move.status, 0) << move.err;
  EXPECT_TRUE(json::parse(move.out)["ok"].get<bool>());
  const CliRun far = runCli("robot move 0 900 0 --port " + sim.path);
  EXPECT_EQ(far.status, 3);
  EXPECT_NE(far.err.find("out of reach"), std::string::npos);
  const CliRun bad_place = runCli("robot pick-place --from -80,250 --to 0,-350 --port " + sim.path);
  EXPECT_EQ(bad_place.status, 3);
}

TEST(CliRobot, ASpeedOutsideTheAx18asRangeIsAUsageErrorBeforeAnyDeviceIsOpened) {
  // No servos behind the port: a refusal that opened it would say so instead.
  const CliRun nan = runCli("robot move 0 300 -49 --speed nan --port /dev/nonexistent");
  EXPECT_EQ(nan.status, 2) << nan.err;
  EXPECT_NE(nan.err.find("--speed: 'nan' is not a number"), std::string::npos) << nan.err;
  for (const char* speed : {"-5", "0", "1000"}) {
    const CliRun move = runCli(std::string("robot move 0 300 -49 --speed ") + speed + " --port /dev/nonexistent");
    EXPECT_EQ(move.status, 2) << speed << ": " << move.err;
    EXPECT_NE(move.err.find("the AX-18A's joint speed is 0 < DEG_S <= 582 (97 rpm with no load)"), std::string::npos)
        << move.err;
    EXPECT_EQ(move.err.find("/dev/nonexistent"), std::string::npos) << "the port was opened: " << move.err;
  }
  const CliRun home = runCli("robot home --speed 600 --port /dev/nonexistent");
  EXPECT_EQ(home.status, 2) << home.err;
}

TEST(CliRobot, AFaultyServoIsARuntimeErrorNamingIt) {
  SimBusProcess sim("--fault 2:silent");
  const CliRun move = runCli("robot move 0 300 -49 --timeout 100 --port " + sim.path);
  EXPECT_EQ(move.status, 1);
  EXPECT_NE(move.err.find("servo 2: no reply"), std::string::npos) << move.err;
}

// Issue 16: a servo whose replies fail their checksum answers, corruptly; the scan lists it so
// instead of leaving it out as if it were absent.
TEST(CliRobot, ScanListsAServoAnsweringWithBadChecksums) {
  SimBusProcess sim("--fault 3:checksum");
  const CliRun scan = runCli("robot scan --max-id 6 --timeout 50 --json --port " + sim.path);
  ASSERT_EQ(scan.status, 0) << scan.err;
  const json servos = json::parse(scan.out);
  ASSERT_EQ(servos.size(), 5u) << scan.out;
  EXPECT_EQ(servos[2]["id"], 3);
  EXPECT_TRUE(servos[2]["model"].is_null());
  EXPECT_NE(servos[2]["error"].get<std::string>().find("bad checksum"), std::string::npos) << servos[2];
  EXPECT_FALSE(servos[1].contains("error"));
}

// Issue 19, item 4: the arm visits known poses over a real pty; each read-back is where FK of the
// read angles says (predicted), near the pose asked for; the table corners it reaches are there.
TEST(CliRobot, CheckGeometryVisitsKnownPosesAndPredictsFromReadBackAngles) {
  SimBusProcess sim;
  const CliRun r = runCli("robot check-geometry --speed 400 --timeout 100 --json --port " + sim.path);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  const json& poses = j["poses"];
  ASSERT_GE(poses.size(), 3u);
  EXPECT_EQ(poses[0]["name"], "home");
  EXPECT_EQ(poses[0]["target_mm"], json::array({0.0, 155.5, 284.3}));
  EXPECT_EQ(poses[1]["name"], "target");
  EXPECT_EQ(poses[1]["target_mm"][1], 300.0);
  int corners = 0;
  for (const auto& p : poses) {
    SCOPED_TRACE(p["name"].get<std::string>());
    corners += p["name"].get<std::string>().rfind("table", 0) == 0;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(p["predicted_mm"][k].get<double>(), p["target_mm"][k].get<double>(), 10.0);
    EXPECT_LT(p["tracking_mm"].get<double>(), 10.0);  // the servos' dead band, at the arm's reach
    for (const char* jn : {"J0", "J2", "J3"})
      EXPECT_NEAR(p["read_deg"][jn].get<double>(), p["commanded_deg"][jn].get<double>(), 3.0);
  }
  EXPECT_GE(corners, 2);
}

TEST(CliRobot, CheckGeometryOnAFaultyServoHoldsAndNamesIt) {
  SimBusProcess sim("--fault 3:silent");
  const CliRun r = runCli("robot check-geometry --timeout 100 --json --port " + sim.path);
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(json::parse(r.out)["ok"].get<bool>());
  EXPECT_NE(r.err.find("servo 3"), std::string::npos) << r.err;
}

// On a terminal, `robot check-geometry` waits at each pose until Enter, with the row printed while
// the arm is there (the experimenter measures the tool point then); `script` gives it a terminal.
TEST(CliRobot, CheckGeometryOnATerminalWaitsAtEachPoseForEnter) {
  const CliRun r = runShell(std::string("script -qec '") + SABCI_CLI +
                                " robot check-geometry --port sim --speed 400' /dev/null",
                            std::string(12, '\n'));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::size_t prompts = 0;
  for (auto at = r.out.find("then Enter for the next pose"); at != std::string::npos;
       at = r.out.find("then Enter for the next pose", at + 1))
    ++prompts;
  EXPECT_GE(prompts, 4u) << r.out;
  EXPECT_NE(r.out.find("1/" + std::to_string(prompts) + " home"), std::string::npos) << r.out;
  EXPECT_LT(r.out.find("1/"), r.out.find("then Enter")) << "the row is printed before the wait";
  // without a terminal (the other tests) it visits every pose and prints the table at the end
  const CliRun plain = runCli("robot check-geometry --port sim --speed 400");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out.find("then Enter"), std::string::npos);
}
