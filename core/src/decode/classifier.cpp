#include "sabci/decode/classifier.hpp"

#include "sabci/decode/adaptation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <mutex>
#include <thread>
#include <numeric>
#include <stdexcept>

#include "sabci/common/paths.hpp"
#include "sabci/decode/model.hpp"

namespace sabci::decode {

void PairwiseClassifier::fit(const EpochSet& e, const std::vector<std::size_t>& train) {
  pairs_.clear();
  pipelines_.clear();
  const int n = static_cast<int>(e.classes.size());
  const PipelineOptions options = optionsForPairs(name_, e, train, options_);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      auto p = makePipeline(name_, options);
      if (!p) throw std::invalid_argument("unknown pipeline " + name_);
      p->fit(e, train, a, b);
      pairs_.emplace_back(a, b);
      pipelines_.push_back(std::move(p));
    }
}

void PairwiseClassifier::adopt(std::vector<std::pair<int, int>> pairs, std::vector<std::unique_ptr<PairPipeline>> p) {
  pairs_ = std::move(pairs);
  pipelines_ = std::move(p);
}

std::vector<PairVerdict> PairwiseClassifier::verdicts(const EpochSet& e, std::size_t t) const {
  std::vector<PairVerdict> v;
  for (std::size_t i = 0; i < pairs_.size(); ++i) v.push_back({pairs_[i].first, pairs_[i].second, pipelines_[i]->score(e, t)});
  return v;
}

std::vector<PairVerdict> PairwiseClassifier::verdicts(const EpochSet& e, std::size_t t, const std::vector<double>& offsets,
                                                      std::vector<double>* mean_raw) const {
  std::vector<PairVerdict> v;
  if (mean_raw) mean_raw->assign(pairs_.size(), 0.0);
  for (std::size_t i = 0; i < pairs_.size(); ++i)
    v.push_back({pairs_[i].first, pairs_[i].second,
                 pipelines_[i]->score(e, t, i < offsets.size() ? offsets[i] : 0.0, mean_raw ? &(*mean_raw)[i] : nullptr)});
  return v;
}

std::vector<std::tuple<int, int, int>> PairwiseClassifier::votes(const EpochSet& e, std::size_t t) const {
  std::vector<std::tuple<int, int, int>> v;
  for (const auto& p : verdicts(e, t)) v.emplace_back(p.a, p.b, p.winner());
  return v;
}

int combineVotes(const std::vector<int>& winners, std::size_t classes) {
  if (winners.size() == 1) return winners[0];
  std::vector<int> count(classes, 0);
  for (const int w : winners)
    if (w >= 0 && static_cast<std::size_t>(w) < classes) ++count[static_cast<std::size_t>(w)];
  if (count.empty()) return kNone;
  const auto best = std::max_element(count.begin(), count.end());
  if (std::count(count.begin(), count.end(), *best) > 1 || *best < 2) return kNone;
  return static_cast<int>(best - count.begin());
}

int PairwiseClassifier::predict(const EpochSet& e, std::size_t t) const {
  std::vector<int> winners;
  for (const auto& p : verdicts(e, t)) winners.push_back(p.winner());
  return combineVotes(winners, e.classes.size());
}

nlohmann::json PairwiseClassifier::toJson(const EpochSet& e) const {
  nlohmann::json pairs = nlohmann::json::array();
  bool after = false;  // does a pipeline read the signal after the window?
  for (const auto& p : pipelines_) after = after || p->readsAfterWindow();
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    nlohmann::json p = pipelines_[i]->toJson(e);
    p["classes"] = {e.classes[static_cast<std::size_t>(pairs_[i].first)],
                    e.classes[static_cast<std::size_t>(pairs_[i].second)]};
    pairs.push_back(p);
  }
  nlohmann::json j = {{"model_version", kModelVersion},
          {"pipeline", name_},
          {"classes", e.classes},
          {"channels", e.channels},
          {"sampling_rate_hz", e.fs},
          {"window_s", {e.window_start_s, e.window_end_s}},
          {"margin_s", e.margin_s},
          {"margin_after_s", after ? e.margin_after_s : 0.0},
          {"pairs", pairs},
          {"vote",
           e.classes.size() == 3 ? "two of three pairwise classifiers agree, else NONE" : "the single pair decides"}};
  // the signal went through the paper's acquisition chain before it was cut (epochs.hpp): the
  // online decoder runs it on the stream
  if (e.acquisition.on)
    j["acquisition"] = {{"band_hz", {1.0, 100.0}}, {"order", 4}, {"notch_hz", e.acquisition.mains_hz}};
  j["artefact_gate"] = gateJson(e.gate);
  // trained on re-centred sessions (recentre.hpp): the online decoder re-centres the new one
  if (e.recentre.on) j["transfer"] = recentringJson(e.recentre);
  return j;
}

