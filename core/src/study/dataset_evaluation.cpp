#include "sabci/study/dataset_evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "sabci/decode/artefact_gate.hpp"
#include "sabci/decode/evaluation.hpp"
#include "sabci/decode/pipeline.hpp"

namespace sabci::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool hasRecording(const fs::path& eeg) {
  std::error_code ec;
  if (!fs::is_directory(eeg, ec)) return false;
  for (const auto& e : fs::directory_iterator(eeg, ec)) {
    const std::string n = e.path().filename().string();
    if (n.ends_with("_eeg.bdf") || n.ends_with("_eeg.edf") || n.ends_with("_eeg.gdf")) return true;
  }
  return false;
}

std::vector<fs::path> sortedDirs(const fs::path& p, const std::string& prefix) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(p, ec))
    if (e.is_directory() && e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// mean and SD of the finite values (NaN when none; SD 0 for one)
std::pair<double, double> finiteMeanSd(const std::vector<double>& v) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  if (f.empty()) return {std::nan(""), std::nan("")};
  return decode::meanSd(f);
}

json figure(const std::vector<double>& values, const char* per) {
  const auto [m, sd] = finiteMeanSd(values);
  json list = json::array();
  for (double x : values) list.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return {{"mean", std::isfinite(m) ? json(m) : json(nullptr)}, {"sd", std::isfinite(sd) ? json(sd) : json(nullptr)}, {per, list}};
}

double number(const json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

}  // namespace

const char* datasetProtocolName(DatasetProtocol p) {
  switch (p) {
    case DatasetProtocol::kWithinSession: return "within-session";
    case DatasetProtocol::kCrossSession: return "cross-session";
    case DatasetProtocol::kTransfer: return "transfer";
  }
  return "?";
}

Result<std::vector<DatasetSession>> discoverDataset(const fs::path& root) {
  std::vector<DatasetSession> out;
  for (const auto& sub : sortedDirs(root, "sub-")) {
    const std::string subject = sub.filename().string().substr(4);
    if (hasRecording(sub / "eeg")) out.push_back({subject, "", sub});
    for (const auto& ses : sortedDirs(sub, "ses-"))
      if (hasRecording(ses / "eeg")) out.push_back({subject, ses.filename().string().substr(4), ses});
  }
  if (out.empty())
    return makeError(ErrorCode::kBadInput, root.string() + ": no sub-*/[ses-*/]eeg/ folder with a *_eeg.bdf, .edf or .gdf recording");
  return out;
}

bool isDatasetRoot(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_directory(p, ec) || sortedDirs(p, "sub-").empty()) return false;
  return fs::exists(p / "dataset_description.json", ec) || !hasRecording(p / "eeg");
}

json datasetEvaluationSettings(const DatasetEvaluationConfig& c) {
  json j = {{"kind", datasetProtocolName(c.protocol)},
            {"pipelines", c.pipelines},
            {"events", c.events},
            {"window_s", {c.t0_s, c.t1_s}},
            {"filter", c.zero_phase ? "zero-phase" : "causal"},
            {"artefact_gate", c.artefact_gate}};
  if (c.protocol == DatasetProtocol::kWithinSession) {
    j["folds"] = c.folds;
    j["repeats"] = c.repeats;
    j["seed"] = c.seed;
  } else {
    j["calibration_runs"] = c.calibration_runs;
    j["train_on"] = c.earlier_only ? "earlier" : "others";
  }
  return j;
}

