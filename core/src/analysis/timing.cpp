#include "sabci/analysis/timing.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "sabci/analysis/performance.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/eeg/montage.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/session/bids_files.hpp"

namespace sabci::analysis {
namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
double quantile(std::vector<double> v, double q) {  // linear between order statistics
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}
}  // namespace

Result<OnsetDetection> detectOnsets(const float* x, std::size_t n, std::size_t stride, double fs, int polarity,
                                    SensorSignal kind, const DetectOptions& o) {
  if (n < 16 || !(fs > 0)) return makeError(ErrorCode::kBadInput, "too few samples to find onsets");
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k) y[k] = static_cast<double>(x[k * stride]);
  for (double v : y)
    if (!std::isfinite(v)) return makeError(ErrorCode::kBadInput, "the channel holds a value that is not a number");
  if (kind == SensorSignal::kTone) {
    const double m = median(y);
    for (double& v : y) v = std::abs(v - m);
  } else {
    for (double& v : y) v *= polarity >= 0 ? 1.0 : -1.0;
  }
  OnsetDetection d;
  d.rest = median(y);
  std::vector<double> dev(n);
  for (std::size_t k = 0; k < n; ++k) dev[k] = std::abs(y[k] - d.rest);
  d.noise_sd = 1.4826 * median(dev);
  const double top = *std::max_element(y.begin(), y.end());
  std::vector<double> upper;
  for (double v : y)
    if (v > (d.rest + top) / 2) upper.push_back(v);
  d.on = median(upper);
  const double span = d.on - d.rest;
  if (!(span > 20 * std::max(d.noise_sd, 1e-9)))
    return makeError(ErrorCode::kBadInput,
                     "the channel has one level, not two (rest " + std::to_string(d.rest) + ", highest " +
                         std::to_string(top) + ", noise SD " + std::to_string(d.noise_sd) +
                         "): no onset on it, or the wrong channel or polarity");
  const double on_at = d.rest + o.on_fraction * span, off_at = d.rest + o.off_fraction * span;
  const auto hold = static_cast<std::size_t>(std::max(1.0, std::round(o.hold_s * fs)));
  std::size_t quiet = hold;  // samples below off_at in a row (armed from the start)
  for (std::size_t k = 0; k < n; ++k) {
    if (quiet >= hold && y[k] >= on_at) {
      double t = static_cast<double>(k);
      if (k > 0 && y[k] > y[k - 1]) t = static_cast<double>(k - 1) + (on_at - y[k - 1]) / (y[k] - y[k - 1]);
      d.onsets_s.push_back(t / fs);
      quiet = 0;
      if (d.onsets_s.size() > 1000000) break;  // bounded
      continue;
    }
    quiet = y[k] < off_at ? quiet + 1 : 0;
  }
  return d;
}

LagStats lagStats(std::vector<double> v) {
  LagStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.median = quantile(v, 0.5);
  s.p95 = quantile(v, 0.95);
  s.max = *std::max_element(v.begin(), v.end());
  s.min = *std::min_element(v.begin(), v.end());
  return s;
}

EventTiming pairOnsets(const std::vector<TimedEvent>& events, const std::vector<double>& onsets_s, double max_lag_s) {
  EventTiming t;
  t.events = static_cast<int>(events.size());
  t.onsets = static_cast<int>(onsets_s.size());
  std::vector<bool> used(onsets_s.size(), false);
  std::vector<double> from_onset, from_displayed;
  bool all_displayed = true;
  std::size_t next = 0;  // onsets are in time order; events too
  for (const auto& e : events) {
    const bool shown = std::isfinite(e.displayed_s);
    const double ref = shown ? e.displayed_s : e.onset_s;
    while (next < onsets_s.size() && onsets_s[next] < ref - 0.005) ++next;
    if (next < onsets_s.size() && onsets_s[next] <= ref + max_lag_s) {
      used[next] = true;
      from_onset.push_back(1000 * (onsets_s[next] - e.onset_s));
      from_displayed.push_back(1000 * (onsets_s[next] - ref));
      all_displayed = all_displayed && shown;
      ++next;
    } else {
      ++t.missed;
    }
  }
  for (bool u : used) t.extra += u ? 0 : 1;
  t.from_displayed = all_displayed && !from_displayed.empty();
  t.lags_ms = t.from_displayed ? from_displayed : from_onset;
  t.lag = lagStats(t.lags_ms);
  t.onset_lag = lagStats(from_onset);
  return t;
}

