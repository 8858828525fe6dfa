#include "sabci/decode/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sabci::decode {

std::vector<PipelineEvaluation> evaluateWithinSession(const std::vector<EvaluationSession>& sessions,
                                                      const std::vector<std::string>& pipelines, int folds, int repeats,
                                                      std::uint64_t seed, const std::function<void(int, int)>& progress,
                                                      const PipelineOptions& options) {
  std::vector<PipelineEvaluation> out;
  const int total = static_cast<int>(pipelines.size() * sessions.size()) * folds * repeats;
  int done = 0;
  for (const auto& p : pipelines) {
    PipelineEvaluation ev;
    ev.pipeline = p;
    for (const auto& s : sessions) {
      const int before = done;
      CvResult r = crossValidate(s.epochs, p, folds, repeats, seed, options, [&](int d, int) {
        done = before + d;
        if (progress) progress(done, total);
      });
      ev.accuracy.insert(ev.accuracy.end(), r.fold_accuracy.begin(), r.fold_accuracy.end());
      ev.auc.insert(ev.auc.end(), r.fold_auc.begin(), r.fold_auc.end());
      ev.sessions.push_back(std::move(r));
    }
    std::tie(ev.mean_accuracy, ev.sd_accuracy) = meanSd(ev.accuracy);
    std::tie(ev.mean_auc, ev.sd_auc) = meanSd(ev.auc);
    out.push_back(std::move(ev));
  }
  return out;
}

std::vector<int> runIndex(const EpochSet& e) {
  std::vector<std::string> seen;
  std::vector<int> run;
  for (std::size_t t = 0; t < e.size(); ++t) {
    const std::string& f = t < e.source.size() ? e.source[t] : std::string();
    auto it = std::find(seen.begin(), seen.end(), f);
    if (it == seen.end()) it = seen.insert(seen.end(), f);
    run.push_back(static_cast<int>(it - seen.begin()));
  }
  return run;
}

