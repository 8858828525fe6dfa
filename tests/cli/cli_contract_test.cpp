// Every command against CLI.md's exit statuses and message style (issue 29, item 4): for each, a
// missing input file, a bad value and a usage error, each with its exit status (2 for usage and
// bad input, 1 for a failure at run time such as an output that cannot be written) and one message
// on stderr that starts with the command's own path ("sabci-cli eeg info: ...") and says what is
// wrong. Nothing here reaches a device or the network: each case is refused before.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  const char* kind;     // "missing file", "bad value", "usage"
  std::string command;  // the command's path after sabci-cli ("robot move")
  std::string args;
  int status;
  std::string says;  // in the message
};

std::string dat() { return std::string(SABCI_SHARED_EEG) + "/bci2000/eeg3_1.dat"; }

std::vector<Case> cases() {
  const std::string nope = "/nonexistent/sabci";
  const std::string notEeg = std::string(SABCI_SOURCE_DIR) + "/README.md";
  const std::string rigNope = " --rig " + nope + "/r.yaml";
  return {
      {"missing file", "ik", "1 2 3 --urdf " + nope + "/a.urdf", 2, "--urdf: " + nope + "/a.urdf: no such file or folder"},
      {"bad value", "ik", "1 x 3", 2, "Y: 'x' is not a number"},
      {"usage", "ik", "1 2", 2, "expected X Y Z (mm), or --batch"},
      {"missing file", "fk", "0 0 0 --urdf " + nope + "/a.urdf", 2, "no such file or folder"},
      {"bad value", "fk", "0 a 0", 2, "J2: 'a' is not a number"},
      {"usage", "fk", "0", 2, "wrong number of arguments"},
      {"missing file", "workspace", rigNope, 2, "--rig: " + nope + "/r.yaml: no such file or folder"},
      {"bad value", "workspace", "--step 0", 2, "--step must be positive"},
      {"usage", "workspace", "--bogus", 2, "--bogus"},
      {"missing file", "robot scan", "--port sim" + rigNope, 2, "no such file or folder"},
      {"bad value", "robot scan", "--port sim --max-id 0", 2, "--max-id: '0' is not a whole number from 1"},
      {"usage", "robot scan", "--port sim extra", 2, "extra"},
      {"missing file", "robot move", "0 150 100 --port sim" + rigNope, 2, "no such file or folder"},
      {"bad value", "robot move", "0 150 100 --port sim --speed 1000", 2, "--speed"},
      {"usage", "robot move", "0 150 --port sim", 2, "wrong number of arguments"},
      {"missing file", "robot home", "--port sim" + rigNope, 2, "no such file or folder"},
      {"bad value", "robot home", "--port sim --speed -5", 2, "--speed"},
      {"usage", "robot home", "--port sim extra", 2, "extra"},
      {"missing file", "robot pick-place", "--from 0,200 --to 100,200 --port sim" + rigNope, 2, "no such file or folder"},
      {"bad value", "robot pick-place", "--from 0 --to 100,200 --port sim", 2, "--from: expected 2 comma-separated numbers"},
      {"usage", "robot pick-place", "--port sim --to 100,200", 2, "--from"},
      {"missing file", "robot check-geometry", "--port sim --no-wait" + rigNope, 2, "no such file or folder"},
      {"bad value", "robot check-geometry", "--port sim --no-wait --clearance x", 2, "--clearance: 'x' is not a number"},
      {"usage", "robot check-geometry", "--port sim extra", 2, "extra"},
      {"bad value", "robot sim-bus", "--pty --fault 3:melt", 2, "--fault"},
      {"usage", "robot sim-bus", "--pty extra", 2, "extra"},
      {"missing file", "eeg info", nope + ".bdf", 2, nope + ".bdf: no such file or folder"},
      {"bad value", "eeg info", notEeg, 2, "not a readable EEG file"},
      {"usage", "eeg info", "", 2, "wrong number of arguments"},
      {"missing file", "eeg quality", nope + ".bdf", 2, nope + ".bdf: no such file or folder"},
      {"bad value", "eeg quality", notEeg, 2, "not a readable EEG file"},
      {"bad value", "eeg quality", dat() + " --seconds 0", 2, "--seconds"},
      {"usage", "eeg quality", "", 2, "wrong number of arguments"},
      {"missing file", "eeg check", rigNope, 2, "--rig: " + nope + "/r.yaml: no such file or folder"},
      {"bad value", "eeg check", "--seconds 0", 2, "--seconds"},
      {"usage", "eeg check", "extra", 2, "argument was not expected: extra"},
      {"missing file", "xdf info", nope + ".xdf", 2, nope + ".xdf: no such file or folder"},
      {"bad value", "xdf info", notEeg, 2, "README.md"},
      {"usage", "xdf info", "", 2, "wrong number of arguments"},
      {"missing file", "locate", nope + ".png", 2, nope + ".png: no such file or folder"},
      {"bad value", "locate", notEeg, 2, "not a readable image"},
      {"usage", "locate", "", 2, "wrong number of arguments"},
      {"missing file", "render-scene", "--out " + nope + "/scene.png", 1, "cannot write " + nope + "/scene.png"},
      {"bad value", "render-scene", "--disk 1 --out /tmp/x.png", 2, "--disk"},
      {"usage", "render-scene", "--camera", 2, "--camera"},
      {"missing file", "r2", nope + ".bdf --classes A,B --out /tmp/r2.csv", 2, "no such file or folder"},
      {"bad value", "r2", dat() + " --classes A --out /tmp/r2.csv", 2, "--classes"},
      {"usage", "r2", "--classes A,B --out /tmp/r2.csv", 2, "wrong number of arguments"},
      {"missing file", "train", nope + ".bdf", 2, nope + ".bdf: no such file or folder"},
      {"bad value", "train", dat() + " --cv 1", 2, "--cv must be at least 2"},
      {"usage", "train", "--pipeline paper", 2, "wrong number of arguments"},
      {"missing file", "decode", dat() + " --model " + nope + ".json", 2, "--model: " + nope + ".json: no such file or folder"},
      {"bad value", "decode", dat() + " --model " + notEeg, 2, "model"},
      {"usage", "decode", "--model " + notEeg, 2, "wrong number of arguments"},
      {"missing file", "evaluate", nope + ".bdf --events T1=LHIM,T2=RHIM --pipelines csp", 2, "no such file or folder"},
      {"bad value", "evaluate", dat() + " --events T1=LHIM,T2=RHIM --pipelines csp --cv x", 2, "--cv: 'x' is not an integer >= 0"},
      {"usage", "evaluate", "--events T1=LHIM --pipelines csp", 2, "wrong number of arguments"},
      {"missing file", "run", "--protocol training --participant 01 --out /tmp/sabci-contract --model " + nope + ".json", 2,
       "--model: " + nope + ".json: no such file or folder"},
      {"bad value", "run", "--protocol training --participant 01 --out /tmp/sabci-contract --session 0", 2,
       "--session: '0' is not a whole number from 1"},
      {"bad value", "run", "--protocol training --participant 01 --out /tmp/sabci-contract --session -1", 2,
       "--session: '-1' is not a whole number from 1"},
      {"bad value", "run", "--protocol nothere --participant 01 --out /tmp/sabci-contract", 2,
       "--protocol: nothere: neither a file nor a protocol's name (known: goal-cued, goal-uncued, process-cued"},
      {"bad value", "run", "--protocol training --participant 01 --out /tmp/sabci-contract --sim-profile nope", 2,
       "--sim-profile: no simulated participant 'nope' (known: default, "},
      {"usage", "run", "--participant 01 --out /tmp/sabci-contract", 2, "--protocol"},
      {"missing file", "recover", nope, 2, nope + ": no such file or folder"},
      {"bad value", "recover", std::string(SABCI_SOURCE_DIR) + "/docs", 2, "docs"},
      {"usage", "recover", "", 2, "wrong number of arguments"},
      {"missing file", "p300", nope + ".bdf", 2, nope + ".bdf: no such file or folder"},
      {"bad value", "p300", dat() + " --channels Xx9", 2, "no channel Xx9"},
      {"usage", "p300", "", 2, "wrong number of arguments"},
      {"missing file", "report", nope + " --out /tmp/sabci-contract-report", 2, nope + ": no such file or folder"},
      {"bad value", "report", std::string(SABCI_SOURCE_DIR) + "/docs --out /tmp/sabci-contract-report", 2,
       "no sabci run recordings in it"},
      {"usage", "report", std::string(SABCI_SOURCE_DIR) + "/docs", 2, "--out DIR is required"},
      {"bad value", "lsl pull", "sabci-eeg --seconds 0", 2, "--seconds must be positive"},
      {"usage", "lsl pull", "--seconds 1", 2, "wrong number of arguments"},
      {"bad value", "lsl list", "--timeout x", 2, "--timeout: 'x' is not a number"},
      {"usage", "lsl list", "extra", 2, "extra"},
  };
}

}  // namespace