Result<std::unique_ptr<DatasetEvaluation>> DatasetEvaluation::open(const DatasetEvaluationConfig& c) {
  if (c.pipelines.empty()) return makeError(ErrorCode::kBadInput, "no pipeline given");
  for (const auto& p : c.pipelines)
    if (!decode::makePipeline(p))
      return makeError(ErrorCode::kBadInput, "unknown pipeline '" + p + "' (" + decode::pipelineNamesText() + ")");
  if (c.jobs < 1 || c.jobs > 256) return makeError(ErrorCode::kBadInput, "jobs: 1..256");
  if (c.results.empty()) return makeError(ErrorCode::kBadInput, "no results folder given");
  auto found = discoverDataset(c.root);
  if (!found) return found.error();
  std::unique_ptr<DatasetEvaluation> d(new DatasetEvaluation());
  d->config_ = c;
  d->sessions_ = std::move(*found);
  std::map<std::string, int> per_subject;
  for (const auto& s : d->sessions_) ++per_subject[s.subject];
  if (c.subjects.empty()) {
    for (const auto& [s, n] : per_subject) d->subjects_.push_back(s);
  } else {
    for (const auto& s : c.subjects) {
      if (!per_subject.count(s)) return makeError(ErrorCode::kBadInput, c.root.string() + " has no subject sub-" + s);
      d->subjects_.push_back(s);
    }
  }
  if (c.protocol != DatasetProtocol::kWithinSession &&
      std::none_of(per_subject.begin(), per_subject.end(), [](const auto& kv) { return kv.second >= 2; }))
    return makeError(ErrorCode::kBadInput, std::string(datasetProtocolName(c.protocol)) +
                                               " needs subjects with two sessions or more; every subject of " +
                                               c.root.string() + " has one");
  d->progress_.total = static_cast<int>(d->subjects_.size());
  d->progress_.step = "not started";
  return d;
}

JobProgress DatasetEvaluation::jobProgress() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