nlohmann::json lagJson(const LagStats& s) {
  if (s.n == 0) return nullptr;
  return {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}, {"min", s.min}};
}

nlohmann::json eventTimingJson(const EventTiming& t, double bin_ms) {
  nlohmann::json j{{"sensor", t.sensor},
                   {"channel", t.channel},
                   {"events", t.events},
                   {"onsets", t.onsets},
                   {"missed", t.missed},
                   {"extra", t.extra},
                   {"lag_from", t.from_displayed ? "displayed_onset" : "onset"},
                   {"lag_ms", lagJson(t.lag)},
                   {"onset_lag_ms", lagJson(t.onset_lag)}};
  if (t.lag.n > 0 && bin_ms > 0) {
    const double from = std::floor(t.lag.min / bin_ms) * bin_ms;
    const auto bins = static_cast<std::size_t>(std::min(1000.0, std::floor((t.lag.max - from) / bin_ms) + 1));
    std::vector<int> counts(bins, 0);
    for (double x : t.lags_ms) counts[std::min(bins - 1, static_cast<std::size_t>((x - from) / bin_ms))]++;
    j["histogram"] = {{"from_ms", from}, {"bin_ms", bin_ms}, {"counts", counts}};
  }
  return j;
}

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
// "stimulus", "beep" or "" for a recording's event label
std::string eventKind(const std::string& label) {
  const std::string l = lower(label);
  if (l.rfind("stimulus", 0) == 0 || l == "lhim" || l == "rhim" || l == "rest" || l == "imagine") return "stimulus";
  if (l.rfind("beep", 0) == 0) return "beep";
  return "";
}
double number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v) ? v : std::nan("");
  } catch (...) {
    return std::nan("");
  }
}
}  // namespace

Result<RecordingTiming> measureRecording(const std::filesystem::path& file, const TimingSensors& given) {
  RecordingTiming out;
  out.file = file;
  TimingSensors sensors = given;
  std::error_code ec;
  const bool bids = file.filename().string().size() > 8 && file.filename().string().find("_eeg.") != std::string::npos;
  const session::RunLayout layout = session::runLayoutOfEeg(file);
  if (sensors.any()) {
    out.sensors_from = "given";
  } else if (bids && std::filesystem::exists(layout.rig_copy, ec)) {
    try {
      const rig::Rig r = rig::loadRig(layout.rig_copy);
      if (r.sensors.photodiode) sensors.photodiode = SensorChannel{r.sensors.photodiode->channel, r.sensors.photodiode->polarity};
      if (r.sensors.audio) sensors.audio = SensorChannel{r.sensors.audio->channel, r.sensors.audio->polarity};
    } catch (const LoadError& e) {
      return makeError(ErrorCode::kBadInput, std::string("the run's rig: ") + e.what());
    }
    out.sensors_from = "the run's rig (" + layout.rig_copy.filename().string() + ")";
  }
  // the run's events table (with displayed_onset), read once: the loop's decisions and the sensors' events
  const bool has_events = bids && std::filesystem::exists(layout.events, ec);
  const auto event_rows = has_events ? readTsv(layout.events) : std::vector<std::map<std::string, std::string>>{};
  // the loop to the arm, from the run's files
  if (has_events && std::filesystem::exists(layout.robot, ec) && std::filesystem::exists(layout.model_copy, ec)) {
    std::ifstream in(layout.model_copy);
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    if (m.is_object() && m.contains("window_s") && m["window_s"].is_array() && m["window_s"].size() == 2 &&
        m["window_s"][1].is_number()) {
      const double after = m.value("margin_after_s", nlohmann::json(0.0)).is_number() ? m.value("margin_after_s", 0.0) : 0.0;
      out.loop = loopTiming(event_rows, readTsv(layout.robot), m["window_s"][1].get<double>() + after);
    }
  }
  if (!sensors.any()) {
    if (out.loop.defined()) return out;
    return makeError(ErrorCode::kBadInput, file.string() + ": no sensor channel: the run's rig names none (rig sensors:); give --photodiode CH or --audio CH");
  }
  auto rec = eeg::loadRecording(file);
  if (!rec) return rec.error();
  out.fs = rec->info.sampling_rate_hz;
  // the events: the run's events table (with displayed_onset) when there is one, else the recording's
  std::map<std::string, std::vector<TimedEvent>> events;
  if (has_events && file.extension() != ".xdf") {
    for (const auto& row : event_rows) {
      const auto type = row.find("trial_type"), onset = row.find("onset"), shown = row.find("displayed_onset");
      if (type == row.end() || onset == row.end()) continue;
      TimedEvent e;
      e.onset_s = number(onset->second);
      if (!std::isfinite(e.onset_s)) continue;
      if (shown != row.end()) e.displayed_s = number(shown->second);
      if (type->second == "stimulus" || type->second == "beep") events[type->second].push_back(e);
    }
  } else {
    for (const auto& e : rec->events)
      if (const std::string k = eventKind(e.label); !k.empty()) events[k].push_back({e.onset_s, std::nan("")});
  }
  for (auto& [k, v] : events)
    std::sort(v.begin(), v.end(), [](const TimedEvent& a, const TimedEvent& b) { return a.onset_s < b.onset_s; });
  const auto measure = [&](const SensorChannel& s, const char* sensor, const char* type, SensorSignal kind) -> Status {
    const std::string want = eeg::montage::normalise(s.channel);
    std::size_t ch = rec->info.channelCount();
    for (std::size_t i = 0; i < rec->info.labels.size(); ++i)
      if (rec->info.labels[i] == want || rec->info.labels[i] == s.channel) ch = i;
    if (ch == rec->info.channelCount())
      return makeError(ErrorCode::kBadInput, file.string() + ": " + sensor + " channel " + s.channel + " is not in the recording");
    DetectOptions o;
    if (kind == SensorSignal::kTone) o.on_fraction = 0.3, o.off_fraction = 0.15;
    auto d = detectOnsets(rec->data.data() + ch, static_cast<std::size_t>(rec->samples), rec->info.channelCount(), out.fs,
                          s.polarity, kind, o);
    if (!d) return makeError(ErrorCode::kBadInput, file.string() + ": " + sensor + " channel " + s.channel + ": " + d.error().message);
    EventTiming t = pairOnsets(events[type], d->onsets_s);
    t.event_type = type;
    t.sensor = sensor;
    t.channel = s.channel;
    out.events.push_back(std::move(t));
    return {};
  };
  if (sensors.photodiode)
    if (auto s = measure(*sensors.photodiode, "photodiode", "stimulus", SensorSignal::kLevel); !s) return s.error();
  if (sensors.audio && !events["beep"].empty())
    if (auto s = measure(*sensors.audio, "audio", "beep", SensorSignal::kTone); !s) return s.error();
  return out;
}

