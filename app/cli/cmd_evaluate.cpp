// sabci-cli evaluate (CLI.md, "EEG, training, sessions"): pipelines compared as MOABB compares
// them, within session (decode/evaluation): a table, a plot, JSON.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cli.hpp"
#include "sabci/decode/evaluation.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

// mean, SD, the number of folds and each fold's score (sessions, repeats, folds in order)
json figure(double mean, double sd, const std::vector<double>& folds) {
  if (!std::isfinite(mean)) return nullptr;
  return {{"mean", mean}, {"sd", sd}, {"folds", folds.size()}, {"per_fold", folds}};
}

// Grouped bars (accuracy, ROC-AUC) per pipeline with ±SD whiskers, the chance level dashed.
bool plot(const std::vector<decode::PipelineEvaluation>& ev, double chance, const std::string& file) {
  const int bar = 26, gap = 30, left = 56, top = 40, h = 260, bottom = 50;
  const int w = left + static_cast<int>(ev.size()) * (2 * bar + gap) + 20;
  cv::Mat img(top + h + bottom, std::max(w, 360), CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(30, 30, 30), acc(180, 110, 40), auc(60, 140, 230), grid(225, 225, 225);
  auto y = [&](double v) { return top + h - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * h)); };
  for (int k = 0; k <= 10; k += 2) {
    cv::line(img, {left, y(k / 10.0)}, {img.cols - 10, y(k / 10.0)}, grid);
    cv::putText(img, std::to_string(k * 10) + "%", {8, y(k / 10.0) + 4}, font, 0.35, ink, 1, cv::LINE_AA);
  }
  for (int x = left; x < img.cols - 10; x += 10) cv::line(img, {x, y(chance)}, {x + 5, y(chance)}, ink);
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const int x0 = left + 10 + static_cast<int>(i) * (2 * bar + gap);
    const double m[2] = {ev[i].mean_accuracy, ev[i].mean_auc}, s[2] = {ev[i].sd_accuracy, ev[i].sd_auc};
    for (int k = 0; k < 2; ++k) {
      if (!std::isfinite(m[k])) continue;
      const int x = x0 + k * bar;
      cv::rectangle(img, {x, y(m[k])}, {x + bar - 4, y(0)}, k ? auc : acc, cv::FILLED);
      const int c = x + (bar - 4) / 2;
      cv::line(img, {c, y(m[k] - s[k])}, {c, y(m[k] + s[k])}, ink);
      cv::line(img, {c - 4, y(m[k] + s[k])}, {c + 4, y(m[k] + s[k])}, ink);
      cv::line(img, {c - 4, y(m[k] - s[k])}, {c + 4, y(m[k] - s[k])}, ink);
    }
    cv::putText(img, ev[i].pipeline, {x0, top + h + 18}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(img, "within-session CV: accuracy", {left, 18}, font, 0.45, acc, 1, cv::LINE_AA);
  cv::putText(img, "ROC-AUC (mean +- SD over folds)", {left + 230, 18}, font, 0.45, auc, 1, cv::LINE_AA);
  cv::putText(img, "dashed: chance", {left, top + h + 40}, font, 0.35, ink, 1, cv::LINE_AA);
  return cv::imwrite(file, img);
}

