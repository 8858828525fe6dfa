// sabci-cli: the headless face of sabci's core (contract: CLI.md).
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "sabci/common/log.hpp"

int main(int argc, char** argv) {
  using namespace sabci::cli;
  sabci::log::setStderrLevel(sabci::log::Level::kWarn);
  Command root;
  root.name = "sabci-cli";
  root.summary = "sabci's core from the command line: kinematics, robot, vision, EEG, training, sessions";
  root.options = {{"version", "", "print the version and exit"}};
  root.subcommands = {kinematicsIk(), kinematicsFk(), kinematicsWorkspace(), robotCommands(), eegCommands(), xdfCommands(),
                      visionLocate(), visionRenderScene(), decodeR2(), decodeTrain(), decodeReplay(), decodeEvaluate(), simulateDataset(), sessionRun(), sessionRecover(), analysisP300(),
                      analysisReport(), analysisTiming(), lslCommands()};
  std::vector<std::string> args(argv, argv + argc);
  args[0] = "sabci-cli";
  try {
    return root.dispatch(args, "sabci-cli");
  } catch (const std::exception& e) {
    std::cerr << "sabci-cli: " << e.what() << "\n";
    return kRuntime;
  }
}