PairwiseClassifier::PairFeatures PairwiseClassifier::pairFeatures() const {
  PairFeatures out;
  for (std::size_t i = 0; i < pipelines_.size() && i < pairs_.size(); ++i)
    out.push_back({pairs_[i], pipelines_[i]->features()});
  return out;
}

double rocAuc(const std::vector<double>& scores, const std::vector<int>& labels) {
  double u = 0, n1 = 0, n0 = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!labels[i]) continue;
    ++n1;
    for (std::size_t j = 0; j < scores.size(); ++j)
      if (!labels[j]) u += scores[i] > scores[j] ? 1.0 : scores[i] == scores[j] ? 0.5 : 0.0;
  }
  for (const int l : labels) n0 += !l;
  return n1 > 0 && n0 > 0 ? u / (n1 * n0) : std::numeric_limits<double>::quiet_NaN();
}

std::pair<double, double> meanSd(const std::vector<double>& x) {
  if (x.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double n = static_cast<double>(x.size());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0;
  for (const double a : x) ss += (a - mean) * (a - mean);
  return {mean, n > 1 ? std::sqrt(ss / (n - 1)) : 0.0};
}

namespace {
// numpy's legacy RandomState: MT19937 seeded by init_genrand(seed) (std::mt19937), and
// shuffle() as Fisher-Yates from the last element with random_interval(i): the next 32-bit
// output masked to i's bit width, drawn again while above i.
void numpyShuffle(std::vector<int>& x, std::mt19937& mt) {
  for (std::size_t i = x.size(); i-- > 1;) {
    std::uint32_t mask = static_cast<std::uint32_t>(i);
    for (int s = 1; s < 32; s *= 2) mask |= mask >> s;
    std::uint32_t j = 0;
    while ((j = static_cast<std::uint32_t>(mt()) & mask) > i) {
    }
    std::swap(x[i], x[j]);
  }
}
}  // namespace

std::vector<std::vector<std::size_t>> stratifiedFolds(const std::vector<int>& labels, int k,
                                                      std::optional<std::uint32_t> random_state) {
  std::vector<std::vector<std::size_t>> folds(static_cast<std::size_t>(std::max(k, 0)));
  if (k <= 0) return folds;
  // classes numbered by first appearance (scikit-learn's y_encoded)
  std::vector<int> order, encoded;
  for (const int l : labels) {
    auto it = std::find(order.begin(), order.end(), l);
    if (it == order.end()) it = order.insert(order.end(), l);
    encoded.push_back(static_cast<int>(it - order.begin()));
  }
  const std::size_t n_classes = order.size();
  // allocation[f][c]: class c's trials in test fold f, round robin over the sorted labels
  std::vector<int> sorted = encoded;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::vector<int>> allocation(folds.size(), std::vector<int>(n_classes, 0));
  for (std::size_t i = 0; i < sorted.size(); ++i) ++allocation[i % folds.size()][static_cast<std::size_t>(sorted[i])];
  std::vector<int> test_fold(labels.size(), 0);
  std::mt19937 mt(random_state.value_or(0));
  for (std::size_t c = 0; c < n_classes; ++c) {
    std::vector<int> for_class;
    for (std::size_t f = 0; f < folds.size(); ++f) for_class.insert(for_class.end(), allocation[f][c], static_cast<int>(f));
    if (random_state) numpyShuffle(for_class, mt);
    std::size_t next = 0;
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (encoded[i] == static_cast<int>(c)) test_fold[i] = for_class[next++];
  }
  for (std::size_t i = 0; i < labels.size(); ++i) folds[static_cast<std::size_t>(test_fold[i])].push_back(i);
  return folds;
}

TestScore scoreTrials(const PairwiseClassifier& clf, const EpochSet& e, const std::vector<std::size_t>& test,
                      std::vector<std::vector<int>>* confusion) {
  TestScore s;
  int correct = 0;
  std::vector<double> scores;
  std::vector<int> truth;
  for (const auto t : test) {
    const auto v = clf.verdicts(e, t);
    std::vector<int> winners;
    for (const auto& x : v) winners.push_back(x.winner());
    const int p = combineVotes(winners, e.classes.size());
    if (e.classes.size() == 2) {
      scores.push_back(v[0].score.sum);
      truth.push_back(e.label[t] == v[0].b ? 1 : 0);
    }
    correct += p == e.label[t];
    if (confusion)
      ++(*confusion)[static_cast<std::size_t>(e.label[t])][p == kNone ? e.classes.size() : static_cast<std::size_t>(p)];
  }
  s.accuracy = test.empty() ? 0.0 : double(correct) / static_cast<double>(test.size());
  if (e.classes.size() == 2) s.auc = rocAuc(scores, truth);
  return s;
}

CvResult crossValidate(const EpochSet& e, const std::string& pipeline, int folds, int repeats, std::uint64_t seed,
                       const PipelineOptions& o, const std::function<void(int, int)>& progress) {
  CvResult r;
  r.folds = folds;
  r.repeats = repeats;
  r.seed = seed;
  r.confusion.assign(e.classes.size(), std::vector<int>(e.classes.size() + 1, 0));
  PipelineOptions folds_options = o;  // the folds share each trial's covariances
  folds_options.cache = std::make_shared<TrialCache>(e);
  // repeat r: scikit-learn's StratifiedKFold(folds, shuffle=True, random_state=seed + r)
  std::vector<std::vector<std::vector<std::size_t>>> splits;
  for (int rep = 0; rep < repeats; ++rep)
    splits.push_back(stratifiedFolds(e.label, folds, static_cast<std::uint32_t>(seed + static_cast<std::uint64_t>(rep))));
  const int total = repeats * folds;
  std::vector<TestScore> scores(static_cast<std::size_t>(total));
  std::vector<std::vector<std::vector<int>>> confusion(static_cast<std::size_t>(total), r.confusion);
  std::atomic<int> next{0};
  std::mutex done_mutex;
  int done = 0;
  std::exception_ptr failure;
  auto work = [&] {
    for (int i; (i = next++) < total;) {
      try {
        const auto& test = splits[static_cast<std::size_t>(i / folds)][static_cast<std::size_t>(i % folds)];
        std::vector<bool> tested(e.size(), false);
        for (auto t : test) tested[t] = true;
        std::vector<std::size_t> train;  // ascending, as scikit-learn's train indices
        for (std::size_t t = 0; t < e.size(); ++t)
          if (!tested[t]) train.push_back(t);
        PairwiseClassifier clf(pipeline, folds_options);
        clf.fit(e, train);
        scores[static_cast<std::size_t>(i)] = scoreTrials(clf, e, test, &confusion[static_cast<std::size_t>(i)]);
        const std::lock_guard<std::mutex> lock(done_mutex);
        if (progress) progress(++done, total);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(done_mutex);
        if (!failure) failure = std::current_exception();
        next = total;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min(o.jobs, total); ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  for (int i = 0; i < total; ++i) {
    const TestScore& s = scores[static_cast<std::size_t>(i)];
    r.fold_accuracy.push_back(s.accuracy);
    if (e.classes.size() == 2) r.fold_auc.push_back(s.auc);
    for (std::size_t a = 0; a < r.confusion.size(); ++a)
      for (std::size_t b = 0; b < r.confusion[a].size(); ++b) r.confusion[a][b] += confusion[static_cast<std::size_t>(i)][a][b];
  }
  std::tie(r.mean_accuracy, r.sd_accuracy) = meanSd(r.fold_accuracy);
  if (!r.fold_auc.empty()) std::tie(r.mean_auc, r.sd_auc) = meanSd(r.fold_auc);
  return r;
}

std::vector<RunAccuracy> runAccuracy(const PairwiseClassifier& clf, const EpochSet& e) {
  std::vector<RunAccuracy> out;
  const std::size_t np = clf.pairs().size();
  std::vector<int> correct;
  std::vector<std::vector<int>> pair_right, pair_trials;  // per run, per pair
  for (std::size_t t = 0; t < e.size(); ++t) {
    const std::string& f = t < e.source.size() ? e.source[t] : std::string();
    auto it = std::find_if(out.begin(), out.end(), [&](const RunAccuracy& r) { return r.file == f; });
    if (it == out.end()) {
      out.push_back({f, 0, 0, {}});
      correct.push_back(0);
      pair_right.emplace_back(np, 0);
      pair_trials.emplace_back(np, 0);
      it = out.end() - 1;
    }
    const auto run = static_cast<std::size_t>(it - out.begin());
    ++it->trials;
    correct[run] += clf.predict(e, t) == e.label[t];
    const auto votes = clf.votes(e, t);
    for (std::size_t p = 0; p < votes.size() && p < np; ++p) {
      const auto [a, b, winner] = votes[p];
      if (e.label[t] != a && e.label[t] != b) continue;  // a pair is tested on its own classes
      ++pair_trials[run][p];
      pair_right[run][p] += winner == e.label[t];
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].accuracy = static_cast<double>(correct[i]) / out[i].trials;
    for (std::size_t p = 0; p < np; ++p)
      out[i].pair_accuracy.push_back(pair_trials[i][p] ? static_cast<double>(pair_right[i][p]) / pair_trials[i][p]
                                                       : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

std::pair<double, double> meanSdOfPair(const std::vector<RunAccuracy>& runs, std::size_t pair) {
  std::vector<double> acc;
  for (const auto& r : runs)
    if (pair < r.pair_accuracy.size() && std::isfinite(r.pair_accuracy[pair])) acc.push_back(r.pair_accuracy[pair]);
  return meanSd(acc);
}

std::size_t chooseBest(const std::vector<TrainedModel>& c) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    const double a = c[i].cv.mean_accuracy, b = c[best].cv.mean_accuracy;
    const double ua = std::isfinite(c[i].cv.mean_auc) ? c[i].cv.mean_auc : 0, ub = std::isfinite(c[best].cv.mean_auc) ? c[best].cv.mean_auc : 0;
    if (a > b || (a == b && ua > ub)) best = i;
  }
  return best;
}

std::pair<double, double> meanSdOfRuns(const std::vector<RunAccuracy>& runs) {
  std::vector<double> acc;
  for (const auto& r : runs) acc.push_back(r.accuracy);
  return meanSd(acc);
}

TrainedModel trainModel(const EpochSet& e, const std::string& pipeline, int folds, int repeats, std::uint64_t seed,
                        const PipelineOptions& o, nlohmann::json provenance,
                        const std::function<void(int, int)>& progress, bool adaptive) {
  TrainedModel t;
  t.cv = crossValidate(e, pipeline, folds, repeats, seed, o, progress);
  PairwiseClassifier clf(pipeline, o);
  std::vector<std::size_t> all(e.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  clf.fit(e, all);
  t.features = clf.pairFeatures();
  t.model = clf.toJson(e);
  t.runs = runAccuracy(clf, e);
  std::tie(t.run_mean, t.run_sd) = meanSdOfRuns(t.runs);
  t.model["training_accuracy"] = trainingAccuracyJson(t.runs);
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  provenance["created"] = stamp;
  provenance["sabci_version"] = paths::version();
  provenance["n_trials"] = e.size();
  t.model["provenance"] = std::move(provenance);
  t.model["cv"] = cvJson(t.cv);
  if (adaptive) t.model["adaptation"] = adaptationJson(fitAdaptation(clf, e));  // adaptation.hpp
  return t;
}

}  // namespace sabci::decode