std::string timingNotes(const RecordingTiming& t) {
  std::string out;
  for (const auto& e : t.events) {
    char line[400];
    if (e.lag.n == 0)
      std::snprintf(line, sizeof line, "%s: no onset found on %s %s (%d events)", e.event_type.c_str(), e.sensor.c_str(),
                    e.channel.c_str(), e.events);
    else
      std::snprintf(line, sizeof line,
                    "%s %.1f ms (SD %.1f, p95 %.1f, n %d of %d, missed %d, extra %d) from %s to %s %s in the EEG's time base",
                    e.event_type.c_str(), e.lag.mean, e.lag.sd, e.lag.p95, e.lag.n, e.events, e.missed, e.extra,
                    e.from_displayed ? "displayed_onset" : "onset", e.sensor.c_str(), e.channel.c_str());
    out += (out.empty() ? "" : "; ") + std::string(line);
  }
  return "Measured by sabci-cli timing: " + (out.empty() ? std::string("no sensor") : out);
}

Status writeTimingSidecars(const RecordingTiming& t) {
  const std::string name = t.file.filename().string();
  if (name.size() < 9 || name.substr(name.size() - 8) != "_eeg.bdf")
    return makeError(ErrorCode::kBadInput, t.file.string() + ": not a sabci run's recording (sub-*/ses-*/eeg/*_eeg.bdf)");
  const session::RunLayout l = session::runLayoutOfEeg(t.file);
  try {
    std::error_code ec;
    std::filesystem::create_directories(l.timing.parent_path(), ec);
    if (ec) return makeError(ErrorCode::kIo, "cannot create " + l.timing.parent_path().string() + ": " + ec.message());
    const auto description = l.timing_root / "dataset_description.json";
    if (!std::filesystem::exists(description, ec))
      session::writeJsonFile(description, {{"Name", "sabci timing: the lags measured on each run's sensor channels"},
                                           {"BIDSVersion", "1.8.0"},
                                           {"DatasetType", "derivative"},
                                           {"GeneratedBy", {{{"Name", "sabci-cli timing"}}}}});
    nlohmann::json j = recordingTimingJson(t);
    j["recording"] = t.file.filename().string();
    session::writeJsonFile(l.timing, j);
    nlohmann::json events;
    {
      std::ifstream in(l.events_json);
      if (!in) return makeError(ErrorCode::kIo, "cannot read " + l.events_json.string());
      events = nlohmann::json::parse(in, nullptr, false);
    }
    if (!events.is_object() || !events.contains("onset") || !events["onset"].is_object() ||
        !events["onset"].value("Description", nlohmann::json()).is_string())
      return makeError(ErrorCode::kBadInput, l.events_json.string() + ":1: onset.Description: not a sabci events sidecar");
    std::string d = events["onset"]["Description"];
    if (const auto at = d.find(" Measured by sabci-cli timing:"); at != std::string::npos) d.erase(at);  // the last one
    events["onset"]["Description"] = d + " " + timingNotes(t) + ".";
    session::writeJsonFile(l.events_json, events);
  } catch (const std::exception& e) {
    return makeError(ErrorCode::kIo, std::string("cannot write the timing sidecars: ") + e.what());
  }
  return {};
}