namespace {

// `from`'s trials `trials` appended to `into` (whose layout is from's when it has no trials yet).
void appendTrials(EpochSet& into, const EpochSet& from, const std::vector<std::size_t>& trials) {
  if (into.channels.empty()) {
    into = from;
    into.data.clear();
    into.label.clear();
    into.source.clear();
  }
  for (const auto t : trials) {
    into.data.push_back(from.data[t]);
    into.label.push_back(from.label[t]);
    into.source.push_back(from.source[t]);
  }
}

void add(PipelineEvaluation& ev, const TestScore& s) {
  CvResult r;
  r.folds = 1;
  r.repeats = 1;
  r.mean_accuracy = s.accuracy;
  r.sd_accuracy = 0;
  r.fold_accuracy = {s.accuracy};
  if (std::isfinite(s.auc)) {
    r.mean_auc = s.auc;
    r.sd_auc = 0;
    r.fold_auc = {s.auc};
    ev.auc.push_back(s.auc);
  }
  ev.accuracy.push_back(s.accuracy);
  ev.sessions.push_back(std::move(r));
}

void finish(PipelineEvaluation& ev) {
  std::tie(ev.mean_accuracy, ev.sd_accuracy) = meanSd(ev.accuracy);
  if (!ev.auc.empty()) std::tie(ev.mean_auc, ev.sd_auc) = meanSd(ev.auc);
  else ev.mean_auc = ev.sd_auc = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Result<std::vector<SessionsEvaluation>> evaluateAcrossSessions(const std::vector<EvaluationSession>& sessions,
                                                               const std::vector<std::string>& pipelines,
                                                               const AcrossSessions& how,
                                                               const std::function<void(int, int)>& progress,
                                                               const PipelineOptions& options) {
  if (sessions.size() < 2) return makeError(ErrorCode::kBadInput, "across sessions needs at least two sessions");
  if (how.calibration_runs.empty()) return makeError(ErrorCode::kBadInput, "no calibration run count given");
  const EpochSet& first = sessions[0].epochs;
  for (const auto& s : sessions) {
    const EpochSet& e = s.epochs;
    if (e.channels != first.channels || e.fs != first.fs || e.classes != first.classes ||
        e.window_start_s != first.window_start_s || e.window_end_s != first.window_end_s)
      return makeError(ErrorCode::kBadInput, "session " + s.name + ": its channels, rate, classes or window differ from " +
                                                 sessions[0].name + "'s");
  }
  const int most = *std::max_element(how.calibration_runs.begin(), how.calibration_runs.end());
  if (*std::min_element(how.calibration_runs.begin(), how.calibration_runs.end()) < 0)
    return makeError(ErrorCode::kBadInput, "a calibration run count below 0");
  // per session: its runs; as a training session and as the tested one (re-centred or as recorded)
  const bool transfer = how.protocol == SessionProtocol::kTransfer;
  Recentring r = how.recentring;
  r.on = transfer;
  std::vector<std::vector<int>> runs;
  std::vector<EpochSet> as_source, as_target;
  for (const auto& s : sessions) {
    runs.push_back(runIndex(s.epochs));
    const int n = runs.back().empty() ? 0 : *std::max_element(runs.back().begin(), runs.back().end()) + 1;
    if (n <= most)
      return makeError(ErrorCode::kBadInput, "session " + s.name + " has " + std::to_string(n) + " run(s): " +
                                                 std::to_string(most) + " calibration run(s) leave none to test");
    as_source.push_back(s.epochs);
    as_target.push_back(s.epochs);
    if (transfer) {
      recentreSession(as_source.back(), r);
      recentreCausally(as_target.back(), r);
    }
  }
  std::vector<SessionsEvaluation> out;
  std::vector<std::size_t> tested;
  for (std::size_t s = how.earlier_only ? 1 : 0; s < sessions.size(); ++s) tested.push_back(s);
  const int total = static_cast<int>(pipelines.size() * how.calibration_runs.size() * tested.size());
  int done = 0;
  for (const auto& p : pipelines) {
    SessionsEvaluation ev;
    ev.pipeline = p;
    ev.tested = tested;
    for (const int k : how.calibration_runs) {
      CalibrationPoint point;
      point.runs = k;
      point.across.pipeline = p;
      if (k > 0) {
        point.fresh.emplace();
        point.fresh->pipeline = p;
      }
      for (const std::size_t s : tested) {
        std::vector<std::size_t> calibration, test;
        for (std::size_t t = 0; t < runs[s].size(); ++t) {
          if (runs[s][t] < k) calibration.push_back(t);
          if (runs[s][t] >= most) test.push_back(t);
        }
        EpochSet train;
        for (std::size_t o = 0; o < (how.earlier_only ? s : sessions.size()); ++o) {
          if (o == s) continue;
          std::vector<std::size_t> all(as_source[o].size());
          std::iota(all.begin(), all.end(), std::size_t{0});
          appendTrials(train, as_source[o], all);
        }
        EpochSet aligned;
        const EpochSet* target = &as_target[s];
        if (transfer && how.procrustes && !calibration.empty()) {
          aligned = as_target[s];
          procrustesAlign(train, aligned, calibration, r);
          target = &aligned;
        }
        appendTrials(train, *target, calibration);
        std::vector<std::size_t> every(train.size());
        std::iota(every.begin(), every.end(), std::size_t{0});
        PairwiseClassifier clf(p, options);
        clf.fit(train, every);
        add(point.across, scoreTrials(clf, *target, test));
        if (point.fresh) {  // the k runs alone, as recorded
          PairwiseClassifier own(p, options);
          own.fit(sessions[s].epochs, calibration);
          add(*point.fresh, scoreTrials(own, sessions[s].epochs, test));
        }
        if (progress) progress(++done, total);
      }
      finish(point.across);
      if (point.fresh) finish(*point.fresh);
      ev.points.push_back(std::move(point));
    }
    out.push_back(std::move(ev));
  }
  return out;
}

}  // namespace sabci::decode