// One subject's sessions evaluated: the file's JSON (or {"error": why}).
json DatasetEvaluation::evaluateSubject(const std::string& subject) const {
  const auto& c = config_;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<decode::EvaluationSession> sessions;
  json listed = json::array();
  for (const auto& s : sessions_) {
    if (s.subject != subject) continue;
    auto l = decode::loadEpochs({s.folder.string()}, c.events, c.t0_s, c.t1_s, {}, {}, {}, c.artefact_gate);
    if (!l) return {{"error", l.error().message}};
    const std::size_t loaded = l->epochs.size();
    const std::size_t rejected = c.artefact_gate ? decode::rejectArtefacts(l->epochs).size() : 0;
    listed.push_back({{"session", s.session}, {"files", l->files}, {"trials_loaded", loaded}, {"trials_rejected", rejected}});
    sessions.push_back({s.session.empty() ? "sub-" + subject : "ses-" + s.session, std::move(l->epochs)});
  }
  decode::PipelineOptions options;
  options.zero_phase = c.zero_phase;
  options.jobs = 1;  // one subject, one thread: subjects run side by side
  json per = json::object();
  if (c.protocol == DatasetProtocol::kWithinSession) {
    const auto ev = decode::evaluateWithinSession(sessions, c.pipelines, c.folds, c.repeats, c.seed, {}, options);
    for (const auto& e : ev) {
      std::vector<double> session_acc, session_auc;
      json ses = json::array();
      for (std::size_t i = 0; i < e.sessions.size(); ++i) {
        session_acc.push_back(e.sessions[i].mean_accuracy);
        session_auc.push_back(e.sessions[i].mean_auc);
        ses.push_back({{"session", sessions[i].name},
                       {"n_trials", sessions[i].epochs.size()},
                       {"accuracy", e.sessions[i].mean_accuracy},
                       {"roc_auc", std::isfinite(e.sessions[i].mean_auc) ? json(e.sessions[i].mean_auc) : json(nullptr)}});
      }
      // the subject's figure: the mean over its sessions of each session's mean over the folds
      per[e.pipeline] = {{"accuracy", figure(session_acc, "per_session")},
                         {"roc_auc", figure(session_auc, "per_session")},
                         {"folds", {{"accuracy", e.accuracy}, {"roc_auc", e.auc}}},
                         {"sessions", ses}};
    }
  } else {
    decode::AcrossSessions how;
    how.protocol = c.protocol == DatasetProtocol::kTransfer ? decode::SessionProtocol::kTransfer
                                                            : decode::SessionProtocol::kCrossSession;
    how.calibration_runs = c.calibration_runs;
    how.earlier_only = c.earlier_only;
    how.recentring.rest_s = std::min(how.recentring.rest_s, decode::kMarginBefore_s - c.t0_s);
    if (sessions.size() < 2) return {{"error", "one session: " + std::string(datasetProtocolName(c.protocol)) + " needs two"}};
    const auto ev = decode::evaluateAcrossSessions(sessions, c.pipelines, how, {}, options);
    if (!ev) return {{"error", ev.error().message}};
    for (const auto& e : *ev) {
      json points = json::array();
      for (const auto& p : e.points) {
        std::vector<double> acc, auc;
        for (const auto& s : p.across.sessions) acc.push_back(s.mean_accuracy), auc.push_back(s.mean_auc);
        points.push_back({{"runs", p.runs}, {"accuracy", figure(acc, "per_session")}, {"roc_auc", figure(auc, "per_session")}});
      }
      json entry = points.front();
      entry.erase("runs");
      entry["calibration_runs"] = points;
      per[e.pipeline] = entry;
    }
  }
  return {{"format", "sabci-evaluation-subject/1"},
          {"subject", subject},
          {"dataset", fs::absolute(c.root).lexically_normal().string()},
          {"evaluation", datasetEvaluationSettings(c)},
          {"sessions", listed},
          {"pipelines", per},
          {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
}

Result<DatasetEvaluationOutcome> DatasetEvaluation::start() {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& c = config_;
  std::error_code ec;
  fs::create_directories(c.results, ec);
  if (ec) return makeError(ErrorCode::kIo, c.results.string() + ": " + ec.message());
  const json settings = datasetEvaluationSettings(c);
  DatasetEvaluationOutcome out;
  std::vector<std::string> todo;
  for (const auto& s : subjects_) {
    const fs::path file = c.results / ("sub-" + s + ".json");
    std::ifstream in(file);
    json old = json::parse(in, nullptr, false);
    if (!old.is_discarded() && old.is_object() && old.value("evaluation", json()) == settings && old.contains("pipelines")) {
      out.resumed.push_back(file);
      continue;
    }
    todo.push_back(s);
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    progress_.done = static_cast<int>(out.resumed.size());
    progress_.step = std::to_string(todo.size()) + " subject(s) to evaluate";
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; !aborted_ && (i = next++) < todo.size();) {
      const std::string& s = todo[i];
      json r;
      try {
        r = evaluateSubject(s);
      } catch (const std::exception& e) {
        r = {{"error", e.what()}};
      }
      const fs::path file = c.results / ("sub-" + s + ".json"), part = c.results / ("sub-" + s + ".json.part");
      std::string failure;
      if (r.contains("error")) {
        failure = "sub-" + s + ": " + r["error"].get<std::string>();
      } else {
        std::ofstream f(part);
        f << r.dump(1) << "\n";
        f.close();
        std::error_code rc;
        if (!f) failure = "sub-" + s + ": cannot write " + part.string();
        else fs::rename(part, file, rc);
        if (rc) failure = "sub-" + s + ": " + rc.message();
      }
      const std::lock_guard<std::mutex> lock(mutex_);
      if (failure.empty()) out.written.push_back(file);
      else out.failed.push_back(failure);
      ++progress_.done;
      progress_.step = "sub-" + s + " done";
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min<int>(c.jobs, static_cast<int>(todo.size())); ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  std::sort(out.written.begin(), out.written.end());
  std::sort(out.failed.begin(), out.failed.end());
  out.aborted = aborted_ && next < todo.size();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Result<json> mergeSubjectResults(const std::vector<fs::path>& files) {
  if (files.empty()) return makeError(ErrorCode::kBadInput, "no result file given");
  json settings;
  std::vector<json> subjects;
  std::set<std::string> seen;
  for (const auto& f : files) {
    std::ifstream in(f);
    if (!in) return makeError(ErrorCode::kIo, f.string() + ": cannot read");
    json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return makeError(ErrorCode::kBadInput, f.string() + ":1: not JSON");
    for (const char* k : {"subject", "evaluation", "pipelines"})
      if (!j.contains(k)) return makeError(ErrorCode::kBadInput, f.string() + ":1: " + k + ": missing (not a subject's result)");
    if (!j["subject"].is_string() || !j["pipelines"].is_object())
      return makeError(ErrorCode::kBadInput, f.string() + ":1: subject/pipelines: wrong type");
    if (settings.is_null()) settings = j["evaluation"];
    else if (j["evaluation"] != settings)
      return makeError(ErrorCode::kBadInput, f.string() + ":1: evaluation: other settings than " + files[0].string() + "'s");
    if (!seen.insert(j["subject"].get<std::string>()).second)
      return makeError(ErrorCode::kBadInput, f.string() + ":1: subject: sub-" + j["subject"].get<std::string>() + " twice");
    subjects.push_back(std::move(j));
  }
  std::sort(subjects.begin(), subjects.end(), [](const json& a, const json& b) { return a["subject"] < b["subject"]; });
  json names = json::array(), per = json::object();
  for (const auto& s : subjects) names.push_back(s["subject"]);
  for (const auto& p : settings.value("pipelines", json::array())) {
    const std::string name = p.get<std::string>();
    std::vector<double> acc, auc;
    for (const auto& s : subjects) {
      const json& e = s["pipelines"].value(name, json::object());
      acc.push_back(number(e.value("accuracy", json::object()).value("mean", json())));
      auc.push_back(number(e.value("roc_auc", json::object()).value("mean", json())));
    }
    per[name] = {{"accuracy", figure(acc, "per_subject")}, {"roc_auc", figure(auc, "per_subject")}};
  }
  return json{{"evaluation", settings}, {"subjects", names}, {"pipelines", per}};
}

std::string slurmArrayScript(const DatasetEvaluationConfig& c, const std::vector<std::string>& subjects,
                             const fs::path& cli, const fs::path& dir, int mem_mb, int minutes_per_task) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
  };
  const fs::path logs = fs::absolute(dir) / "logs";
  std::string s = "#!/bin/bash\n";
  s += "# sabci-cli evaluate as a Slurm job array: one task per subject (study/dataset_evaluation.hpp).\n";
  s += "#   sbatch " + (fs::absolute(dir) / "evaluate.sbatch").string() + "\n";
  s += "#   then: " + cli.string() + " evaluate merge " + (fs::absolute(c.results) / "sub-*.json").string() + "\n";
  s += "#SBATCH --job-name=sabci-evaluate\n";
  s += "#SBATCH --array=0-" + std::to_string(subjects.size() - 1) + "\n";
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += "#SBATCH --mem=" + std::to_string(mem_mb) + "M\n";
  const int h = minutes_per_task / 60, m = minutes_per_task % 60;
  char t[32];
  std::snprintf(t, sizeof t, "%02d:%02d:00", h, m);
  s += "#SBATCH --time=" + std::string(t) + "\n";
  s += "#SBATCH --output=" + (logs / "%A_%a.out").string() + "\n";
  s += "set -euo pipefail\n";
  s += "subjects=(";
  for (std::size_t i = 0; i < subjects.size(); ++i) s += (i ? " " : "") + quote(subjects[i]);
  s += ")\n";
  std::string pipes;
  for (const auto& p : c.pipelines) pipes += (pipes.empty() ? "" : ",") + p;
  std::string cal;
  for (int k : c.calibration_runs) cal += (cal.empty() ? "" : ",") + std::to_string(k);
  s += "exec " + quote(fs::absolute(cli).string()) + " evaluate " + quote(fs::absolute(c.root).string()) +
       " --subject \"${subjects[$SLURM_ARRAY_TASK_ID]}\" --jobs 1 --results " + quote(fs::absolute(c.results).string()) +
       " --pipelines " + quote(pipes) + " --events " + quote(c.events) + " --protocol " + datasetProtocolName(c.protocol);
  char w[64];
  std::snprintf(w, sizeof w, "%.17g,%.17g", c.t0_s, c.t1_s);
  s += " --window " + std::string(w);
  if (c.protocol == DatasetProtocol::kWithinSession)
    s += " --cv " + std::to_string(c.folds) + " --repeats " + std::to_string(c.repeats) + " --seed " + std::to_string(c.seed);
  else
    s += " --calibration-runs " + cal + " --train-on " + (c.earlier_only ? "earlier" : "others");
  s += std::string(" --filter ") + (c.zero_phase ? "zero-phase" : "causal");
  if (!c.artefact_gate) s += " --no-artefact-gate";
  s += " --quiet\n";
  return s;
}

}  // namespace sabci::study
