// sabci-cli r2 / train (CLI.md, "EEG, training, sessions").
#include <unistd.h>

#include <cmath>
#include <optional>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "interrupt_watcher.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/study/training.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/decode/classifier.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;
using namespace sabci::decode;

LoadedEpochs loadEpochs(const Args& a, const std::vector<std::string>& only_classes) {
  const auto w = parseList(a.get("window", "0.5,3.5"), "--window", 2);
  auto l = decode::loadEpochs(a.positional(), a.get("events", kDefaultEventMap), w[0], w[1], only_classes);
  if (!l) throw UsageError(l.error().message);
  return std::move(*l);
}

int runR2(const Args& a) {
  const auto classes = a.get("classes");
  if (!classes) throw UsageError("--classes A,B is required");
  const auto comma = classes->find(',');
  if (comma == std::string::npos) throw UsageError("--classes: expected two class names A,B");
  const std::string ca = classes->substr(0, comma), cb = classes->substr(comma + 1);
  const auto out = a.get("out");
  if (!out) throw UsageError("--out r2.csv is required");
  const LoadedEpochs l = loadEpochs(a, {ca, cb});
  const auto& e = l.epochs;
  const auto ia = std::find(e.classes.begin(), e.classes.end(), ca),
             ib = std::find(e.classes.begin(), e.classes.end(), cb);
  if (ia == e.classes.end() || ib == e.classes.end()) throw UsageError("--classes: no trials of " + ca + " or " + cb);
  R2Options o;
  o.laplacian = !a.has("no-laplacian");
  const R2Map m = r2Map(e, static_cast<int>(ia - e.classes.begin()), static_cast<int>(ib - e.classes.begin()), o);
  std::ofstream csv(*out);
  csv << "channel";
  for (double f : m.freqs_hz) csv << "," << f;
  csv << "\n";
  for (std::size_t c = 0; c < m.channels.size(); ++c) {
    csv << m.channels[c];
    for (Eigen::Index f = 0; f < m.r2.cols(); ++f) csv << "," << m.r2(static_cast<Eigen::Index>(c), f);
    csv << "\n";
  }
  if (!csv) return fail(a, kRuntime, "cannot write " + *out);
  if (const auto png = a.get("png")) {
    // channels x frequencies, the jet colour map of BCI2000's offline analysis, with the channel
    // names, a frequency axis and a colour bar
    const int cw = 8, ch = 12, left = 48, top = 24, bottom = 36, right = 70;
    const int nc = static_cast<int>(m.channels.size()), nf = static_cast<int>(m.freqs_hz.size());
    const double peak = std::max(1e-9, m.r2.maxCoeff());
    cv::Mat grey(nc * ch, nf * cw, CV_8UC1);
    for (int c = 0; c < nc; ++c)
      for (int f = 0; f < nf; ++f)
        grey(cv::Rect(f * cw, c * ch, cw, ch)).setTo(static_cast<int>(255 * m.r2(c, f) / peak));
    cv::Mat cells;
    cv::applyColorMap(grey, cells, cv::COLORMAP_JET);
    cv::Mat img(top + nc * ch + bottom, left + nf * cw + right, CV_8UC3, cv::Scalar(255, 255, 255));
    cells.copyTo(img(cv::Rect(left, top, nf * cw, nc * ch)));
    const auto font = cv::FONT_HERSHEY_SIMPLEX;
    const cv::Scalar ink(30, 30, 30);
    cv::putText(img, "r2 " + ca + " vs " + cb + " (" + std::to_string(e.size()) + " trials)", {left, 16}, font, 0.45,
                ink, 1, cv::LINE_AA);
    for (int c = 0; c < nc; ++c)
      cv::putText(img, m.channels[static_cast<std::size_t>(c)], {2, top + c * ch + ch - 2}, font, 0.3, ink, 1,
                  cv::LINE_AA);
    for (int f = 0; f < nf; ++f) {
      const double hz = m.freqs_hz[static_cast<std::size_t>(f)];
      if (std::fmod(hz, 10.0) != 0.0) continue;
      const int x = left + f * cw + cw / 2;
      cv::line(img, {x, top + nc * ch}, {x, top + nc * ch + 4}, ink);
      cv::putText(img, std::to_string(static_cast<int>(hz)), {x - 6, top + nc * ch + 16}, font, 0.35, ink, 1,
                  cv::LINE_AA);
    }
    cv::putText(img, "Hz", {left + nf * cw / 2 - 6, top + nc * ch + 30}, font, 0.35, ink, 1, cv::LINE_AA);
    // colour bar 0 .. peak
    const int bx = left + nf * cw + 12, bh = nc * ch;
    for (int y = 0; y < bh; ++y) {
      cv::Mat one(1, 1, CV_8UC1, cv::Scalar(255 - 255 * y / std::max(1, bh - 1))), rgb;
      cv::applyColorMap(one, rgb, cv::COLORMAP_JET);
      cv::line(img, {bx, top + y}, {bx + 12, top + y}, cv::Scalar(rgb.at<cv::Vec3b>(0, 0)));
    }
    char label[32];
    std::snprintf(label, sizeof label, "%.2f", peak);
    cv::putText(img, label, {bx + 16, top + 8}, font, 0.35, ink, 1, cv::LINE_AA);
    cv::putText(img, "0", {bx + 16, top + bh}, font, 0.35, ink, 1, cv::LINE_AA);
    if (!cv::imwrite(*png, img)) {
      return fail(a, kRuntime, "cannot write " + *png);
    }
  }
  Eigen::Index bc = 0, bf = 0;
  const double best = m.r2.maxCoeff(&bc, &bf);
  std::fprintf(stderr, "r2 %s vs %s over %zu trials: max %.3f at %s %.0f Hz\n", ca.c_str(), cb.c_str(), e.size(), best,
               m.channels[static_cast<std::size_t>(bc)].c_str(), m.freqs_hz[static_cast<std::size_t>(bf)]);
  return kOk;
}

