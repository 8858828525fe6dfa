// sabci-cli decode (CLI.md, "EEG, training, sessions"): recordings replayed through the online
// decoder, the code a live session runs (decode/replay): per epoch the decision and each
// pairwise classifier's votes. A recorded run's beh/_beh.tsv comes out again from its XDF (the
// samples the decoder saw) or its BDF+ (those samples to 1/32 µV).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "sabci/decode/replay.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

int runDecode(const Args& a) {
  const auto model_file = a.get("model");
  if (!model_file) throw UsageError("--model M.json is required");
  auto model = decode::loadModel(*model_file);
  if (!model) throw UsageError(model.error().message);
  // --no-artefact-gate: no epoch rejected (the model's EOG regression stays: its classifier was
  // trained on the regressed signal)
  if (a.has("no-artefact-gate")) model->layout.gate.potato.reset();
  if (a.has("freeze-adaptation")) model->adaptation.on = false;  // the model as trained
  // sabci's own cues (uncued runs' IMAGINE among them) besides the usual codes
  auto map = decode::parseEventMap(a.get("events", std::string(decode::kDefaultEventMap) + ",IMAGINE=IMAGINE,stimulus:IMAGINE=IMAGINE"));
  if (!map) throw UsageError(map.error().message);
  const double epoch_s = a.number("epoch", 4.0);
  if (!(epoch_s > 0 && epoch_s <= 300)) throw UsageError("--epoch: seconds in (0, 300]");
  auto files = eeg::expandInputs(a.positional());
  if (!files) throw UsageError(files.error().message);
  json epochs = json::array();
  for (const auto& f : *files) {
    auto rec = eeg::loadRecording(f);
    if (!rec) return fail(a, rec.error());
    auto decoder = decode::OnlineDecoder::fromModel(*model, rec->info.labels, rec->info.sampling_rate_hz);
    if (!decoder) throw UsageError(*model_file + ": " + decoder.error().message);
    auto out = decode::replay(*rec, std::move(*decoder), *map, epoch_s);
    if (!out) throw UsageError(out.error().message);
    for (const auto& e : *out) {
      json pairs = json::array();
      for (const auto& p : e.decision.pairs)
        if (e.decision.rejected.empty())
        pairs.push_back({{"classes", {std::string(name(p.a)), std::string(name(p.b))}},
                         {"winner", std::string(name(p.winner))},
                         {"votes", {{std::string(name(p.a)), p.sub_epochs - p.votes_b}, {std::string(name(p.b)), p.votes_b}}}});
      epochs.push_back({{"file", f.string()},
                        {"trial", e.trial},
                        {"onset", e.onset_s},
                        {"cue", std::string(name(e.cue))},
                        {"decision", std::string(name(e.decision.decision))},
                        {"pairs", pairs},
                        {"rejected", e.decision.rejected.empty() ? json(nullptr) : json(e.decision.rejected)},
                        {"adapted", e.decision.adapted.empty() ? json(nullptr) : json(e.decision.adapted)}});
      if (!a.json())
        std::printf("%s trial %d at %.3f s: cue %s -> %s%s\n", f.filename().c_str(), e.trial, e.onset_s,
                    std::string(name(e.cue)).c_str(), std::string(name(e.decision.decision)).c_str(),
                    e.decision.rejected.empty() ? "" : (" (rejected: " + e.decision.rejected + ")").c_str());
    }
  }
  if (a.json()) std::cout << json{{"epochs", epochs}}.dump(2) << "\n";
  return kOk;
}

}  // namespace

Command decodeReplay() {
  Command c;
  c.name = "decode";
  c.summary = "replay recordings through the online decoder (the code a live session runs)";
  c.usage = "INPUT... --model M.json [--events MAP] [--epoch S] [--no-artefact-gate] [--freeze-adaptation] [--json]";
  c.options = {{"model", "M.json", "the model (sabci-cli train --out)", Check::kInput},
               {"events", "MAP", "event label -> cue (default: sabci's cues and the usual codes)"},
               {"epoch", "S", "epoch length where an event has no duration (default 4, the paper's)", Check::kNumber},
               {"no-artefact-gate", "", "reject no epoch (the model's potato off; its EOG regression stays)"},
               {"freeze-adaptation", "", "an adaptive model decides as trained, without adapting"},
               {"json", "", "JSON output"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runDecode;
  return c;
}

}  // namespace sabci::cli
