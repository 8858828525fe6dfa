// sabci-cli evaluate (CLI.md, "EEG, training, sessions"): pipelines compared as MOABB compares
// them, within session (decode/evaluation): a table, a plot, JSON.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>
#include <fstream>

#include "cli.hpp"
#include "interrupt_watcher.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/decode/evaluation.hpp"
#include "sabci/study/dataset_evaluation.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

// mean, SD, the number of folds and each fold's score (sessions, repeats, folds in order)
json figure(double mean, double sd, const std::vector<double>& folds) {
  if (!std::isfinite(mean)) return nullptr;
  return {{"mean", mean}, {"sd", sd}, {"folds", folds.size()}, {"per_fold", folds}};
}

// The plots' horizontal grid, 0-100 % every 20 %, labelled at the left; y: the value's row.
template <class Row>
void percentGrid(cv::Mat& img, int left, int right, const Row& y) {
  for (int k = 0; k <= 10; k += 2) {
    cv::line(img, {left, y(k / 10.0)}, {right, y(k / 10.0)}, cv::Scalar(225, 225, 225));
    cv::putText(img, std::to_string(k * 10) + "%", {8, y(k / 10.0) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  }
}

// Grouped bars (accuracy, ROC-AUC) per pipeline with ±SD whiskers, the chance level dashed.
// `what`: what the bars are (the folds of a session's CV, or a dataset's subjects).
bool plot(const std::vector<decode::PipelineEvaluation>& ev, double chance, const std::string& file,
          const std::string& what = "within-session CV", bool dots = false) {
  const int bar = 26, gap = 30, left = 56, top = 40, h = 260, bottom = 50;
  const int w = left + static_cast<int>(ev.size()) * (2 * bar + gap) + 20;
  cv::Mat img(top + h + bottom, std::max(w, 560), CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(30, 30, 30), acc(180, 110, 40), auc(60, 140, 230);
  auto y = [&](double v) { return top + h - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * h)); };
  percentGrid(img, left, img.cols - 10, y);
  for (int x = left; x < img.cols - 10; x += 10) cv::line(img, {x, y(chance)}, {x + 5, y(chance)}, ink);
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const int x0 = left + 10 + static_cast<int>(i) * (2 * bar + gap);
    const double m[2] = {ev[i].mean_accuracy, ev[i].mean_auc}, s[2] = {ev[i].sd_accuracy, ev[i].sd_auc};
    for (int k = 0; k < 2; ++k) {
      if (!std::isfinite(m[k])) continue;
      const int x = x0 + k * bar;
      cv::rectangle(img, {x, y(m[k])}, {x + bar - 4, y(0)}, k ? auc : acc, cv::FILLED);
      if (dots)  // each subject's figure, spread across the bar
        for (std::size_t j = 0; const double v : k ? ev[i].auc : ev[i].accuracy) {
          const int dx = static_cast<int>((j++ * 7) % static_cast<std::size_t>(bar - 8));
          if (std::isfinite(v)) cv::circle(img, {x + 2 + dx, y(v)}, 2, cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
        }
      const int c = x + (bar - 4) / 2;
      cv::line(img, {c, y(m[k] - s[k])}, {c, y(m[k] + s[k])}, ink);
      cv::line(img, {c - 4, y(m[k] + s[k])}, {c + 4, y(m[k] + s[k])}, ink);
      cv::line(img, {c - 4, y(m[k] - s[k])}, {c + 4, y(m[k] - s[k])}, ink);
    }
    cv::putText(img, ev[i].pipeline, {x0, top + h + 18}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(img, what + ": accuracy", {left, 18}, font, 0.45, acc, 1, cv::LINE_AA);
  cv::putText(img, dots ? "ROC-AUC (mean +- SD, dots: each)" : "ROC-AUC (mean +- SD over folds)", {left + 230, 18}, font, 0.45,
              auc, 1, cv::LINE_AA);
  cv::putText(img, "dashed: chance", {left, top + h + 40}, font, 0.35, ink, 1, cv::LINE_AA);
  return cv::imwrite(file, img);
}

// Accuracy against the number of calibration runs, one colour per pipeline: solid across sessions
// (cross-session or transfer), dashed the same test trials with a model of the k runs alone.
bool plotCalibration(const std::vector<decode::SessionsEvaluation>& ev, const std::string& kind, double chance,
                     const std::string& file) {
  const int left = 56, top = 40, w = 520, h = 260, bottom = 70;
  cv::Mat img(top + h + bottom, left + w + 150, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(30, 30, 30);
  const cv::Scalar colours[] = {{180, 110, 40}, {60, 140, 230}, {70, 160, 70}, {160, 60, 160}, {40, 40, 200}, {120, 120, 120}};
  int kmax = 1;
  for (const auto& e : ev)
    for (const auto& p : e.points) kmax = std::max(kmax, p.runs);
  auto x = [&](int k) { return left + 20 + static_cast<int>(std::lround(double(k) / kmax * (w - 40))); };
  auto y = [&](double v) { return top + h - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * h)); };
  percentGrid(img, left, left + w, y);
  for (int k = 0; k <= kmax; ++k) cv::putText(img, std::to_string(k), {x(k) - 4, top + h + 16}, font, 0.4, ink, 1, cv::LINE_AA);
  cv::putText(img, "training runs of the tested session", {left + 120, top + h + 36}, font, 0.4, ink, 1, cv::LINE_AA);
  for (int px = left; px < left + w; px += 6) cv::circle(img, {px, y(chance)}, 1, cv::Scalar(120, 120, 120), cv::FILLED);
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const cv::Scalar c = colours[i % 6];
    cv::Point last(-1, -1), last_fresh(-1, -1);
    for (const auto& p : ev[i].points) {
      const cv::Point at(x(p.runs), y(p.across.mean_accuracy));
      if (last.x >= 0) cv::line(img, last, at, c, 2, cv::LINE_AA);
      cv::circle(img, at, 4, c, cv::FILLED, cv::LINE_AA);
      last = at;
      if (!p.fresh) continue;
      const cv::Point f(x(p.runs), y(p.fresh->mean_accuracy));
      if (last_fresh.x >= 0) {  // dashed
        const double len = cv::norm(f - last_fresh);
        for (double d = 0; d < len; d += 10) {
          const double e = std::min(len, d + 5);
          cv::line(img, last_fresh + (f - last_fresh) * (d / len), last_fresh + (f - last_fresh) * (e / len), c, 2, cv::LINE_AA);
        }
      }
      cv::circle(img, f, 3, c, 1, cv::LINE_AA);
      last_fresh = f;
    }
    cv::line(img, {left + w + 12, top + 10 + 20 * static_cast<int>(i)}, {left + w + 32, top + 10 + 20 * static_cast<int>(i)}, c, 2);
    cv::putText(img, ev[i].pipeline, {left + w + 38, top + 14 + 20 * static_cast<int>(i)}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(img, kind + ": accuracy on each session's later runs (mean over sessions)", {left, 18}, font, 0.42, ink, 1,
              cv::LINE_AA);
  cv::putText(img, "solid: " + kind + "; dashed, open dots: a model of the k runs alone; grey dots: chance",
              {left, top + h + 58}, font, 0.35, ink, 1, cv::LINE_AA);
  return cv::imwrite(file, img);
}

// The sessions of one evaluation as the JSON of within-session's pipelines entry.
json sessionList(const decode::PipelineEvaluation& e, const std::vector<decode::EvaluationSession>& sessions,
                 const std::vector<std::size_t>& tested) {
  json s = json::array();
  for (std::size_t i = 0; i < e.sessions.size(); ++i)
    s.push_back({{"session", sessions[tested[i]].name},
                 {"n_trials", sessions[tested[i]].epochs.size()},
                 {"accuracy", e.sessions[i].mean_accuracy},
                 {"roc_auc", std::isfinite(e.sessions[i].mean_auc) ? json(e.sessions[i].mean_auc) : json(nullptr)}});
  return s;
}
json scores(const decode::PipelineEvaluation& e, const std::vector<decode::EvaluationSession>& sessions,
            const std::vector<std::size_t>& tested) {
  return {{"accuracy", figure(e.mean_accuracy, e.sd_accuracy, e.accuracy)},
          {"roc_auc", figure(e.mean_auc, e.sd_auc, e.auc)},
          {"sessions", sessionList(e, sessions, tested)}};
}
std::vector<std::size_t> allOf(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

// --jobs N, by default every core of the machine (the numbers are the same for any N)
int jobsOf(const Args& a) {
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = static_cast<int>(a.number("jobs", cores));
  if (jobs < 1 || jobs > 256) throw UsageError("--jobs: expected 1..256 threads");
  return jobs;
}

// A merged dataset table (study::mergeSubjectResults) as evaluate's plot draws it: per pipeline
// the subjects' accuracies and ROC-AUCs, mean ± SD across subjects.
std::vector<decode::PipelineEvaluation> mergedEvaluations(const json& merged) {
  std::vector<decode::PipelineEvaluation> ev;
  for (const auto& [name, p] : merged.at("pipelines").items()) {
    decode::PipelineEvaluation e;
    e.pipeline = name;
    auto read = [](const json& f, double& mean, double& sd, std::vector<double>& v) {
      mean = f.at("mean").is_number() ? f["mean"].get<double>() : std::nan("");
      sd = f.at("sd").is_number() ? f["sd"].get<double>() : std::nan("");
      for (const auto& x : f.at("per_subject")) v.push_back(x.is_number() ? x.get<double>() : std::nan(""));
    };
    read(p.at("accuracy"), e.mean_accuracy, e.sd_accuracy, e.accuracy);
    read(p.at("roc_auc"), e.mean_auc, e.sd_auc, e.auc);
    ev.push_back(std::move(e));
  }
  return ev;
}

// The table of a dataset's evaluation (evaluate DATASET_DIR, evaluate merge): text, --json, --png.
int showMerged(const Args& a, json merged, const std::string& heading, double chance) {
  const auto ev = mergedEvaluations(merged);
  if (const auto png = a.get("png"); png && !plot(ev, chance, *png, "subjects", true))
    return fail(a, kRuntime, "cannot write " + *png);
  if (a.json()) {
    std::cout << merged.dump(2) << "\n";
    return kOk;
  }
  std::printf("%s\n", heading.c_str());
  std::printf("%-10s %-17s %-17s %s\n", "pipeline", "accuracy", "ROC-AUC", "subjects");
  for (const auto& e : ev) {
    char acc[32] = "-", auc[32] = "-";
    if (std::isfinite(e.mean_accuracy)) std::snprintf(acc, sizeof acc, "%.3f ± %.3f", e.mean_accuracy, e.sd_accuracy);
    if (std::isfinite(e.mean_auc)) std::snprintf(auc, sizeof auc, "%.3f ± %.3f", e.mean_auc, e.sd_auc);
    std::printf("%-10s %-17s %-17s %zu\n", e.pipeline.c_str(), acc, auc, e.accuracy.size());
  }
  return kOk;
}

std::string settingsText(const json& s) {
  std::string t = s.value("kind", "?");
  if (s.contains("folds"))
    t += ", " + std::to_string(s["folds"].get<int>()) + "-fold stratified CV x " + std::to_string(s["repeats"].get<int>());
  if (s.contains("calibration_runs")) t += ", calibration runs " + s["calibration_runs"].dump();
  return t;
}

// evaluate DATASET_DIR: every subject of the folder (study::DatasetEvaluation), or its Slurm array.
int runDataset(const Args& a, study::DatasetEvaluationConfig c, double chance) {
  if (const auto list = a.get("subject")) {
    std::stringstream ss(*list);
    for (std::string one; std::getline(ss, one, ',');) {
      if (one.rfind("sub-", 0) == 0) one = one.substr(4);
      if (!one.empty()) c.subjects.push_back(one);
    }
  }
  c.results = a.get("results") ? std::filesystem::path(*a.get("results"))
                               : c.root / "derivatives" / "sabci-evaluation" / study::datasetProtocolName(c.protocol);
  auto job = study::DatasetEvaluation::open(c);
  if (!job) return fail(a, job.error());
  if (const auto dir = a.get("slurm")) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(*dir) / "logs", ec);
    const auto file = std::filesystem::path(*dir) / "evaluate.sbatch";
    {
      std::ofstream f(file);
      f << study::slurmArrayScript(c, (*job)->subjects(), paths::executable(), *dir);
      if (!f) return fail(a, kRuntime, "cannot write " + file.string());
    }
    std::filesystem::permissions(file, std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec,
                                 std::filesystem::perm_options::add, ec);
    if (a.json()) {
      std::cout << json{{"script", file.string()}, {"tasks", (*job)->subjects().size()}, {"subjects", (*job)->subjects()},
                        {"results", c.results.string()}}
                       .dump(2)
                << "\n";
    } else {
      std::printf("%s: a job array of %zu tasks (one per subject), results to %s\n  sbatch %s\n  sabci-cli evaluate merge %s/sub-*.json\n",
                  file.c_str(), (*job)->subjects().size(), c.results.c_str(), file.c_str(), c.results.c_str());
    }
    return kOk;
  }
  Result<study::DatasetEvaluationOutcome> out = makeError(ErrorCode::kAborted, "not run");
  {
    JobProgressLine progress(a, **job, "evaluate", "subjects");
    InterruptWatcher watcher(**job, "evaluate");
    out = (*job)->start();
  }
  if (!out) return fail(a, out.error());
  std::vector<std::filesystem::path> files = out->written;
  files.insert(files.end(), out->resumed.begin(), out->resumed.end());
  if (files.empty()) return fail(a, kRuntime, "no subject evaluated: " + (out->failed.empty() ? std::string("aborted") : out->failed.front()));
  auto merged = study::mergeSubjectResults(files);
  if (!merged) return fail(a, merged.error());
  (*merged)["results"] = c.results.string();
  (*merged)["evaluated"] = out->written.size();
  (*merged)["resumed"] = out->resumed.size();
  (*merged)["failed"] = out->failed;
  (*merged)["aborted"] = out->aborted;
  (*merged)["wall_s"] = out->wall_s;
  (*merged)["jobs"] = c.jobs;
  char head[256];
  std::snprintf(head, sizeof head, "%s, %zu subject(s) (%zu evaluated, %zu resumed) in %.1f s on %d thread(s); per subject in %s",
                settingsText((*merged)["evaluation"]).c_str(), files.size(), out->written.size(), out->resumed.size(), out->wall_s,
                c.jobs, c.results.c_str());
  const int shown = showMerged(a, *merged, head, chance);
  if (shown != kOk) return shown;
  if (out->aborted) return fail(a, kRuntime, "interrupted: run it again to evaluate the remaining subjects");
  if (!out->failed.empty()) return fail(a, kRuntime, std::to_string(out->failed.size()) + " subject(s) failed: " + out->failed.front());
  return kOk;
}

int runMerge(const Args& a) {
  std::vector<std::filesystem::path> files(a.positional().begin(), a.positional().end());
  auto merged = study::mergeSubjectResults(files);
  if (!merged) return fail(a, merged.error());
  return showMerged(a, *merged, settingsText((*merged)["evaluation"]) + ", " + std::to_string(files.size()) + " subject(s)", 0.5);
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
  const std::string protocol = a.get("protocol", "within-session");
  if (protocol != "within-session" && protocol != "cross-session" && protocol != "transfer")
    throw UsageError("--protocol: '" + protocol + "' is not within-session, cross-session or transfer");
  std::vector<int> calibration{0};
  if (const auto k = a.get("calibration-runs")) {
    if (protocol == "within-session") throw UsageError("--calibration-runs is for --protocol cross-session or transfer");
    calibration.clear();
    std::stringstream ks(*k);
    for (std::string one; std::getline(ks, one, ',');) {
      char* end = nullptr;
      const long v = std::strtol(one.c_str(), &end, 10);
      if (one.empty() || *end != '\0' || v < 0 || v > 50) throw UsageError("--calibration-runs: '" + one + "' is not a run count 0..50");
      if (std::find(calibration.begin(), calibration.end(), static_cast<int>(v)) == calibration.end())
        calibration.push_back(static_cast<int>(v));
    }
    if (calibration.empty()) throw UsageError("--calibration-runs: expected K,K,...");
  }
  const bool gate = !a.has("no-artefact-gate");
  if (a.positional().size() == 1 && study::isDatasetRoot(a.positional()[0])) {
    study::DatasetEvaluationConfig c;
    c.root = a.positional()[0];
    c.pipelines = pipelines;
    c.events = *events;
    c.t0_s = w[0];
    c.t1_s = w[1];
    c.folds = folds;
    c.repeats = repeats;
    c.seed = static_cast<std::uint64_t>(a.number("seed", 0));
    c.protocol = protocol == "transfer" ? study::DatasetProtocol::kTransfer
                 : protocol == "cross-session" ? study::DatasetProtocol::kCrossSession
                                               : study::DatasetProtocol::kWithinSession;
    c.calibration_runs = calibration;
    c.earlier_only = a.get("train-on", "others") == "earlier";
    c.artefact_gate = gate;
    c.zero_phase = zeroPhaseFilter(a);
    c.jobs = jobsOf(a);
    // the chance level of the plot: sabci's three classes unless the map names two
    return runDataset(a, c, events->find("REST") == std::string::npos ? 0.5 : 1.0 / 3);
  }
  for (const char* o : {"slurm", "results", "subject"})
    if (a.has(o)) throw UsageError(std::string("--") + o + " is for a dataset folder (DATASET_DIR with sub-*/)");
  // each INPUT is a session; FILE+FILE joins the runs of one session
  std::vector<decode::EvaluationSession> sessions;
  // the artefact gate, as train applies it (docs/decoding.md): EEG channels only, the EOG
  // regression, the potato's rejected trials left out of each session before its folds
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
  options.jobs = jobsOf(a);
  std::optional<StatusLine> line;  // the folds, as train shows them (a terminal, no --json or --quiet)
  if (StatusLine::wanted(a)) line.emplace();
  std::size_t classes = 0;
  for (const auto& s : sessions) classes = std::max(classes, s.epochs.classes.size());
  const double chance = 1.0 / static_cast<double>(std::max<std::size_t>(classes, 1));
  if (protocol != "within-session") {
    decode::AcrossSessions how;
    how.protocol = protocol == "transfer" ? decode::SessionProtocol::kTransfer : decode::SessionProtocol::kCrossSession;
    how.calibration_runs = calibration;
    const std::string train_on = a.get("train-on", "others");
    if (train_on != "others" && train_on != "earlier") throw UsageError("--train-on: '" + train_on + "' is not others or earlier");
    how.earlier_only = train_on == "earlier";
    how.procrustes = a.has("procrustes");
    if (how.procrustes && protocol != "transfer") throw UsageError("--procrustes is an option of --protocol transfer");
    how.recentring.rest_s = std::min(how.recentring.rest_s, decode::kMarginBefore_s - w[0]);
    if (!(how.recentring.rest_s > 0)) throw UsageError("--window: transfer needs rest before the cue (the window's start at or after -2 s)");
    const auto ev = decode::evaluateAcrossSessions(
        sessions, pipelines, how,
        [&](int done, int total) {
          if (line) line->show("evaluate: " + std::to_string(done) + " of " + std::to_string(total) + " tested sessions");
        },
        options);
    line.reset();
    if (!ev) return fail(a, kUsage, ev.error().message);
    if (const auto png = a.get("png"); png && !plotCalibration(*ev, protocol, chance, *png))
      return fail(a, kRuntime, "cannot write " + *png);
    if (a.json()) {
      json per = json::object();
      for (const auto& e : *ev) {
        json points = json::array();
        for (const auto& p : e.points) {
          json one = scores(p.across, sessions, e.tested);
          one["runs"] = p.runs;
          one["fresh"] = p.fresh ? scores(*p.fresh, sessions, e.tested) : json(nullptr);
          points.push_back(std::move(one));
        }
        json entry = scores(e.points.front().across, sessions, e.tested);
        entry["calibration_runs"] = std::move(points);
        per[e.pipeline] = std::move(entry);
      }
      decode::Recentring r = how.recentring;
      r.on = how.protocol == decode::SessionProtocol::kTransfer;
      const int most = *std::max_element(calibration.begin(), calibration.end());
      json out = json::object();
      out["pipelines"] = per;
      out["evaluation"] = {{"kind", protocol},
                           {"calibration_runs", calibration},
                           {"train_on", how.earlier_only ? "earlier sessions" : "the other sessions"},
                           {"tested_runs", "each session's runs after its first " + std::to_string(most)},
                           {"window_s", w},
                           {"filter", a.get("filter", "zero-phase")},
                           {"transfer", decode::recentringJson(r)},
                           {"procrustes", how.procrustes},
                           {"artefact_gate", {{"on", gate}, {"sessions", rejected}}}};
      std::cout << out.dump(2) << "\n";
      return kOk;
    }
    std::printf("%s, %zu sessions (trained on %s), each tested on its runs after the first %d\n", protocol.c_str(),
                sessions.size(), how.earlier_only ? "the earlier ones" : "the others",
                *std::max_element(calibration.begin(), calibration.end()));
    std::printf("%-10s %-5s %-17s %-17s %s\n", "pipeline", "runs", "accuracy", "ROC-AUC", "its runs alone");
    for (const auto& e : *ev)
      for (const auto& p : e.points) {
        char auc[32] = "-", fresh[32] = "-";
        if (std::isfinite(p.across.mean_auc)) std::snprintf(auc, sizeof auc, "%.3f ± %.3f", p.across.mean_auc, p.across.sd_auc);
        if (p.fresh) std::snprintf(fresh, sizeof fresh, "%.3f ± %.3f", p.fresh->mean_accuracy, p.fresh->sd_accuracy);
        std::printf("%-10s %-5d %.3f ± %.3f     %-17s %s\n", e.pipeline.c_str(), p.runs, p.across.mean_accuracy,
                    p.across.sd_accuracy, auc, fresh);
      }
    return kOk;
  }
  const auto ev = decode::evaluateWithinSession(
      sessions, pipelines, folds, repeats, static_cast<std::uint64_t>(a.number("seed", 0)),
      [&](int done, int total) {
        if (line) line->show("evaluate: " + std::to_string(done) + " of " + std::to_string(total) + " folds");
      },
      options);
  line.reset();
  if (const auto png = a.get("png"); png && !plot(ev, chance, *png)) {
    return fail(a, kRuntime, "cannot write " + *png);
  }
  if (a.json()) {
    json out = json::object(), per = json::object();
    for (const auto& e : ev) per[e.pipeline] = scores(e, sessions, allOf(sessions.size()));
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
  c.summary = "compare pipelines as MOABB does: within-session k-fold CV or across sessions (with transfer), accuracy and ROC-AUC";
  c.usage = "INPUT...|DATASET_DIR [--events MAP] --pipelines a,b,... [--protocol within-session|cross-session|transfer] [--calibration-runs K,...] [--train-on others|earlier] [--procrustes] [--window T0,T1] [--cv 5 --repeats 1 --seed 0] [--jobs N] [--filter zero-phase|causal] [--no-artefact-gate] [--subject S,...] [--results DIR] [--slurm DIR] [--quiet] [--json] [--png OUT.png]";
  c.options = {{"events", "MAP", "event label -> class (default: sabci's cues and the usual codes, as train)"},
               {"pipelines", "a,b,...", "the pipelines to compare"},
               {"protocol", "P", "within-session (default: k-fold CV in each session), cross-session (train on the other sessions, test on each) or transfer (the same, every session re-centred)"},
               {"calibration-runs", "K,...", "cross-session, transfer: also train on the tested session's first K runs, for each K (default 0); every K tested on the runs after the largest"},
               {"procrustes", "", "transfer with K >= 1: also stretch and rotate the tested session onto the training ones by its K runs' labels (Riemannian Procrustes analysis)"},
               {"train-on", "others|earlier", "cross-session, transfer: the other sessions (default, MOABB's) or only those before the tested one (a new day)"},
               {"window", "T0,T1", "seconds after the cue (default 0.5,3.5)"},
               {"cv", "K", "folds per session (default 5, MOABB's)", Check::kCount},
               {"repeats", "N", "repeats of the k-fold split (default 1)", Check::kOrdinal},
               {"seed", "S", "seed of the splits (default 0: scikit-learn's random_state 0, 1, ... per repeat)", Check::kCount},
               {"jobs", "N", "threads (default: the machine's cores; the same numbers for any N): a dataset's subjects side by side, else the folds", Check::kOrdinal},
               {"subject", "S,...", "a dataset: only these subjects (a Slurm task's one)"},
               {"results", "DIR", "a dataset: the per-subject results (default DATASET_DIR/derivatives/sabci-evaluation/PROTOCOL); those there are not evaluated again"},
               {"slurm", "DIR", "a dataset: write DIR/evaluate.sbatch, a Slurm job array of one task per subject, instead of evaluating"},
               {"quiet", "", "no progress line"},
               kFilterOption,
               {"no-artefact-gate", "", "every channel, every trial (default: the gate as train applies it)"},
               {"json", "", "JSON output"},
               {"png", "OUT.png", "a bar plot of the scores"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runEvaluate;
  Command merge;
  merge.name = "merge";
  merge.summary = "join the per-subject results of a dataset's evaluation (--jobs or a Slurm array) into its table and plot";
  merge.usage = "RESULT.json... [--json] [--png OUT.png]";
  merge.options = {{"json", "", "JSON output"}, {"png", "OUT.png", "a bar plot of the subjects' mean ± SD"}};
  merge.minPositional = 1;
  merge.maxPositional = -1;
  merge.positionalInputs = true;
  merge.run = runMerge;
  c.subcommands = {merge};
  return c;
}

}  // namespace sabci::cli