// On a terminal, the training's progress on one line of stderr: the fold, of how many.
class TrainingLine final : public study::TrainingObserver {
 public:
  void onProgress(const study::JobProgress& p) override {
    line_.show("train: " + p.step + " (" + std::to_string(p.done) + " of " + std::to_string(p.total) + " folds in all)");
  }

 private:
  StatusLine line_;
};

int runTrain(const Args& a) {
  // one pipeline, or candidates of which the best is kept (the paper: "the classifier with the
  // highest performance obtained at the last training session"): study::Training, as the console
  PipelineOptions base;
  base.zero_phase = zeroPhaseFilter(a);
  // --paper-setup: the paper's decoder as one named configuration (docs/paper.md): its
  // acquisition chain (l.254: 1-100 Hz, 60 Hz notch, on the continuous signal), its Table III
  // procedure and its sub-epochs as its OpenViBE design runs them online (l.261: a 2 s window
  // classified every 0.0625 s over the 4 s stimulus, 64 votes), over the whole stimulus
  const bool setup = a.has("paper-setup");
  if (setup && a.get("pipeline", "paper") != "paper") throw UsageError("--paper-setup is a configuration of --pipeline paper");
  const bool procedure = setup || a.has("paper-procedure");
  if (setup || a.has("paper-sub-epochs")) base.sub_epochs.anchor = SubEpochs::Anchor::kEnding;
  // Table III's features: per pair, or one set per session as the table lists them (the paper
  // set-up's reading, docs/paper.md)
  const std::string feature_set = a.get("feature-set", setup ? "per-session" : "per-pair");
  if (feature_set != "per-pair" && feature_set != "per-session")
    throw UsageError("--feature-set: expected per-pair or per-session, not '" + feature_set.substr(0, 40) + "'");
  if (a.has("feature-set") && !procedure) throw UsageError("--feature-set is an option of --paper-procedure or --paper-setup");
  if (feature_set == "per-session") base.paper_feature_set = PipelineOptions::FeatureSet::kPerSession;
  const std::string choice = a.get("pipeline", "paper");
  auto candidates = study::trainingCandidates(choice, base, procedure);
  if (!candidates) throw UsageError("--pipeline: " + candidates.error().message);
  if (procedure &&
      std::none_of(candidates->begin(), candidates->end(), [](const auto& c) { return c.pipeline == "paper"; }))
    throw UsageError("--paper-procedure is an option of --pipeline paper");
  study::TrainingConfig config;
  config.inputs = a.positional();
  if (const auto runs = a.get("runs")) {
    auto r = eeg::parseRunSelection(*runs);
    if (!r) throw UsageError("--runs: " + r.error().message);
    config.runs = *r;
  }
  config.events = a.get("events", kDefaultEventMap);
  const auto w = parseList(a.get("window", setup ? "0,4" : "0.5,3.5"), "--window", 2);
  config.window_start_s = w[0];
  config.acquisition.on = setup || a.has("acquisition");
  // the artefact gate: on, but not in the paper's set-up (the paper's decoder had none, l.254-261)
  config.artefact_gate = !setup && !a.has("no-artefact-gate");
  config.window_end_s = w[1];
  config.transfer = a.has("transfer");
  config.adaptive = a.has("adaptive");
  if (config.transfer && setup) throw UsageError("--transfer: the paper's set-up trains each session anew (its pipeline does not transfer)");
  config.candidates = *candidates;
  config.folds = static_cast<int>(a.number("cv", 5));
  config.repeats = static_cast<int>(a.number("repeats", 10));
  config.seed = static_cast<std::uint64_t>(a.number("seed", 0));
  const int folds = config.folds, repeats = config.repeats;
  if (folds < 2) throw UsageError("--cv must be at least 2");
  auto job = study::Training::open(config);
  if (!job) throw UsageError(job.error().message);
  Result<study::TrainingOutcome> outcome = makeError(ErrorCode::kAborted, "not run");
  {
    std::optional<TrainingLine> line;
    if (StatusLine::wanted(a)) {
      line.emplace();
      (*job)->addObserver(&*line);
    }
    InterruptWatcher watcher(**job, "train");
    outcome = (*job)->start();
  }
  if (!outcome) return fail(a, outcome.error());
  const auto& e = outcome->epochs->epochs;
  const std::vector<TrainedModel>& all = outcome->trained;
  std::vector<std::string> names;
  for (const auto& c : outcome->candidates) names.push_back(c.pipeline);
  const std::size_t best = outcome->best;
  const std::string pipeline = names[best];
  const TrainedModel& trained = all[best];
  const CvResult& cv = trained.cv;
  const json& model = trained.model;
  json features = json::array();
  for (const auto& [pair, pair_features] : trained.features)
    for (const auto& f : pair_features)
      features.push_back({{"channel", e.channels[f.channel]}, {"band_hz", {f.lo_hz, f.hi_hz}}});
  if (const auto out = a.get("out")) {
    std::ofstream f(*out);
    f << model.dump(2) << "\n";
    if (!f) return fail(a, kRuntime, "cannot write " + *out);
  }
  std::vector<std::string> used;
  for (const auto& f : outcome->epochs->files) used.push_back(eeg::runLabel(f));
  json gate{{"on", e.gate.on}, {"trials_loaded", outcome->loaded}, {"trials_rejected", outcome->rejected.size()},
            {"rejected", outcome->rejected}};
  if (e.gate.eog) gate["eog_regression"] = e.gate.eog->eog;
  json summary{{"pipeline", pipeline},      {"n_trials", e.size()}, {"runs", used}, {"artefact_gate", gate},
                     {"classes", e.classes},      {"cv_accuracy", cv.mean_accuracy},
                     {"cv_sd", cv.sd_accuracy},   {"cv_folds", folds},
                     {"cv_auc", std::isfinite(cv.mean_auc) ? json(cv.mean_auc) : json(nullptr)},
                     {"run_accuracy", model["training_accuracy"]},
                     {"cv_repeats", repeats},     {"features", features},
                     {"confusion", cv.confusion}, {"model", a.get("out") ? json(*a.get("out")) : model}};
  json cands = json::array();
  for (std::size_t i = 0; i < all.size(); ++i)
    cands.push_back({{"pipeline", names[i]},
                     {"cv_accuracy", all[i].cv.mean_accuracy},
                     {"cv_sd", all[i].cv.sd_accuracy},
                     {"cv_auc", std::isfinite(all[i].cv.mean_auc) ? json(all[i].cv.mean_auc) : json(nullptr)},
                     {"run_accuracy", all[i].run_mean},
                     {"chosen", i == best}});
  if (all.size() > 1) summary["candidates"] = cands;
  if (a.json()) {
    std::cout << summary.dump(2) << "\n";
  } else {
    for (std::size_t i = 0; all.size() > 1 && i < all.size(); ++i)
      std::printf("%s %-8s CV accuracy %.3f ± %.3f\n", i == best ? "*" : " ", names[i].c_str(), all[i].cv.mean_accuracy,
                  all[i].cv.sd_accuracy);
    std::printf("%s: %zu trials (%s), %d x %d-fold CV accuracy %.3f ± %.3f", pipeline.c_str(), e.size(),
                json(e.classes).dump().c_str(), repeats, folds, cv.mean_accuracy, cv.sd_accuracy);
    if (std::isfinite(cv.mean_auc)) std::printf(", ROC-AUC %.3f ± %.3f", cv.mean_auc, cv.sd_auc);
    std::printf("; the paper's training accuracy (per recorded run, %zu runs) %.3f ± %.3f\n", trained.runs.size(),
                trained.run_mean, trained.run_sd);
    std::string list;
    for (const auto& r : used) list += (list.empty() ? "" : ", ") + r;
    std::printf("trained on %zu run%s: %s\n", used.size(), used.size() == 1 ? "" : "s", list.c_str());
    if (e.gate.on) {
      std::string eog = "no EOG channels";
      if (e.gate.eog) {
        eog = "EOG regressed out of the EEG:";
        for (const auto& c : e.gate.eog->eog) eog += " " + c;
      }
      std::printf("artefact gate: %zu of %zu trials rejected (potato); %s\n", outcome->rejected.size(), outcome->loaded,
                  eog.c_str());
    } else {
      std::printf("artefact gate: off (every channel a possible feature, no trial rejected)\n");
    }
    if (const auto out = a.get("out")) std::printf("model written to %s\n", out->c_str());
  }
  return kOk;
}

}  // namespace

