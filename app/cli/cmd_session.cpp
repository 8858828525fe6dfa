// sabci-cli run | recover (CLI.md, "EEG, training, sessions").
#include <algorithm>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <mutex>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli.hpp"
#include "interrupt_watcher.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/session/recover.hpp"
#include "sabci/study/run.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

// Uncued goal-selection runs with a real participant: the experimenter types the class the
// participant says they intended, after each decision and before the robot acts. The question
// is asked on its own thread: the run goes on reading, recording and decoding EEG meanwhile.
class PromptIntents final : public study::RunObserver {
 public:
  explicit PromptIntents(study::Run& run) : run_(run), thread_([this] { loop(); }) {}
  ~PromptIntents() override {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void onIntentRequested(int trial) override {
    {
      std::lock_guard lock(mutex_);
      asked_.push_back(trial);
    }
    cv_.notify_all();
  }

 private:
  // One line from stdin, polled so that the end of the run ends the wait; nullopt at EOF or end.
  std::optional<std::string> readLine() {
    std::string line;
    for (;;) {
      {
        std::lock_guard lock(mutex_);
        if (done_) return std::nullopt;
      }
      pollfd pfd{0, POLLIN, 0};
      if (::poll(&pfd, 1, 100) <= 0) continue;
      char ch = 0;
      const ssize_t n = ::read(0, &ch, 1);
      if (n <= 0) return line.empty() ? std::nullopt : std::optional<std::string>(line);
      if (ch == '\n') return line;
      if (line.size() < 256) line += ch;
    }
  }
  void loop() {
    for (;;) {
      int trial = 0;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return done_ || !asked_.empty(); });
        if (done_) return;
        trial = asked_.front();
        asked_.pop_front();
      }
      for (;;) {
        if (eof_) {
          run_.answerIntent(trial, std::nullopt);
          break;
        }
        std::cerr << "trial " << trial << ": the participant's intended class (LHIM, RHIM or REST): " << std::flush;
        const auto line = readLine();
        if (!line) {
          eof_ = true;
          continue;
        }
        std::string word;
        for (char ch : *line)
          if (!std::isspace(static_cast<unsigned char>(ch)))
            word += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
        if (const auto cls = parseMiClass(word)) {
          run_.answerIntent(trial, *cls);
          break;
        }
        std::cerr << "  '" << *line << "' is not LHIM, RHIM or REST\n";
      }
    }
  }
  study::Run& run_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<int> asked_;
  bool done_ = false, eof_ = false;
  std::thread thread_;
};

// On a terminal, a real-time run's progress on one line of stderr: each stimulus, what is left.
class ProgressLine final : public study::RunObserver {
 public:
  explicit ProgressLine(study::Run& run) : run_(run) {}
  void onEvent(const protocol::SessionEvent& e) override {
    if (e.type != EventType::kStimulus) return;
    const study::Progress p = run_.progress();
    const int left = static_cast<int>(p.remaining_s + 0.5);
    char text[96];
    std::snprintf(text, sizeof text, "run: stimulus %d of %d, %d:%02d left", e.trial, p.trials, left / 60, left % 60);
    line_.show(text);
  }

 private:
  study::Run& run_;
  StatusLine line_;
};

