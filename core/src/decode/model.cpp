#include "sabci/decode/model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "model_fields.hpp"
#include "sabci/common/format.hpp"
#include "sabci/common/load_error.hpp"

namespace sabci::decode {

Result<Model> modelFromJson(const nlohmann::json& j) {
  using namespace fields;
  try {
    Model m;
    if (!j.is_object()) fail("model", "expected a JSON object");
    m.version = j.contains("model_version") ? integer(j.at("model_version"), "model_version", 1, kModelVersion) : 1;
    const std::string name = text(at(j, "pipeline", ""), "pipeline");
    const auto& names = pipelineNames();
    if (std::find(names.begin(), names.end(), name) == names.end())
      fail("pipeline", "'" + name.substr(0, 40) + "' is not one of " + pipelineNamesText());
    EpochSet& l = m.layout;
    l.fs = finite(at(j, "sampling_rate_hz", ""), "sampling_rate_hz", 1, 1e5);
    const auto& ch = array(at(j, "channels", ""), "channels", 1, kMaxModelChannels);
    for (std::size_t i = 0; i < ch.size(); ++i) {
      l.channels.push_back(text(ch[i], item("channels", i)));
      if (std::count(l.channels.begin(), l.channels.end(), l.channels.back()) > 1)
        fail("channels", "'" + l.channels.back().substr(0, 40) + "' twice");
    }
    const auto& cl = array(at(j, "classes", ""), "classes", 2, 16);
    for (std::size_t i = 0; i < cl.size(); ++i) {
      l.classes.push_back(text(cl[i], item("classes", i)));
      if (std::count(l.classes.begin(), l.classes.end(), l.classes.back()) > 1)
        fail("classes", "'" + l.classes.back().substr(0, 40) + "' twice");
    }
    const auto& w = array(at(j, "window_s", ""), "window_s", 2, 2);
    l.window_start_s = finite(w[0], "window_s", -kMaxEpoch_s, kMaxEpoch_s);
    l.window_end_s = finite(w[1], "window_s", -kMaxEpoch_s, kMaxEpoch_s);
    if (!(l.window_end_s > l.window_start_s) || l.window_end_s - l.window_start_s > kMaxEpoch_s)
      fail("window_s", "expected [start, end] s with start < end, at most " + decimal(kMaxEpoch_s) + " s apart");
    if (l.windowSamples() < 1) fail("window_s", "shorter than one sample");
    l.margin_s = m.version >= 2 ? finite(at(j, "margin_s", ""), "margin_s", 0, 30) : 2.0;
    l.margin_after_s = m.version >= 3 ? finite(at(j, "margin_after_s", ""), "margin_after_s", 0, 30) : 0.0;
    if (j.contains("acquisition")) {  // the paper's chain only: its band and order are fixed
      const auto& a = j.at("acquisition");
      const auto& band = array(at(a, "band_hz", "acquisition"), "acquisition.band_hz", 2, 2);
      if (finite(band[0], "acquisition.band_hz", 0, 1e6) != 1.0 || finite(band[1], "acquisition.band_hz", 0, 1e6) != 100.0)
        fail("acquisition.band_hz", "only the paper's [1, 100] Hz");
      if (integer(at(a, "order", "acquisition"), "acquisition.order", 1, 16) != 4) fail("acquisition.order", "only the paper's 4");
      l.acquisition.on = true;
      l.acquisition.mains_hz = finite(at(a, "notch_hz", "acquisition"), "acquisition.notch_hz", 0, 1000);
    }

    if (j.contains("artefact_gate")) {  // absent: a model from before the gate, which had none
      const auto& g = j.at("artefact_gate");
      if (!g.is_object()) fail("artefact_gate", "expected an object");
      const auto& on = at(g, "on", "artefact_gate");
      if (!on.is_boolean()) fail("artefact_gate.on", "expected true or false");
      l.gate.on = on.get<bool>();
      const auto nc = static_cast<long>(l.channels.size());
      if (l.gate.on && g.contains("eog_regression")) {
        const auto& r = g.at("eog_regression");
        const std::string rf = "artefact_gate.eog_regression";
        EogRegression reg;
        const auto& eog_names = array(at(r, "eog", rf), rf + ".eog", 1, 16);
        for (std::size_t i = 0; i < eog_names.size(); ++i) {
          reg.eog.push_back(text(eog_names[i], item(rf + ".eog", i)));
          if (std::find(l.channels.begin(), l.channels.end(), reg.eog.back()) != l.channels.end())
            fail(rf + ".eog", "'" + reg.eog.back().substr(0, 40) + "' is also a feature channel");
        }
        reg.b = matrix(at(r, "b", rf), rf + ".b", static_cast<long>(reg.eog.size()), nc);
        l.gate.eog = std::move(reg);
      }
      if (l.gate.on && g.contains("potato")) {
        const auto& p = g.at("potato");
        const std::string pf = "artefact_gate.potato";
        Potato pot;
        pot.whiten = matrix(at(p, "reference_whitening", pf), pf + ".reference_whitening", nc, nc);
        pot.mean = finite(at(p, "log_distance_mean", pf), pf + ".log_distance_mean", -1e3, 1e3);
        pot.sd = finite(at(p, "log_distance_sd", pf), pf + ".log_distance_sd", 1e-9, 1e3);
        pot.threshold = finite(at(p, "threshold_z", pf), pf + ".threshold_z", 0.5, 100);
        const auto& band = array(at(p, "band_hz", pf), pf + ".band_hz", 2, 2);
        pot.lo_hz = finite(band[0], pf + ".band_hz", 0.1, 1e4);
        pot.hi_hz = finite(band[1], pf + ".band_hz", 0.1, 1e4);
        if (!(pot.hi_hz > pot.lo_hz) || pot.hi_hz >= l.fs / 2) fail(pf + ".band_hz", "expected [low, high] below half the sampling rate");
        l.gate.potato = std::move(pot);
      }
    }

    if (j.contains("transfer")) {  // absent: a model of one session's data, not re-centred
      const auto& t = j.at("transfer");
      if (!t.is_object()) fail("transfer", "expected an object");
      const auto& on = at(t, "recentre", "transfer");
      if (!on.is_boolean()) fail("transfer.recentre", "expected true or false");
      if (on.get<bool>()) {
        if (name == "paper") fail("transfer.recentre", "the paper pipeline's electrode band powers do not transfer by re-centering");
        Recentring& r = l.recentre;
        r.on = true;
        const auto& band = array(at(t, "band_hz", "transfer"), "transfer.band_hz", 2, 2);
        r.lo_hz = finite(band[0], "transfer.band_hz", 0.1, 1e4);
        r.hi_hz = finite(band[1], "transfer.band_hz", 0.1, 1e4);
        if (!(r.hi_hz > r.lo_hz) || r.hi_hz >= l.fs / 2) fail("transfer.band_hz", "expected [low, high] below half the sampling rate");
        r.rest_s = finite(at(t, "rest_s", "transfer"), "transfer.rest_s", 0.05, 30);
        if (r.rest_s > l.margin_s - l.window_start_s + 1e-9)
          fail("transfer.rest_s", "longer than the epoch holds before the cue (" + decimal(l.margin_s - l.window_start_s) + " s)");
        r.rest_windows = integer(at(t, "rest_windows", "transfer"), "transfer.rest_windows", 1, 1000);
        r.per_class = integer(at(t, "per_class", "transfer"), "transfer.per_class", 0, 1000);
      }
    }

    const std::size_t n = l.classes.size(), want = n * (n - 1) / 2;
    const auto& pairs = array(at(j, "pairs", ""), "pairs", want, want);
    std::vector<std::pair<int, int>> index;
    std::vector<std::unique_ptr<PairPipeline>> pipes;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const std::string pf = item("pairs", i);
      const auto& c = array(at(pairs[i], "classes", pf), pf + ".classes", 2, 2);
      int ab[2];
      for (int k = 0; k < 2; ++k) {
        const std::string s = text(c[static_cast<std::size_t>(k)], pf + ".classes");
        const auto it = std::find(l.classes.begin(), l.classes.end(), s);
        if (it == l.classes.end()) fail(pf + ".classes", "'" + s.substr(0, 40) + "' is not one of the model's classes");
        ab[k] = static_cast<int>(it - l.classes.begin());
      }
      if (ab[0] == ab[1]) fail(pf + ".classes", "a pair of one class");
      for (const auto& [a, b] : index)
        if (std::minmax(a, b) == std::minmax(ab[0], ab[1])) fail(pf + ".classes", "the same pair twice");
      auto p = makePipeline(name);
      p->load(pairs[i], l, pf);
      index.emplace_back(ab[0], ab[1]);
      pipes.push_back(std::move(p));
    }
    auto clf = std::make_shared<PairwiseClassifier>(name);
    clf->adopt(std::move(index), std::move(pipes));
    m.classifier = std::move(clf);
    if (j.contains("cv")) {
      const auto& c = j.at("cv");
      CvResult r;
      r.mean_accuracy = finite(at(c, "accuracy", "cv"), "cv.accuracy", 0, 1);
      r.sd_accuracy = finite(at(c, "sd", "cv"), "cv.sd", 0, 1);
      r.folds = integer(at(c, "folds", "cv"), "cv.folds", 1, 1000);
      r.repeats = integer(at(c, "repeats", "cv"), "cv.repeats", 1, 100000);
      if (c.contains("seed")) {
        if (!c.at("seed").is_number_unsigned()) fail("cv.seed", "expected a whole number >= 0");
        r.seed = c.at("seed").get<std::uint64_t>();
      }
      if (c.contains("confusion")) {
        const auto& rows = array(c.at("confusion"), "cv.confusion", n, n);
        for (std::size_t i = 0; i < n; ++i) {
          const auto& row = array(rows[i], item("cv.confusion", i), n + 1, n + 1);
          r.confusion.emplace_back();
          for (const auto& x : row) r.confusion.back().push_back(integer(x, item("cv.confusion", i), 0, 1 << 30));
        }
      }
      if (c.contains("auc")) {
        r.mean_auc = finite(at(c.at("auc"), "mean", "cv.auc"), "cv.auc.mean", 0, 1);
        r.sd_auc = finite(at(c.at("auc"), "sd", "cv.auc"), "cv.auc.sd", 0, 1);
      }
      m.cv = std::move(r);
    }
    if (j.contains("provenance")) m.provenance = j.at("provenance");
    if (j.contains("adaptation")) {  // absent: a model that does not adapt
      const auto& a = j.at("adaptation");
      if (!a.is_object()) fail("adaptation", "expected an object");
      const auto& on = at(a, "on", "adaptation");
      if (!on.is_boolean()) fail("adaptation.on", "expected true or false");
      if (on.get<bool>()) {
        Adaptation& ad = m.adaptation;
        ad.on = true;
        ad.rate = finite(at(a, "rate", "adaptation"), "adaptation.rate", 0, 1);
        ad.cap_sd = finite(at(a, "cap_sd", "adaptation"), "adaptation.cap_sd", 0, 100);
        const auto& ps = array(at(a, "pairs", "adaptation"), "adaptation.pairs", want, want);
        for (std::size_t i = 0; i < ps.size(); ++i) {
          const std::string pf = item("adaptation.pairs", i);
          PairAdaptation pa;
          const auto& cm = array(at(ps[i], "class_mean", pf), pf + ".class_mean", 2, 2);
          pa.class_mean = {finite(cm[0], pf + ".class_mean", -1e12, 1e12), finite(cm[1], pf + ".class_mean", -1e12, 1e12)};
          pa.global_mean = finite(at(ps[i], "global_mean", pf), pf + ".global_mean", -1e12, 1e12);
          pa.decision_sd = finite(at(ps[i], "decision_sd", pf), pf + ".decision_sd", 1e-12, 1e12);
          if (ps[i].contains("state")) {  // where an adaptive run left the pair
            const std::string sf = pf + ".state";
            const auto& st = ps[i].at("state");
            const auto& sm = array(at(st, "class_mean", sf), sf + ".class_mean", 2, 2);
            PairAdaptation::State s;
            s.class_mean = {finite(sm[0], sf + ".class_mean", -1e12, 1e12), finite(sm[1], sf + ".class_mean", -1e12, 1e12)};
            s.global_mean = finite(at(st, "global_mean", sf), sf + ".global_mean", -1e12, 1e12);
            const double cap = ad.cap_sd * pa.decision_sd;
            s.offset = finite(at(st, "offset", sf), sf + ".offset (within the cap, cap_sd x decision_sd)", -cap, cap);
            pa.state = s;
          }
          ad.pairs.push_back(pa);
        }
      }
    }
    if (j.contains("training_accuracy")) {
      const auto& runs = array(at(j.at("training_accuracy"), "runs", "training_accuracy"), "training_accuracy.runs", 0, 100000);
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const std::string rf = item("training_accuracy.runs", i);
        m.training_runs.push_back({text(at(runs[i], "file", rf), rf + ".file"),
                                   integer(at(runs[i], "trials", rf), rf + ".trials", 1, 1 << 30),
                                   finite(at(runs[i], "accuracy", rf), rf + ".accuracy", 0, 1),
                                   {}});
        if (runs[i].contains("pair_accuracy")) {
          const auto& pa = array(runs[i].at("pair_accuracy"), rf + ".pair_accuracy", 0, 64);
          for (std::size_t p = 0; p < pa.size(); ++p)
            m.training_runs.back().pair_accuracy.push_back(
                pa[p].is_null() ? std::numeric_limits<double>::quiet_NaN()
                                : finite(pa[p], item(rf + ".pair_accuracy", p), 0, 1));
        }
      }
    }
    return m;
  } catch (const ModelError& e) {
    return makeError(ErrorCode::kBadInput, "model: " + e.message);
  } catch (const std::exception& e) {  // a filter that cannot be designed, a JSON type mismatch
    return makeError(ErrorCode::kBadInput, std::string("model: ") + e.what());
  }
}

