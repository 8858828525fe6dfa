#include "sabci/decode/adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sabci/decode/classifier.hpp"

namespace sabci::decode {

Adaptation fitAdaptation(const PairwiseClassifier& clf, const EpochSet& e, double rate, double cap_sd) {
  Adaptation a;
  a.on = true;
  a.rate = rate;
  a.cap_sd = cap_sd;
  for (std::size_t p = 0; p < clf.pairs().size(); ++p) {
    const auto [ca, cb] = clf.pairs()[p];
    double sum[2] = {0, 0}, n[2] = {0, 0};
    std::vector<double> all;
    for (std::size_t t = 0; t < e.size(); ++t) {
      const int k = e.label[t] == ca ? 0 : e.label[t] == cb ? 1 : -1;
      if (k < 0) continue;
      const PairScore s = clf.pipeline(p).score(e, t);
      const double d = s.sub_epochs > 0 ? s.sum / s.sub_epochs : 0.0;
      sum[k] += d;
      n[k] += 1;
      all.push_back(d);
    }
    PairAdaptation pa;
    for (int k = 0; k < 2; ++k) pa.class_mean[static_cast<std::size_t>(k)] = n[k] > 0 ? sum[k] / n[k] : 0.0;
    pa.global_mean = (pa.class_mean[0] + pa.class_mean[1]) / 2;  // balanced, as the decisions it centres
    double v = 0;
    for (double d : all) v += (d - pa.global_mean) * (d - pa.global_mean);
    pa.decision_sd = all.size() > 1 ? std::max(std::sqrt(v / static_cast<double>(all.size() - 1)), 1e-9) : 1.0;
    a.pairs.push_back(pa);
  }
  return a;
}

nlohmann::json adaptationJson(const Adaptation& a) {
  if (!a.on) return {{"on", false}};
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& p : a.pairs)
  {
    nlohmann::json pj{{"class_mean", {p.class_mean[0], p.class_mean[1]}}, {"global_mean", p.global_mean}, {"decision_sd", p.decision_sd}};
    if (p.state)
      pj["state"] = {{"class_mean", {p.state->class_mean[0], p.state->class_mean[1]}},
                     {"global_mean", p.state->global_mean},
                     {"offset", p.state->offset}};
    pairs.push_back(std::move(pj));
  }
  return {{"on", true}, {"rate", a.rate}, {"cap_sd", a.cap_sd}, {"pairs", pairs}};
}

Adapter::Adapter(const Adaptation& a) : a_(a), offset_(a.pairs.size(), 0.0) {
  for (std::size_t p = 0; p < a.pairs.size(); ++p) {
    const auto& s = a.pairs[p].state;
    m_.push_back(s ? s->class_mean : a.pairs[p].class_mean);
    g_.push_back(s ? s->global_mean : a.pairs[p].global_mean);
    if (s) offset_[p] = s->offset;
  }
}

Adaptation Adapter::now() const {
  Adaptation a = a_;
  for (std::size_t p = 0; p < a.pairs.size(); ++p) a.pairs[p].state = PairAdaptation::State{m_[p], g_[p], offset_[p]};
  return a;
}

std::string Adapter::update(const std::vector<std::pair<int, int>>& pairs, const std::vector<double>& mean_raw, int cued,
                            const std::vector<std::string>& names) {
  std::string log;
  for (std::size_t p = 0; p < pairs.size() && p < a_.pairs.size() && p < mean_raw.size(); ++p) {
    if (!std::isfinite(mean_raw[p])) continue;
    const auto [ca, cb] = pairs[p];
    const PairAdaptation& base = a_.pairs[p];
    double next = offset_[p];
    const char* how = nullptr;
    if (cued >= 0) {
      const int k = cued == ca ? 0 : cued == cb ? 1 : -1;
      if (k < 0) continue;  // a class the pair does not hold says nothing of its boundary
      double& m = m_[p][static_cast<std::size_t>(k)];
      m = (1 - a_.rate) * m + a_.rate * mean_raw[p];
      next = -((m_[p][0] + m_[p][1]) - (base.class_mean[0] + base.class_mean[1])) / 2;
      how = "supervised";
    } else {
      g_[p] = (1 - a_.rate) * g_[p] + a_.rate * mean_raw[p];
      next = -(g_[p] - base.global_mean);
      how = "unsupervised";
    }
    const double cap = a_.cap_sd * base.decision_sd;
    const bool capped = std::abs(next) > cap;
    next = std::clamp(next, -cap, cap);
    char one[160];
    std::snprintf(one, sizeof one, "%s-%s %+.4g -> %+.4g %s%s", names.at(static_cast<std::size_t>(ca)).c_str(),
                  names.at(static_cast<std::size_t>(cb)).c_str(), offset_[p], next, how, capped ? " (capped)" : "");
    log += (log.empty() ? "" : "; ") + std::string(one);
    offset_[p] = next;
  }
  if (!log.empty()) ++trials_adapted_;
  return log;
}

}  // namespace sabci::decode
