#include "sabci/sim/simulated_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "sabci/eeg/montage.hpp"

namespace sabci::sim {

eeg::SimulatedSensors simulatedSensors(const rig::Sensors& s, const std::vector<std::string>& labels) {
  eeg::SimulatedSensors out;
  const auto index = [&labels](const std::string& channel) {
    const std::string want = eeg::montage::normalise(channel);
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == want || labels[i] == channel) return static_cast<int>(i);
    return -1;
  };
  if (s.photodiode) {
    out.photodiode = index(s.photodiode->channel);
    out.photodiode_polarity = s.photodiode->polarity;
  }
  if (s.audio) {
    out.audio = index(s.audio->channel);
    out.audio_polarity = s.audio->polarity;
  }
  const rig::SimulatedTiming& t = s.simulated;
  out.display_lag_s = t.display_lag_ms / 1000;
  out.display_jitter_s = t.display_jitter_ms / 1000;
  out.audio_lag_s = t.audio_lag_ms / 1000;
  out.amplifier_delay_s = t.amplifier_delay_ms / 1000;
  out.flash_s = s.patch.frames / t.refresh_hz;
  return out;
}

SimulatedSensorsHook::SimulatedSensorsHook(eeg::SimulatedParticipant& participant, protocol::SessionEngine& engine,
                                           time::Clock& clock, const rig::Sensors& sensors, double beep_s,
                                           std::uint64_t seed, bool flips_itself)
    : participant_(participant),
      engine_(engine),
      clock_(clock),
      period_s_(1.0 / sensors.simulated.refresh_hz),
      phase_s_(0),
      beep_s_(beep_s > 0 ? std::min(beep_s, 0.2) : 0.1),
      flips_itself_(flips_itself) {
  std::mt19937_64 rng(seed * 2654435761u + 11);
  phase_s_ = std::uniform_real_distribution<double>(0, period_s_)(rng);
}

double SimulatedSensorsHook::nextFlip(double t) const {
  return phase_s_ + std::ceil((t - phase_s_) / period_s_ - 1e-9) * period_s_;
}

void SimulatedSensorsHook::onEvent(const protocol::SessionEvent& e) {
  if (e.type == EventType::kBeep) participant_.sound(e.onset_s, beep_s_);  // the sound effect starts at once
  if (e.type == EventType::kStimulus) {
    stimuli_.insert(e.id);
    while (stimuli_.size() > 64) stimuli_.erase(stimuli_.begin());  // never displayed: forgotten
  }
  if (flips_itself_ && shownOnScreen(e.type)) {
    const double flip = nextFlip(e.onset_s);
    const std::int64_t id = e.id;
    clock_.schedule(time::fromSeconds(flip), [this, id, flip] { engine_.reportDisplayed(id, flip); });
  }
}

void SimulatedSensorsHook::onDisplayed(std::int64_t id, double displayed_s) {
  if (stimuli_.erase(id) > 0) participant_.flash(displayed_s);  // the patch turns white on this frame
}

}  // namespace sabci::sim
