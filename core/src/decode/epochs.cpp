#include "sabci/decode/epochs.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sabci/dsp/iir.hpp"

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
                            const AcquisitionChain& acquisition) {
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
  std::set<std::string> names;
  for (const auto& [label, cls] : map)
    if (only.empty() || std::find(only.begin(), only.end(), cls) != only.end()) names.insert(cls);
  for (const char* c : {"LHIM", "REST", "RHIM"})
    if (names.erase(c)) e.classes.push_back(c);
  e.classes.insert(e.classes.end(), names.begin(), names.end());
  const std::int64_t before = e.samplesBeforeCue(), length = e.epochSamples();
  for (const auto& r : recs) {
    if (r.info.labels != e.channels || r.info.sampling_rate_hz != e.fs)
      return makeError(ErrorCode::kBadInput,
                       r.file.string() + ": channels or sampling rate differ from the first file");
    const auto nc = static_cast<Eigen::Index>(e.channels.size());
    // the acquisition chain over the whole recording, from its first sample, in doubles as the
    // online decoder runs it on the stream (the same samples, the same arithmetic)
    std::vector<double> acquired;
    if (acquisition.on) {
      acquired.assign(r.data.begin(), r.data.end());
      try {
        dsp::SosFilter chain(dsp::acquisitionChain(e.fs, acquisition.mains_hz), e.channels.size());
        chain.process(acquired.data(), static_cast<std::size_t>(r.samples));
      } catch (const std::invalid_argument& err) {
        return makeError(ErrorCode::kBadInput, r.file.string() + ": the acquisition chain: " + err.what());
      }
    }
    auto sample = [&](std::int64_t s, Eigen::Index c) {
      return acquisition.on ? acquired[static_cast<std::size_t>(s) * static_cast<std::size_t>(nc) + static_cast<std::size_t>(c)]
                            : static_cast<double>(r.at(s, static_cast<std::size_t>(c)));
    };
    for (const auto& ev : r.events) {
      const auto it = map.find(ev.label);
      if (it == map.end()) continue;
      const auto cls = std::find(e.classes.begin(), e.classes.end(), it->second);
      if (cls == e.classes.end()) continue;
      const std::int64_t start = ev.sample - before;
      if (start < 0 || start + length > r.samples) continue;
      Eigen::MatrixXd m(nc, length);
      for (std::int64_t s = 0; s < length; ++s)
        for (Eigen::Index c = 0; c < nc; ++c) m(c, s) = sample(start + s, c);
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
                                const AcquisitionChain& acquisition) {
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
  auto e = makeEpochs(recs, *map, t0_s, t1_s, kMarginBefore_s, only_classes, kMarginAfter_s, acquisition);
  if (!e) return e.error();
  out.epochs = std::move(e.value());
  return out;
}

}  // namespace sabci::decode