// The names of the YAML files in `dir` ("goal-cued, goal-uncued, ..."): what --protocol and
// --sim-profile know by name.
std::string yamlNames(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

int runRun(const Args& a) {
  study::RunConfig c;
  const std::string protocol = a.get("protocol", "");
  if (protocol.empty()) throw UsageError("--protocol P.yaml (or a protocol's name) is required");
  c.protocol_file = paths::resolve(protocol);
  if (!std::filesystem::exists(c.protocol_file)) {
    // A protocol by name: protocols/NAME.yaml
    const auto named = paths::protocolsDir() / (protocol + ".yaml");
    if (!std::filesystem::exists(named))
      throw UsageError("--protocol: " + protocol + ": neither a file nor a protocol's name (known: " +
                       yamlNames(paths::protocolsDir()) + ")");
    c.protocol_file = named;
  }
  if (const auto profile = a.get("sim-profile"); profile && !std::filesystem::exists(paths::resourcesDir() / "participants" / (*profile + ".yaml")))
    throw UsageError("--sim-profile: no simulated participant '" + *profile + "' (known: " +
                     yamlNames(paths::resourcesDir() / "participants") + ")");
  c.rig_file = a.get("rig") ? paths::resolve(*a.get("rig")) : paths::defaultRig();
  if (a.get("model")) c.model_file = *a.get("model");
  c.artefact_gate = !a.has("no-artefact-gate");
  c.freeze_adaptation = a.has("freeze-adaptation");
  c.root = *a.get("out");
  c.participant = *a.get("participant");
  // both whole numbers from 1, checked while parsing (Check::kOrdinal); no --run: the next free one
  const double session = a.number("session", 1), run = a.number("run", 0);
  c.session = static_cast<int>(session);
  c.run = static_cast<int>(run);
  const std::string speed = a.get("speed", "max");
  if (speed == "max")
    c.speed = study::Speed::kMax;
  else if (speed == "1")
    c.speed = study::Speed::kRealTime;
  else
    throw UsageError("--speed: max or 1");
  const double seed = a.number("seed", 1);
  if (seed < 0 || seed != static_cast<double>(static_cast<std::uint64_t>(seed)))
    throw UsageError("--seed: a whole number");
  c.seed = static_cast<std::uint64_t>(seed);
  c.sim_profile = a.get("sim-profile", "");
  c.lsl_markers = a.has("lsl-markers");
  c.lsl_eeg = a.has("lsl-eeg");

  c.answers_intents = true;
  auto opened = study::Run::open(c);
  if (!opened) return fail(a, opened.error());
  study::Run& the_run = **opened;
  Result<study::RunOutcome> out = makeError(ErrorCode::kAborted, "not run");
  {
    PromptIntents prompt(the_run);
    the_run.addObserver(&prompt);
    std::optional<ProgressLine> progress;
    if (c.speed == study::Speed::kRealTime && StatusLine::wanted(a)) {
      progress.emplace(the_run);
      the_run.addObserver(&*progress);
    }
    InterruptWatcher watcher(the_run, "run");
    out = the_run.start();
  }
  if (!out) return fail(a, out.error());
  const study::RunOutcome& o = *out;
  json perf = o.performance.defined() ? json(o.performance.percent()) : json(nullptr);
  if (a.json()) {
    std::cout << json{{"protocol", o.protocol},
                      {"bci", std::string(name(o.bci))},
                      {"run", o.run},
                      {"trials", o.trials},
                      {"aborted", o.aborted},
                      {"performance", perf},
                      {"performance_measure", o.performance.measure},
                      {"performance_hits", o.performance.hits},
                      {"performance_stimuli", o.performance.stimuli},
                      {"files",
                       {{"eeg", o.files.eeg.string()},
                        {"events", o.files.events.string()},
                        {"decisions", o.files.decisions.string()},
                        {"robot", o.files.robot.string()},
                        {"vision", o.files.vision.string()},
                        {"xdf", o.files.xdf.string()},
                        {"adapted_model", o.files.adapted_model.empty() ? json(nullptr) : json(o.files.adapted_model.string())},
                        {"timing", o.files.timing.empty() ? json(nullptr) : json(o.files.timing.string())}}},
                      {"virtual_s", o.virtual_s},
                      {"wall_s", o.wall_s}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("%s run %d: %s%d stimuli, %.1f s of session in %.2f s\n", o.protocol.c_str(), o.run,
                o.aborted ? "aborted, of " : "", o.trials, o.virtual_s, o.wall_s);
    if (o.performance.defined())
      std::printf("performance: %.1f %% (%d of %d; %s)\n", o.performance.percent(), o.performance.hits,
                  o.performance.stimuli, o.performance.measure.c_str());
    else
      std::printf("performance: not classified (train a model from this run: sabci-cli train)\n");
    std::printf("recorded: %s\n", o.files.eeg.c_str());
    if (!o.files.adapted_model.empty())
      std::printf("adapted model (run --model it to continue from where this run left): %s\n", o.files.adapted_model.c_str());
  }
  return o.aborted ? kRuntime : kOk;
}

int runRecover(const Args& a) {
  auto r = session::recoverSession(a.positional()[0]);
  if (!r) {
    return fail(a, r.error());
  }
  json rows = json::array();
  for (const auto& run : *r) {
    rows.push_back({{"eeg", run.eeg.string()},
                    {"records", run.records},
                    {"duration_s", run.records},
                    {"repaired", run.repaired},
                    {"bytes_cut", run.bytes_cut},
                    {"partial_rows_cut", run.partial_rows_cut},
                    {"xdf", run.xdf.string()},
                    {"xdf_bytes_cut", run.xdf_bytes_cut},
                    {"xdf_footers_added", run.xdf_footers_added}});
    if (!a.json())
      std::printf("%s: %s, %lld s of EEG%s\n", run.eeg.filename().c_str(), run.repaired ? "repaired" : "intact",
                  static_cast<long long>(run.records),
                  run.xdf_footers_added ? (", XDF finished (" + std::to_string(run.xdf_footers_added) + " stream footers)").c_str() : "");
  }
  if (a.json()) std::cout << json{{"runs", rows}}.dump(2) << "\n";
  return kOk;
}

}  // namespace

Command sessionRun() {
  Command c;
  c.name = "run";
  c.summary = "run one protocol (a run of a session) and record it";
  c.usage =
      "--protocol P.yaml [--rig R.yaml] --participant ID --session N [--run K] [--model M.json] [--no-artefact-gate] [--freeze-adaptation] [--speed max|1] "
      "[--seed S] [--sim-profile NAME] [--lsl-markers] [--lsl-eeg] --out ROOT [--quiet] [--json]";
  c.options = {{"protocol", "P.yaml", "protocol file (or the name of one in protocols/)"},
               {"rig", "R.yaml", "rig file (default: resources/rigs/sim.yaml)", Check::kInput},
               {"participant", "ID", "participant label, letters and digits (BIDS sub-<ID>)"},
               {"session", "N", "session number (BIDS ses-<N>, default 1)", Check::kOrdinal},
               {"run", "K", "run number (default: the next free one)", Check::kOrdinal},
               {"model", "M.json", "classifier model (sabci-cli train --out), for classified protocols", Check::kInput},
               {"no-artefact-gate", "", "decide on every epoch (the model's artefact gate rejects none; its EOG regression stays)"},
               {"freeze-adaptation", "", "an adaptive model (train --adaptive) decides as trained, without adapting"},
               {"speed", "max|1", "max: simulated time as fast as the CPU allows; 1: real time (default max)"},
               {"seed", "S", "seed of the stimulus order and the simulation (default 1)", Check::kCount},
               {"sim-profile", "NAME", "simulated participant: resources/participants/NAME.yaml"},
               {"lsl-markers", "", "publish the events (sabci-markers) and decisions (sabci-decisions) on LSL"},
               {"lsl-eeg", "", "also publish the EEG the session reads as the LSL stream sabci-eeg"},
               {"out", "ROOT", "BIDS dataset folder to record into"},
               {"quiet", "", "no progress line (a real-time run on a terminal shows one)"},
               {"json", "", "JSON output"}};
  c.run = [](const Args& a) {
    for (const char* required : {"protocol", "participant", "out"})
      if (!a.get(required)) throw UsageError(std::string("--") + required + " is required");
    return runRun(a);
  };
  return c;
}

Command sessionRecover() {
  Command c;
  c.name = "recover";
  c.summary = "repair the recordings of a session left by a crash";
  c.usage = "SESSION_DIR [--json]";
  c.options = {{"json", "", "JSON output"}};
  c.minPositional = c.maxPositional = 1;
  c.positionalInputs = true;
  c.run = runRecover;
  return c;
}

}  // namespace sabci::cli