int runEvaluate(const Args& a) {
  // sabci's own recordings and the usual cue codes need no map (as train); others name theirs
  const std::optional<std::string> events = a.get("events", decode::kDefaultEventMap);
  const auto list = a.get("pipelines");
  if (!list) throw UsageError("--pipelines a,b,... is required");
  std::vector<std::string> pipelines;
  {
    std::stringstream ss(*list);
    for (std::string p; std::getline(ss, p, ',');) {
      if (!decode::makePipeline(p))
        throw UsageError("--pipelines: unknown '" + p + "' (" + decode::pipelineNamesText() + ")");
      pipelines.push_back(p);
    }
  }
  const auto w = parseList(a.get("window", "0.5,3.5"), "--window", 2);
  const int folds = static_cast<int>(a.number("cv", 5)), repeats = static_cast<int>(a.number("repeats", 1));
  if (folds < 2) throw UsageError("--cv must be at least 2");
  // each INPUT is a session; FILE+FILE joins the runs of one session
  std::vector<decode::EvaluationSession> sessions;
  // the artefact gate, as train applies it (docs/decoding.md): EEG channels only, the EOG
  // regression, the potato's rejected trials left out of each session before its folds
  const bool gate = !a.has("no-artefact-gate");
  json rejected = json::object();
  for (const auto& input : a.positional()) {
    std::vector<std::string> files;
    std::stringstream ss(input);
    for (std::string f; std::getline(ss, f, '+');) files.push_back(f);
    auto l = decode::loadEpochs(files, *events, w[0], w[1], {}, {}, {}, gate);
    if (!l) throw UsageError(l.error().message);
    const std::size_t loaded = l->epochs.size();
    rejected[input] = {{"trials_loaded", loaded}, {"trials_rejected", decode::rejectArtefacts(l->epochs).size()}};
    sessions.push_back({input, std::move(l->epochs)});
  }
  decode::PipelineOptions options;
  options.zero_phase = zeroPhaseFilter(a);
  std::optional<StatusLine> line;  // the folds, as train shows them (a terminal, no --json or --quiet)
  if (StatusLine::wanted(a)) line.emplace();
  const auto ev = decode::evaluateWithinSession(
      sessions, pipelines, folds, repeats, static_cast<std::uint64_t>(a.number("seed", 0)),
      [&](int done, int total) {
        if (line) line->show("evaluate: " + std::to_string(done) + " of " + std::to_string(total) + " folds");
      },
      options);
  line.reset();
  std::size_t classes = 0;
  for (const auto& s : sessions) classes = std::max(classes, s.epochs.classes.size());
  if (const auto png = a.get("png"); png && !plot(ev, 1.0 / static_cast<double>(std::max<std::size_t>(classes, 1)), *png)) {
    return fail(a, kRuntime, "cannot write " + *png);
  }
  if (a.json()) {
    json out = json::object(), per = json::object();
    for (const auto& e : ev) {
      json s = json::array();
      for (std::size_t i = 0; i < sessions.size(); ++i)
        s.push_back({{"session", sessions[i].name},
                     {"n_trials", sessions[i].epochs.size()},
                     {"accuracy", e.sessions[i].mean_accuracy},
                     {"roc_auc", std::isfinite(e.sessions[i].mean_auc) ? json(e.sessions[i].mean_auc) : json(nullptr)}});
      per[e.pipeline] = {{"accuracy", figure(e.mean_accuracy, e.sd_accuracy, e.accuracy)},
                         {"roc_auc", figure(e.mean_auc, e.sd_auc, e.auc)},
                         {"sessions", s}};
    }
    out["pipelines"] = per;
    out["evaluation"] = {{"kind", "within-session"}, {"folds", folds},     {"repeats", repeats},
                         {"window_s", w},            {"filter", a.get("filter", "zero-phase")},
                         {"artefact_gate", {{"on", gate}, {"sessions", rejected}}}};
    std::cout << out.dump(2) << "\n";
    return kOk;
  }
  std::printf("within-session, %d-fold stratified CV x %d, %zu session(s)\n", folds, repeats, sessions.size());
  std::printf("%-10s %-17s %-17s %s\n", "pipeline", "accuracy", "ROC-AUC", "folds");
  for (const auto& e : ev) {
    char auc[32] = "-";
    if (std::isfinite(e.mean_auc)) std::snprintf(auc, sizeof auc, "%.3f ± %.3f", e.mean_auc, e.sd_auc);
    std::printf("%-10s %.3f ± %.3f     %-17s %zu\n", e.pipeline.c_str(), e.mean_accuracy, e.sd_accuracy, auc,
                e.accuracy.size());
  }
  return kOk;
}

}  // namespace

Command decodeEvaluate() {
  Command c;
  c.name = "evaluate";
  c.summary = "compare pipelines as MOABB does: within-session k-fold CV, accuracy and ROC-AUC";
  c.usage = "INPUT... [--events MAP] --pipelines a,b,... [--window T0,T1] [--cv 5 --repeats 1 --seed 0] [--filter zero-phase|causal] [--no-artefact-gate] [--json] [--png OUT.png]";
  c.options = {{"events", "MAP", "event label -> class (default: sabci's cues and the usual codes, as train)"},
               {"pipelines", "a,b,...", "the pipelines to compare"},
               {"window", "T0,T1", "seconds after the cue (default 0.5,3.5)"},
               {"cv", "K", "folds per session (default 5, MOABB's)", Check::kCount},
               {"repeats", "N", "repeats of the k-fold split (default 1)", Check::kOrdinal},
               {"seed", "S", "seed of the splits (default 0: scikit-learn's random_state 0, 1, ... per repeat)", Check::kCount},
               kFilterOption,
               {"no-artefact-gate", "", "every channel, every trial (default: the gate as train applies it)"},
               {"json", "", "JSON output"},
               {"png", "OUT.png", "a bar plot of the scores"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runEvaluate;
  return c;
}

}  // namespace sabci::cli