Result<Model> loadModel(const std::filesystem::path& file) {
  constexpr std::uintmax_t kMaxBytes = 256u << 20;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  if (ec || !in) return makeError(ErrorCode::kNotFound, LoadError(file.string(), 0, "model", "cannot open the file").what());
  if (size > kMaxBytes) return makeError(ErrorCode::kBadInput, LoadError(file.string(), 0, "model", "larger than 256 MB").what());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto upto = std::min<std::size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    return makeError(ErrorCode::kBadInput, LoadError(file.string(), line, "model", "not valid JSON").what());
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double (1e520)
    return makeError(ErrorCode::kBadInput, LoadError(file.string(), 0, "model", std::string("not readable JSON: ") + e.what()).what());
  }
  auto m = modelFromJson(j);
  if (!m) return makeError(m.error().code, file.string() + ": " + m.error().message);
  return m;
}

nlohmann::json trainingAccuracyJson(const std::vector<RunAccuracy>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json one = {{"file", r.file}, {"trials", r.trials}, {"accuracy", r.accuracy}};
    if (!r.pair_accuracy.empty()) {
      nlohmann::json pairs = nlohmann::json::array();  // null: the run has none of the pair's classes
      for (double a : r.pair_accuracy) pairs.push_back(std::isfinite(a) ? nlohmann::json(a) : nlohmann::json(nullptr));
      one["pair_accuracy"] = pairs;
    }
    list.push_back(std::move(one));
  }
  const auto [mean, sd] = meanSdOfRuns(runs);
  return {{"mean", mean}, {"sd", sd}, {"runs", list}};
}

nlohmann::json cvJson(const CvResult& cv) {
  nlohmann::json j = {{"accuracy", cv.mean_accuracy}, {"sd", cv.sd_accuracy}, {"folds", cv.folds},
                      {"repeats", cv.repeats},        {"seed", cv.seed}};
  if (!cv.confusion.empty()) j["confusion"] = cv.confusion;
  if (std::isfinite(cv.mean_auc)) j["auc"] = {{"mean", cv.mean_auc}, {"sd", cv.sd_auc}};
  return j;
}

nlohmann::json modelJson(const Model& m) {
  nlohmann::json j = m.classifier->toJson(m.layout);
  if (m.cv) j["cv"] = cvJson(*m.cv);
  if (!m.provenance.is_null()) j["provenance"] = m.provenance;
  if (!m.training_runs.empty()) j["training_accuracy"] = trainingAccuracyJson(m.training_runs);
  if (m.adaptation.on) j["adaptation"] = adaptationJson(m.adaptation);
  return j;
}

}  // namespace sabci::decode
