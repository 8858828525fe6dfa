#include "sabci/decode/epochs.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sabci/dsp/iir.hpp"
#include "sabci/eeg/montage.hpp"

namespace sabci::decode {

Result<EventMap> parseEventMap(const std::string& text) {
  EventMap m;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    // The class follows the last '=': labels may hold one (BCI2000 states: StimulusType=1=TARGET).
    const auto eq = item.rfind('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      return makeError(ErrorCode::kBadInput, "event map: '" + item + "' is not LABEL=CLASS");
    m[item.substr(0, eq)] = item.substr(eq + 1);
  }
  if (m.empty()) return makeError(ErrorCode::kBadInput, "event map is empty");
  return m;
}

std::vector<int> EpochSet::countPerClass() const {
  std::vector<int> c(classes.size(), 0);
  for (int l : label) ++c[static_cast<std::size_t>(l)];
  return c;
}

Result<EpochSet> makeEpochs(const std::vector<eeg::Recording>& recs, const EventMap& map, double t0, double t1,
                            double margin, const std::vector<std::string>& only, double margin_after,
                            const AcquisitionChain& acquisition, bool artefact_gate) {
  if (recs.empty()) return makeError(ErrorCode::kBadInput, "no recordings");
  if (!(t1 > t0)) return makeError(ErrorCode::kBadInput, "window: the end must come after the start");
  if (!(margin >= 0 && margin_after >= 0)) return makeError(ErrorCode::kBadInput, "window: negative margin");
  EpochSet e;
  e.channels = recs[0].info.labels;
  e.fs = recs[0].info.sampling_rate_hz;
  e.window_start_s = t0;
  e.window_end_s = t1;
  e.margin_s = margin;
  e.margin_after_s = margin_after;
  e.acquisition = acquisition;
  // the channels cut: all, or (the gate) the EEG's, and the EOG channels the regression reads
  std::vector<std::size_t> keep, eog;
  for (std::size_t c = 0; c < e.channels.size(); ++c) {
    const auto kind = eeg::montage::kindOf(e.channels[c]);
    if (!artefact_gate || kind == eeg::montage::ChannelKind::kEeg) keep.push_back(c);
    if (artefact_gate && kind == eeg::montage::ChannelKind::kEog) eog.push_back(c);
  }
  if (keep.empty()) return makeError(ErrorCode::kBadInput, recs[0].file.string() + ": no EEG channels");
  e.gate.on = artefact_gate;
  std::set<std::string> names;
  for (const auto& [label, cls] : map)
    if (only.empty() || std::find(only.begin(), only.end(), cls) != only.end()) names.insert(cls);
  for (const char* c : {"LHIM", "REST", "RHIM"})
    if (names.erase(c)) e.classes.push_back(c);
  e.classes.insert(e.classes.end(), names.begin(), names.end());
  const std::vector<std::string> all_channels = e.channels;
  const std::size_t stride = all_channels.size();
  for (const auto& r : recs)
    if (r.info.labels != all_channels || r.info.sampling_rate_hz != e.fs)
      return makeError(ErrorCode::kBadInput,
                       r.file.string() + ": channels or sampling rate differ from the first file");
  // the signal before it is cut: the acquisition chain over the whole recording, from its first
  // sample, in doubles as the online decoder runs it on the stream (the same samples, the same
  // arithmetic); without it (and without the regression) the recording's own samples
  auto continuous = [&](const eeg::Recording& r, std::vector<double>& out) -> Status {
    out.assign(r.data.begin(), r.data.end());
    if (!acquisition.on) return {};
    try {
      dsp::SosFilter chain(dsp::acquisitionChain(e.fs, acquisition.mains_hz), stride);
      chain.process(out.data(), static_cast<std::size_t>(r.samples));
    } catch (const std::invalid_argument& err) {
      return makeError(ErrorCode::kBadInput, r.file.string() + ": the acquisition chain: " + err.what());
    }
    return {};
  };
  // the EOG regression, fitted over every recording (artefact_gate.hpp)
  if (!eog.empty()) {
    EogFit fit(eog.size(), keep.size());
    std::vector<double> x;
    for (const auto& r : recs) {
      if (auto st = continuous(r, x); !st) return st.error();
      fit.add(x, stride, eog, keep, static_cast<std::size_t>(r.samples), e.fs);
    }
    if (const auto b = fit.solve()) {
      EogRegression reg;
      for (auto c : eog) reg.eog.push_back(all_channels[c]);
      reg.b = *b;
      e.gate.eog = std::move(reg);
    }
  }
  const bool copy = acquisition.on || e.gate.eog.has_value();
  std::vector<std::string> kept;
  for (auto c : keep) kept.push_back(all_channels[c]);
  e.channels = kept;
  const std::int64_t before = e.samplesBeforeCue(), length = e.epochSamples();
  std::vector<double> sig, n(eog.size()), y(keep.size());
  for (const auto& r : recs) {
    const auto nc = static_cast<Eigen::Index>(keep.size());
    if (copy)
      if (auto st = continuous(r, sig); !st) return st.error();
    auto sample = [&](std::int64_t s, Eigen::Index c) {
      const std::size_t at = static_cast<std::size_t>(s) * stride + keep[static_cast<std::size_t>(c)];
      return copy ? sig[at] : static_cast<double>(r.data[at]);
    };
    auto regressed = [&](std::int64_t s) {  // one sample's EEG less its EOG (subtractEog, as online)
      const double* row = &sig[static_cast<std::size_t>(s) * stride];
      for (std::size_t k = 0; k < eog.size(); ++k) n[k] = row[eog[k]];
      for (std::size_t c = 0; c < keep.size(); ++c) y[c] = row[keep[c]];
      subtractEog(e.gate.eog->b, n.data(), y.data());
    };
    bool first = true;
    for (const auto& ev : r.events) {
      const auto it = map.find(ev.label);
      if (it == map.end()) continue;
      const auto cls = std::find(e.classes.begin(), e.classes.end(), it->second);
      if (cls == e.classes.end()) continue;
      const std::int64_t start = ev.sample - before;
      if (start < 0 || start + length > r.samples) continue;
      auto cut = [&](std::int64_t from, std::int64_t n_samples) {
        Eigen::MatrixXd m(nc, n_samples);
        for (std::int64_t s = 0; s < n_samples; ++s) {
          if (e.gate.eog) {
            regressed(from + s);
            for (Eigen::Index c = 0; c < nc; ++c) m(c, s) = y[static_cast<std::size_t>(c)];
          } else {
            for (Eigen::Index c = 0; c < nc; ++c) m(c, s) = sample(from + s, c);
          }
        }
        return m;
      };
      if (first) {  // the recording's lead-in before its first epoch (recentre.hpp)
        const std::int64_t lead = std::min<std::int64_t>(start, std::llround(kLeadIn_s * e.fs));
        e.lead_in[r.file.string()] = cut(start - lead, lead);
        first = false;
      }
      Eigen::MatrixXd m = cut(start, length);
      e.data.push_back(std::move(m));
      e.label.push_back(static_cast<int>(cls - e.classes.begin()));
      e.source.push_back(r.file.string());
    }
  }
  if (e.classes.size() < 2) return makeError(ErrorCode::kBadInput, "need at least two classes in the event map");
  for (std::size_t c = 0; c < e.classes.size(); ++c)
    if (e.countPerClass()[c] < 2)
      return makeError(ErrorCode::kBadInput, "class " + e.classes[c] + " has fewer than 2 trials");
  return e;
}

Result<LoadedEpochs> loadEpochs(const std::vector<std::string>& inputs, const std::string& event_map, double t0_s,
                                double t1_s, const std::vector<std::string>& only_classes,
                                const eeg::RunSelection& runs,
                                const AcquisitionChain& acquisition, bool artefact_gate) {
  auto files = eeg::expandInputs(inputs, runs);
  if (!files) return files.error();
  LoadedEpochs out;
  std::vector<eeg::Recording> recs;
  for (const auto& f : *files) {
    auto r = eeg::loadRecording(f);
    if (!r) return r.error();
    recs.push_back(std::move(r.value()));
    out.files.push_back(f.string());
  }
  auto map = parseEventMap(event_map);
  if (!map) return makeError(map.error().code, "events: " + map.error().message);
  auto e = makeEpochs(recs, *map, t0_s, t1_s, kMarginBefore_s, only_classes, kMarginAfter_s, acquisition, artefact_gate);
  if (!e) return e.error();
  out.epochs = std::move(e.value());
  return out;
}

}  // namespace sabci::decode
