#pragma once
// sabci-cli's command tree and argument parsing (the contract is ../shared/design/CLI.md).
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"

namespace sabci::cli {

// Exit statuses (CLI.md).
enum Exit : int { kOk = 0, kRuntime = 1, kUsage = 2, kRefused = 3, kVisionFailed = 4 };

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What an option's value must be; CLI11 checks it while parsing (a usage error, exit 2).
// kCount: an integer >= 0; kOrdinal: an integer >= 1 (a session, a fold count); kInput: a file or
// folder that exists (an input the command reads: missing is a usage error, exit 2, CLI.md).
enum class Check { kText, kNumber, kCount, kOrdinal, kInput };

struct Option {
  std::string name;        // without "--"
  std::string value_name;  // empty: a flag
  std::string help;
  Check check = Check::kText;
};

class Args {
 public:
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  bool json() const { return has("json"); }
  const std::string& path() const { return path_; }  // "sabci-cli eeg info": every message's prefix

 private:
  friend struct Command;
  std::string path_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

struct Command {
  std::string name;
  std::string summary;
  std::string usage;  // e.g. "X Y Z [--urdf F] [--json]"
  std::vector<Option> options;
  std::vector<Command> subcommands;
  std::function<int(const Args&)> run;
  int minPositional = 0;
  int maxPositional = 0;  // -1: any
  bool positionalInputs = false;  // the positionals are files or folders to read: each must exist

  // Dispatch: argv[0] is this command's name. Returns the exit status.
  int dispatch(const std::vector<std::string>& argv, const std::string& path) const;
  std::string help(const std::string& path) const;
};

double parseNumber(const std::string& text, const std::string& what);  // throws UsageError

// One rule for every command's failures (CLI.md): the message on stderr after the command's path
// ("sabci-cli train: ..."), and the exit status from what went wrong: bad or missing input (a file
// the user named, a value) 2, refused for safety or unreachable 3, anything else (a device, writing
// an output) 1.
int exitFor(const Error& e);
int fail(const Args& a, int status, const std::string& message);
inline int fail(const Args& a, const Error& e) { return fail(a, exitFor(e), e.message); }

// A long command's progress on one line of stderr, rewritten in place; ended by a newline when it
// goes. Only on a terminal and without --json or --quiet (wanted()).
class StatusLine {
 public:
  static bool wanted(const Args& a);
  StatusLine() = default;
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;
  ~StatusLine();
  void show(const std::string& text);

 private:
  bool shown_ = false;
};
// train's and evaluate's --filter: zero-phase (default) or causal (decode::PipelineOptions).
bool zeroPhaseFilter(const Args& a);
inline const Option kFilterOption{"filter", "zero-phase|causal",
                                  "band-pass of csp, fbcsp and the covariance pipelines (default zero-phase; paper: causal)"};
std::vector<double> parseList(const std::string& text, const std::string& what, std::size_t n);

// Command groups, one file each.
Command kinematicsIk();
Command kinematicsFk();
Command kinematicsWorkspace();
Command robotCommands();
Command eegCommands();
Command xdfCommands();
Command visionLocate();
Command visionRenderScene();
Command decodeR2();
Command decodeTrain();
Command decodeReplay();
Command decodeEvaluate();
Command simulateDataset();
Command sessionRun();
Command sessionRecover();
Command analysisP300();
Command analysisReport();
Command analysisTiming();
Command lslCommands();

}  // namespace sabci::cli
