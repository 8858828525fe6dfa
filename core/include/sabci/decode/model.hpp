#pragma once
// A model file, typed: what `sabci-cli train --out` and the console's Train write, and what a
// session, `sabci-cli decode`, the report and the training view read. One reader for all of
// them: every field is checked before anything is sized from it, and an error names the file and
// the field ("model.json:0: model: pairs[0].lda.w: expected a list of 4..4 entries").
//
// The file (model_version 3):
//   model_version, pipeline (pipelineNames()), classes, channels, sampling_rate_hz,
//   window_s [start, end] (relative to the cue), margin_s (signal before the window the filters
//   settle on), margin_after_s (signal after it a zero-phase filter reads; the decision waits for
//   it), pairs[] (each: classes [a, b] and the pipeline's own fields, "filter" causal | zero-phase),
//   vote, cv, provenance.
// Version 1 files (before margin_s) are read with the 2 s margin they were trained with, version
// 1 and 2 files with no margin after (their pipelines filtered causally).
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "sabci/common/result.hpp"
#include "sabci/decode/adaptation.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/epochs.hpp"

namespace sabci::decode {

struct Model {
  int version = kModelVersion;
  // The epochs the classifier was trained on: channels, rate, classes, window and margin (no
  // trials). Online, each cue's epoch is cut with exactly this shape.
  EpochSet layout;
  // Fitted; shared by copies of the model (it is not changed after loading).
  std::shared_ptr<const PairwiseClassifier> classifier;
  std::optional<CvResult> cv;  // the cross-validation train ran (fold accuracies are not kept)
  std::vector<RunAccuracy> training_runs;  // the paper's training accuracy, per recorded run
  nlohmann::json provenance;    // inputs, events, created, sabci_version, n_trials (null when absent)
  Adaptation adaptation;        // co-adaptive decoding (adaptation.hpp; "adaptation"), off when absent
  const std::string& pipeline() const { return classifier->pipelineName(); }
};

inline constexpr std::size_t kMaxModelChannels = 1024;
inline constexpr double kMaxEpoch_s = 60.0;

// kBadInput "model: FIELD: problem" for a model that cannot be run.
Result<Model> modelFromJson(const nlohmann::json& j);
// kBadInput "FILE:LINE: model: ..." (a file that is not JSON, or a field as above).
Result<Model> loadModel(const std::filesystem::path& file);
// The model as its file's JSON (a loaded model's file, less the fields sabci does not read).
nlohmann::json modelJson(const Model& m);
nlohmann::json cvJson(const CvResult& cv);  // the model file's "cv"
nlohmann::json trainingAccuracyJson(const std::vector<RunAccuracy>& runs);  // its "training_accuracy"

}  // namespace sabci::decode
