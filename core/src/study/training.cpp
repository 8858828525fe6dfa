#include "sabci/study/training.hpp"

#include <filesystem>
#include <map>
#include <sstream>

#include "sabci/common/log.hpp"

namespace sabci::study {

std::string TrainingCandidate::label() const {
  if (pipeline != "paper" || !options.paper_procedure) return pipeline;
  return options.paper_feature_set == decode::PipelineOptions::FeatureSet::kPerSession
             ? "paper (Table III procedure, one feature set per session)"
             : "paper (Table III procedure)";
}

Result<std::vector<TrainingCandidate>> trainingCandidates(const std::string& choice, const decode::PipelineOptions& base,
                                                          bool paper_procedure) {
  std::vector<TrainingCandidate> out;
  std::stringstream ss(choice);
  for (std::string name; std::getline(ss, name, ',');) {
    if (name == "best") {
      TrainingCandidate paper{"paper", base};
      paper.options.paper_procedure = true;
      paper.options.chosen_features.clear();
      out.push_back(paper);
      for (const auto& n : decode::pipelineNames())
        if (n != "paper" && n != "acm") out.push_back({n, base});
      continue;
    }
    if (!decode::makePipeline(name))
      return makeError(ErrorCode::kBadInput,
                       "unknown pipeline '" + name + "' (" + decode::pipelineNamesText() + ", or best)");
    TrainingCandidate c{name, base};
    if (name == "paper") c.options.paper_procedure = paper_procedure;
    out.push_back(c);
  }
  if (out.empty()) return makeError(ErrorCode::kBadInput, "no pipeline named");
  return out;
}

Result<std::unique_ptr<Training>> Training::open(const TrainingConfig& c) {
  if (c.folds < 2) return makeError(ErrorCode::kBadInput, "cross-validation needs at least 2 folds");
  if (c.repeats < 1) return makeError(ErrorCode::kBadInput, "cross-validation needs at least 1 repeat");
  if (c.candidates.empty()) return makeError(ErrorCode::kBadInput, "no pipeline to train");
  std::unique_ptr<Training> t(new Training(c));
  if (c.epochs) {
    t->epochs_ = c.epochs;
  } else {
    auto l = decode::loadEpochs(c.inputs, c.events, c.window_start_s, c.window_end_s, {}, c.runs, c.acquisition,
                                c.artefact_gate);
    if (!l) return l.error();
    t->epochs_ = std::make_shared<const decode::LoadedEpochs>(std::move(*l));
  }
  if (t->epochs_->epochs.size() == 0) return makeError(ErrorCode::kBadInput, "no trials in the inputs");
  t->loaded_ = t->epochs_->epochs.size();
  if (c.transfer) {  // each input a session, re-centred by its own reference (decode/recentre.hpp)
    for (const auto& cand : c.candidates)
      if (cand.pipeline == "paper")
        return makeError(ErrorCode::kBadInput, "the paper pipeline does not transfer by re-centering: its features are "
                                               "named electrodes' band powers (docs/decoding.md); train it on the session itself");
    decode::LoadedEpochs centred = *t->epochs_;
    decode::EpochSet& e = centred.epochs;
    decode::Recentring r;
    r.rest_s = std::min(r.rest_s, static_cast<double>(e.samplesBeforeCue()) / e.fs);
    if (!(r.rest_s > 0.1)) return makeError(ErrorCode::kBadInput, "transfer needs rest before the cue: the window starts too early");
    // each recording's input, found once per recording (its trials are many)
    std::vector<std::filesystem::path> inputs;
    for (const auto& in : c.inputs) inputs.push_back(std::filesystem::weakly_canonical(in));
    std::map<std::string, std::size_t> input_of;
    for (const auto& f : e.source) {
      if (input_of.count(f)) continue;
      const std::filesystem::path src = std::filesystem::weakly_canonical(f);
      for (std::size_t i = 0; i < inputs.size() && !input_of.count(f); ++i) {
        const auto rel = src.lexically_relative(inputs[i]);
        if (src == inputs[i] || (!rel.empty() && *rel.begin() != "..")) input_of[f] = i;
      }
      if (!input_of.count(f)) return makeError(ErrorCode::kBadInput, f + ": not in any input, so of no session to re-centre by");
    }
    std::vector<std::vector<std::size_t>> per_input(c.inputs.size());
    for (std::size_t k = 0; k < e.size(); ++k) per_input[input_of.at(e.source[k])].push_back(k);
    for (const auto& trials : per_input)
      if (!trials.empty()) decode::recentreSession(e, r, trials);
    t->sessions_ = 0;
    for (const auto& trials : per_input) t->sessions_ += trials.empty() ? 0 : 1;
    t->epochs_ = std::make_shared<const decode::LoadedEpochs>(std::move(centred));
  }
  // the gate's potato over the training trials: the rejected ones are left out (artefact_gate.hpp)
  if (t->epochs_->epochs.gate.on && !t->epochs_->epochs.gate.potato) {
    decode::LoadedEpochs gated = *t->epochs_;
    t->rejected_ = decode::rejectArtefacts(gated.epochs);
    const auto counts = gated.epochs.countPerClass();
    for (std::size_t k = 0; k < counts.size(); ++k)
      if (counts[k] < 2)
        return makeError(ErrorCode::kBadInput, "the artefact gate rejected " + std::to_string(t->rejected_.size()) + " of " +
                                                   std::to_string(t->loaded_) + " trials, leaving class " +
                                                   gated.epochs.classes[k] + " fewer than 2 (--no-artefact-gate to train on them)");
    t->epochs_ = std::make_shared<const decode::LoadedEpochs>(std::move(gated));
  }
  t->progress_.total = static_cast<int>(c.candidates.size()) * c.folds * c.repeats;
  t->progress_.step = "ready";
  return t;
}

void Training::addObserver(TrainingObserver* o) {
  if (!started_ && o) observers_.push_back(o);
}

JobProgress Training::jobProgress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

namespace {
struct Aborted {};  // thrown from the fold callback to end training; caught in start(), same thread
}  // namespace

Result<TrainingOutcome> Training::start() {
  if (started_) return makeError(ErrorCode::kRefused, "the training has already been started");
  started_ = true;
  TrainingOutcome out;
  out.epochs = epochs_;
  out.rejected = rejected_;
  out.loaded = loaded_;
  out.candidates = config_.candidates;
  const decode::EpochSet& e = epochs_->epochs;
  // what every model file says of where it came from, whichever front end trained it
  std::vector<std::string> runs;
  for (const auto& f : epochs_->files) runs.push_back(eeg::runLabel(f));
  nlohmann::json provenance{{"inputs", epochs_->files},
                            {"runs", runs},
                            {"events", config_.events},
                            {"window_s", {config_.window_start_s, config_.window_end_s}},
                            {"acquisition_chain", config_.acquisition.on},
                            {"artefact_gate", {{"on", e.gate.on}, {"trials_loaded", loaded_}, {"trials_rejected", rejected_.size()}}}};
  if (e.recentre.on)
    provenance["transfer"] = {{"recentre", true}, {"sessions", config_.inputs}, {"sessions_with_trials", sessions_}};
  const int per = config_.folds * config_.repeats;
  try {
    for (std::size_t i = 0; i < config_.candidates.size(); ++i) {
      if (aborted_) throw Aborted{};
      const TrainingCandidate& c = config_.candidates[i];
      auto fold = [&, i](int done, int total) {
        JobProgress p;
        {
          std::lock_guard lock(mutex_);
          progress_.done = static_cast<int>(i) * per + done;
          progress_.step = c.label() + ": fold " + std::to_string(done) + " of " + std::to_string(total);
          p = progress_;
        }
        for (auto* o : observers_) o->onProgress(p);
        if (aborted_) throw Aborted{};
      };
      {
        std::lock_guard lock(mutex_);
        progress_.step = c.label() + ": cross-validating";
      }
      nlohmann::json p = provenance;
      p["procedure"] = c.label();
      out.trained.push_back(decode::trainModel(e, c.pipeline, config_.folds, config_.repeats, config_.seed, c.options,
                                               std::move(p), fold, config_.adaptive));
    }
  } catch (const Aborted&) {
    std::lock_guard lock(mutex_);
    progress_.step = "aborted";
    return makeError(ErrorCode::kAborted, "training aborted");
  }
  out.best = decode::chooseBest(out.trained);
  std::lock_guard lock(mutex_);
  progress_.done = progress_.total;
  progress_.step = "done: " + out.candidates[out.best].label() + " kept";
  return out;
}

}  // namespace sabci::study
