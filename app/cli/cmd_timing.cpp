// sabci-cli timing (CLI.md; docs/timing.md): how late each part of the loop was, measured on the
// recording's own sensor channels (analysis/timing.hpp): per event type the lag from its
// displayed onset (else its software onset) to the sensor's onset in the EEG's time base.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "interrupt_watcher.hpp"
#include "sabci/analysis/timing.hpp"
#include "sabci/study/timing_check.hpp"

namespace sabci::cli {
namespace {

using nlohmann::json;

std::optional<analysis::SensorChannel> sensorOption(const Args& a, const char* name) {
  const auto v = a.get(name);
  if (!v) return std::nullopt;
  analysis::SensorChannel s;
  s.channel = *v;
  if (const auto colon = v->rfind(':'); colon != std::string::npos) {
    const std::string pol = v->substr(colon + 1);
    if (pol != "positive" && pol != "negative")
      throw UsageError(std::string("--") + name + ": '" + pol + "' is not positive or negative");
    s.channel = v->substr(0, colon);
    s.polarity = pol == "positive" ? 1 : -1;
  }
  if (s.channel.empty()) throw UsageError(std::string("--") + name + ": name a channel");
  return s;
}

// One histogram per measured event type, side by side: the lag in 1 ms bins.
bool plot(const std::vector<analysis::RecordingTiming>& all, const std::string& file) {
  std::vector<const analysis::EventTiming*> panels;
  for (const auto& r : all)
    for (const auto& e : r.events)
      if (e.lag.n > 0) panels.push_back(&e);
  if (panels.empty()) return false;
  const int pw = 420, ph = 240, left = 50, top = 44, bottom = 46;
  cv::Mat img(top + ph + bottom, static_cast<int>(panels.size()) * (pw + left) + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(30, 30, 30), bar(180, 110, 40), mean(40, 40, 200);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const analysis::EventTiming& e = *panels[p];
    const int x0 = left + static_cast<int>(p) * (pw + left);
    const double lo = std::floor(e.lag.min) - 2, hi = std::ceil(e.lag.max) + 2;
    const int bins = static_cast<int>(hi - lo);
    std::vector<int> counts(static_cast<std::size_t>(bins), 0);
    for (double v : e.lags_ms) counts[static_cast<std::size_t>(std::clamp(static_cast<int>(v - lo), 0, bins - 1))]++;
    const int most = std::max(1, *std::max_element(counts.begin(), counts.end()));
    const double bw = static_cast<double>(pw) / bins;
    for (int b = 0; b < bins; ++b) {
      const int h = static_cast<int>(std::lround(static_cast<double>(counts[static_cast<std::size_t>(b)]) / most * (ph - 10)));
      if (h > 0)
        cv::rectangle(img, {x0 + static_cast<int>(b * bw) + 1, top + ph - h}, {x0 + static_cast<int>((b + 1) * bw) - 1, top + ph},
                      bar, cv::FILLED);
    }
    cv::line(img, {x0, top + ph}, {x0 + pw, top + ph}, ink);
    const int mx = x0 + static_cast<int>((e.lag.mean - lo) * bw);
    cv::line(img, {mx, top}, {mx, top + ph}, mean, 1, cv::LINE_AA);
    for (int t = static_cast<int>(lo); t <= static_cast<int>(hi); ++t)
      if (t % 5 == 0)
        cv::putText(img, std::to_string(t), {x0 + static_cast<int>((t - lo) * bw) - 8, top + ph + 16}, font, 0.38, ink, 1, cv::LINE_AA);
    char head[200], foot[160];
    std::snprintf(head, sizeof head, "%s (%s %s): %.1f +- %.2f ms", e.event_type.c_str(), e.sensor.c_str(),
                  e.channel.c_str(), e.lag.mean, e.lag.sd);
    std::snprintf(foot, sizeof foot, "ms from %s; n %d, missed %d, extra %d", e.from_displayed ? "displayed onset" : "onset",
                  e.lag.n, e.missed, e.extra);
    cv::putText(img, head, {x0, 20}, font, 0.45, ink, 1, cv::LINE_AA);
    cv::putText(img, foot, {x0, top + ph + 36}, font, 0.38, ink, 1, cv::LINE_AA);
  }
  return cv::imwrite(file, img);
}

int runTiming(const Args& a) {
  analysis::TimingSensors given;
  given.photodiode = sensorOption(a, "photodiode");
  given.audio = sensorOption(a, "audio");
  std::vector<analysis::RecordingTiming> all;
  for (const auto& f : a.positional()) {
    auto t = analysis::measureRecording(f, given);
    if (!t) return fail(a, t.error());
    all.push_back(std::move(*t));
  }
  if (const auto png = a.get("png"); png && !plot(all, *png)) return fail(a, kRuntime, "cannot write " + *png);
  if (a.has("write"))
    for (const auto& t : all)
      if (auto w = analysis::writeTimingSidecars(t); !w) return fail(a, w.error());
  if (a.json()) {
    json out = json::array();
    for (const auto& t : all) out.push_back(analysis::recordingTimingJson(t));
    std::cout << (out.size() == 1 ? out[0] : json{{"recordings", out}}).dump(2) << "\n";
    return kOk;
  }
  for (const auto& t : all) {
    std::printf("%s (%s):\n", t.file.filename().c_str(), t.sensors_from.empty() ? "no sensor" : t.sensors_from.c_str());
    for (const auto& e : t.events) {
      if (e.lag.n == 0) {
        std::printf("  %-9s %s %s: no onset paired (%d events, %d onsets)\n", e.event_type.c_str(), e.sensor.c_str(),
                    e.channel.c_str(), e.events, e.onsets);
        continue;
      }
      std::printf("  %-9s %s %s: %.2f ms +- %.2f (median %.2f, p95 %.2f, max %.2f) from the %s; %d of %d, missed %d, extra %d\n",
                  e.event_type.c_str(), e.sensor.c_str(), e.channel.c_str(), e.lag.mean, e.lag.sd, e.lag.median, e.lag.p95,
                  e.lag.max, e.from_displayed ? "displayed onset" : "software onset", e.lag.n, e.events, e.missed, e.extra);
      if (e.from_displayed)
        std::printf("  %-9s from the software onset: %.2f ms +- %.2f\n", "", e.onset_lag.mean, e.onset_lag.sd);
    }
    if (t.loop.defined()) {
      const auto show = [](const char* what, const analysis::LagStats& s) {
        if (s.n == 0)
          std::printf("  %-44s none\n", what);
        else
          std::printf("  %-44s %.2f ms +- %.2f (p95 %.2f, max %.2f; n %d)\n", what, s.mean, s.sd, s.p95, s.max, s.n);
      };
      std::printf("  the loop to the arm (%d decisions, %d moved it):\n", t.loop.decisions, t.loop.moves);
      show("epoch end -> decision", t.loop.epoch_to_decision);
      show("decision -> first goal byte", t.loop.decision_to_wire);
      show("first goal byte -> first movement (read back)", t.loop.wire_to_motion);
    }
  }
  return kOk;
}

int runCheck(const Args& a) {
  study::TimingCheckConfig c;
  c.rig_file = a.get("rig", "");
  c.root = a.get("out", ".");
  c.flashes = static_cast<int>(a.number("flashes", 0));
  const std::string speed = a.get("speed", "max");
  if (speed != "max" && speed != "1") throw UsageError("--speed: max or 1");
  c.speed = speed == "max" ? study::Speed::kMax : study::Speed::kRealTime;
  auto check = study::TimingCheck::open(c);
  if (!check) return fail(a, check.error());
  InterruptWatcher stop(**check, "timing check");
  auto o = (*check)->start();
  if (!o) return fail(a, o.error());
  if (a.json()) {
    std::cout << study::timingCheckJson(*o).dump(2) << "\n";
  } else {
    std::printf("timing check of %s, %s: %s\n", o->rig.c_str(), o->date.c_str(), o->passed ? "PASS" : "FAIL");
    for (const auto& e : o->timing.events)
      if (e.lag.n > 0)
        std::printf("  %-9s %.2f ms, jitter %.2f ms SD (limit %.2f), missed %d, extra %d\n", e.event_type.c_str(), e.lag.mean,
                    e.lag.sd, e.event_type == "beep" ? o->audio_limit_ms : o->display_limit_ms, e.missed, e.extra);
    for (const auto& f : o->failures) std::printf("  over the limits: %s\n", f.c_str());
    std::printf("verdict: %s\n", o->verdict_file.c_str());
  }
  return o->passed ? kOk : kRefused;
}

}  // namespace

Command analysisTiming() {
  Command c;
  c.name = "timing";
  c.summary = "how late the stimulus's light and the beep's sound reached the EEG (photodiode and audio channels)";
  c.usage = "RECORDING... [--photodiode CH[:positive|negative]] [--audio CH[:positive|negative]] [--write] [--json] [--png OUT.png]";
  c.options = {{"photodiode", "CH", "the photodiode's channel (default: the run's rig, sensors.photodiode)"},
               {"audio", "CH", "the audio channel (default: the run's rig, sensors.audio)"},
               {"write", "", "into a sabci run's recording: derivatives/sabci-timing/.../<run>_timing.json and the notes in the events sidecar's onset Description (a run with sensors writes them itself)"},
               {"json", "", "JSON output"},
               {"png", "OUT.png", "a histogram of each lag"}};
  c.minPositional = 1;
  c.maxPositional = -1;
  c.positionalInputs = true;
  c.run = runTiming;
  Command check;
  check.name = "check";
  check.summary = "the timing self-test: N flashes and beeps on the rig, measured, pass or fail (exit 3) against its limits";
  check.usage = "--rig R.yaml [--flashes N] [--out ROOT] [--speed max|1] [--json]";
  check.options = {{"rig", "R.yaml", "the rig (with sensors:)", Check::kInput},
                   {"flashes", "N", "how many (even; default the rig's sensors.check.flashes, 20)", Check::kCount},
                   {"out", "ROOT", "the study's data folder: the check goes to ROOT/derivatives/sabci-timing/checks (default .)"},
                   {"speed", "max|1", "max: simulated time (a simulated rig; default), 1: real time"},
                   {"json", "", "JSON output"}};
  check.run = runCheck;
  c.subcommands = {check};
  return c;
}

}  // namespace sabci::cli