TEST(CliContract, EveryCommandsMissingFileBadValueAndUsageErrorAsCliMdSays) {
  std::map<std::string, std::set<std::string>> kinds;  // command -> kinds covered
  for (const Case& c : cases()) {
    const CliRun r = runCli(c.command + " " + c.args);
    const std::string what = "sabci-cli " + c.command + " " + c.args + " (" + c.kind + ")";
    EXPECT_EQ(r.status, c.status) << what << "\n" << r.err;
    // one prefix style: the command's own path first
    EXPECT_EQ(r.err.rfind("sabci-cli " + c.command + ": ", 0), 0u) << what << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << what << "\nexpected \"" << c.says << "\" in\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << what << ": stdout holds " << r.out;
    EXPECT_EQ(r.err.find("000000"), std::string::npos) << what << ": a number not as people write it\n" << r.err;
    kinds[c.command].insert(c.kind);
  }
  // every command of the tree is in the table, each with a bad value and a usage error (a
  // missing input file where the command reads one)
  for (const char* command : {"ik", "fk", "workspace", "robot scan", "robot move", "robot home", "robot pick-place",
                              "robot check-geometry", "robot sim-bus", "eeg info", "eeg quality", "eeg check", "xdf info", "locate", "render-scene",
                              "r2", "train", "decode", "evaluate", "run", "recover", "p300", "report", "lsl pull",
                              "lsl list"}) {
    EXPECT_TRUE(kinds[command].count("bad value")) << command;
    EXPECT_TRUE(kinds[command].count("usage")) << command;
  }
  for (const char* reads : {"ik", "fk", "workspace", "robot scan", "robot move", "robot home", "robot pick-place",
                            "robot check-geometry", "eeg info", "eeg quality", "eeg check", "xdf info", "locate", "r2", "train", "decode",
                            "evaluate", "run", "recover", "p300", "report"})
    EXPECT_TRUE(kinds[reads].count("missing file")) << reads;
}