Command decodeR2() {
  Command c;
  c.name = "r2";
  c.summary = "r² map (channels x 1-70 Hz) of two classes, as BCI2000's offline analysis";
  c.usage = "INPUT... --classes A,B [--events MAP] [--window T0,T1] --out r2.csv [--png r2.png]";
  c.options = {{"classes", "A,B", "the two classes"},
               {"events", "MAP", "event label -> class, e.g. T1=LHIM,T2=RHIM or 769=LHIM,770=RHIM"},
               {"window", "T0,T1", "seconds after the cue (default 0.5,3.5)"},
               {"out", "r2.csv", "CSV: channel, then one column per frequency"},
               {"png", "r2.png", "heat map"},
               {"no-laplacian", "", "no spatial filter"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runR2;
  return c;
}

Command decodeTrain() {
  Command c;
  c.name = "train";
  c.summary = "train and cross-validate a decoder (paper, csp, fbcsp, riemann, ts-lr, ts-en, acm, mdm)";
  c.usage =
      "INPUT... --pipeline NAME [--runs training] [--events MAP] [--window T0,T1] [--cv 5 --repeats 10 --seed 0] [--paper-procedure | --paper-setup] [--feature-set per-pair|per-session] [--transfer] [--adaptive] [--no-artefact-gate] [--filter zero-phase|causal] [--out model.json] "
      "[--json]";
  c.options = {{"pipeline", "NAME", "paper | csp | fbcsp | riemann | ts-lr | ts-en | acm | mdm (default paper); a,b,...: the best by CV accuracy; best: every pipeline but acm (paper with the Table III procedure), as the console's \"best of all\""},
               {"quiet", "", "no progress line (on a terminal one is shown)"},
               {"runs", "LIST", "of a session folder: the runs to train on, tasks or task_run-N, comma-separated, or all (default training)"},
               {"events", "MAP", "event label -> class"},
               {"window", "T0,T1", "seconds after the cue (default 0.5,3.5)"},
               {"cv", "K", "folds (default 5)", Check::kCount},
               {"repeats", "N", "repeats of the k-fold split (default 10)", Check::kOrdinal},
               {"seed", "S", "seed of the splits (default 0)", Check::kCount},
               {"paper-sub-epochs", "", "the paper's 64 sub-epochs ending every 62.5 ms in the epoch"},
               {"paper-setup", "", "paper: the paper's decoder set-up (its 1-100 Hz + 60 Hz notch acquisition chain, Table III procedure with one feature set per session, 64 sub-epochs ending every 62.5 ms over the 0-4 s stimulus)"},
               {"acquisition", "", "the paper's acquisition chain (1-100 Hz 4th-order Butterworth, 60 Hz notch) on the continuous signal before the epochs are cut; online too"},
               {"paper-procedure", "", "paper: Table III's selection (3-5 features, 2/4/6 Hz bands in 7-29 Hz, Laplacian after)"},
               {"adaptive", "", "co-adaptive decoding (docs/decoding.md): during a run each pair's bias follows the participant (supervised in cued runs, unsupervised in uncued), capped, every change logged; run/decode --freeze-adaptation freeze it"},
               {"transfer", "", "each INPUT a session, re-centred by its own reference (docs/decoding.md, \"Fewer training runs\"): the model re-centres each new session's stream and decides from its first trial; not for --pipeline paper"},
               {"no-artefact-gate", "", "no artefact gate (docs/decoding.md): every channel, EOG too, may be a feature; no EOG regression; no trial rejected (the paper's set-up has none)"},
               {"feature-set", "per-pair|per-session", "with --paper-procedure: 3-5 features for each pair from its own r² map (default), or one set of 3-5 per session for the three pairs, as Table III lists them (the default of --paper-setup)"},
               kFilterOption,
               {"out", "model.json", "write the model trained on all trials"},
               {"json", "", "JSON output"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runTrain;
  return c;
}

}  // namespace sabci::cli
