// sabci-cli simulate-dataset (CLI.md): a simulated dataset for evaluation at scale
// (study::SimulatedDataset): N participants with spread, S sessions of R training runs each.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "interrupt_watcher.hpp"
#include "sabci/study/simulated_dataset.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

int runSimulateDataset(const Args& a) {
  study::SimulatedDatasetConfig c;
  c.root = *a.get("out");
  c.participants = static_cast<int>(a.number("participants", 10));
  c.sessions = static_cast<int>(a.number("sessions", 1));
  c.runs = static_cast<int>(a.number("runs", 2));
  c.seed = static_cast<std::uint64_t>(a.number("seed", 1));
  c.base_profile = a.get("base-profile", "default");
  auto job = study::SimulatedDataset::open(c);
  if (!job) return fail(a, job.error());
  Result<study::SimulatedDatasetOutcome> out = makeError(ErrorCode::kAborted, "not run");
  {
    JobProgressLine progress(a, **job, "simulate-dataset", "runs");
    InterruptWatcher watcher(**job, "simulate-dataset");
    out = (*job)->start();
  }
  if (!out) return fail(a, out.error());
  if (a.json()) {
    json profiles = json::array();
    for (const auto& p : out->profile_files) profiles.push_back(p.string());
    std::cout << json{{"root", c.root.string()},       {"participants", out->participants}, {"sessions", out->sessions},
                      {"runs", out->runs},             {"subjects", out->subjects},         {"profiles", profiles},
                      {"aborted", out->aborted},       {"wall_s", out->wall_s}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("%s: %d participant(s), %d session(s), %d run(s) in %.1f s; profiles in %s\n", c.root.c_str(),
                out->participants, out->sessions, out->runs, out->wall_s,
                (c.root / "sourcedata" / "sabci-profiles").c_str());
  }
  return out->aborted ? fail(a, kRuntime, "interrupted") : kOk;
}

}  // namespace

Command simulateDataset() {
  Command c;
  c.name = "simulate-dataset";
  c.summary = "record a simulated dataset: N participants drawn with spread, S sessions of R training runs each (BIDS)";
  c.usage = "--participants N --sessions S --out ROOT [--runs R] [--seed S] [--base-profile NAME] [--quiet] [--json]";
  c.options = {{"participants", "N", "how many (1..1000)", Check::kOrdinal},
               {"sessions", "S", "sessions (days) each (1..20; from the second the cap sits elsewhere)", Check::kOrdinal},
               {"runs", "R", "training runs per session, 30 stimuli each (default 2)", Check::kOrdinal},
               {"out", "ROOT", "the dataset's folder (BIDS)"},
               {"seed", "S", "the draw (default 1: the same seed, the same dataset)", Check::kCount},
               {"base-profile", "NAME", "the profile the participants spread around (default: default)"},
               {"quiet", "", "no progress line"},
               {"json", "", "JSON output"}};
  c.run = [](const Args& a) {
    for (const char* required : {"participants", "sessions", "out"})
      if (!a.get(required)) throw UsageError(std::string("--") + required + " is required");
    return runSimulateDataset(a);
  };
  return c;
}

}  // namespace sabci::cli