LoopTiming loopTiming(const std::vector<std::map<std::string, std::string>>& events,
                      const std::vector<std::map<std::string, std::string>>& robot, double window_end_s) {
  const auto cell = [](const std::map<std::string, std::string>& row, const char* key) {
    const auto it = row.find(key);
    return it == row.end() ? std::string() : it->second;
  };
  std::vector<double> stimuli, decisions, moves, motions;
  for (const auto& row : events) {
    const double t = number(cell(row, "onset"));
    if (!std::isfinite(t)) continue;
    if (cell(row, "trial_type") == "stimulus") stimuli.push_back(t);
    if (cell(row, "trial_type") == "decision") decisions.push_back(t);
  }
  for (const auto& row : robot) {
    const double t = number(cell(row, "time_s"));
    if (!std::isfinite(t)) continue;
    if (cell(row, "what") == "move") moves.push_back(t);
    if (cell(row, "what") == "motion") motions.push_back(t);
  }
  for (auto* v : {&stimuli, &decisions, &moves, &motions}) std::sort(v->begin(), v->end());
  std::vector<double> e2d, d2w, w2m;
  LoopTiming l;
  for (const double d : decisions) {
    const auto s = std::upper_bound(stimuli.begin(), stimuli.end(), d + 1e-9);
    if (s == stimuli.begin()) continue;
    ++l.decisions;
    e2d.push_back(1000 * (d - (*std::prev(s) + window_end_s)));
    const double next_stimulus = s == stimuli.end() ? d + 60 : *s;
    const auto w = std::lower_bound(moves.begin(), moves.end(), d - 1e-9);
    if (w == moves.end() || *w >= next_stimulus) continue;  // this decision moved nothing (REST, refused)
    ++l.moves;
    d2w.push_back(1000 * (*w - d));
    const double next_move = std::next(w) == moves.end() ? next_stimulus : std::min(*std::next(w), next_stimulus);
    const auto m = std::lower_bound(motions.begin(), motions.end(), *w - 1e-9);
    if (m != motions.end() && *m < next_move) w2m.push_back(1000 * (*m - *w));
  }
  l.epoch_to_decision = lagStats(e2d);
  l.decision_to_wire = lagStats(d2w);
  l.wire_to_motion = lagStats(w2m);
  return l;
}

nlohmann::json recordingTimingJson(const RecordingTiming& t) {
  nlohmann::json ev = nlohmann::json::object();
  for (const auto& e : t.events) ev[e.event_type] = eventTimingJson(e);
  nlohmann::json j{{"recording", t.file.string()}, {"sampling_rate_hz", t.fs}, {"sensors_from", t.sensors_from}, {"events", ev}};
  if (t.loop.defined())
    j["loop_ms"] = {{"decisions", t.loop.decisions},
                    {"moves", t.loop.moves},
                    {"epoch_to_decision", lagJson(t.loop.epoch_to_decision)},
                    {"decision_to_wire", lagJson(t.loop.decision_to_wire)},
                    {"wire_to_motion", lagJson(t.loop.wire_to_motion)}};
  return j;
}

}  // namespace sabci::analysis
