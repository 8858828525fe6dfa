#include "sabci/sim/simulated_behaviour.hpp"

#include <cmath>

namespace sabci::sim {

SimulatedBehaviour::SimulatedBehaviour(eeg::SimulatedParticipant& participant, protocol::SessionEngine& engine,
                                       std::uint64_t seed, const control::ProcessController* process)
    : participant_(participant), engine_(engine), process_(process), rng_(seed ^ 0xB5297A4D3F84D5B5ull) {}

MiClass SimulatedBehaviour::choose() {
  if (!process_ || !process_->target()) {
    static constexpr MiClass kChoices[] = {MiClass::kLeftHand, MiClass::kRightHand, MiClass::kRest};
    return kChoices[std::uniform_int_distribution<int>(0, 2)(rng_)];
  }
  if (rests_wanted_ > 0) {
    --rests_wanted_;
    return MiClass::kRest;
  }
  const int axis = static_cast<int>(process_->axis());
  const double to_go = (*process_->target())[axis] - process_->effector()[axis];
  if (std::abs(to_go) >= 5.0 && !last_refused_) return to_go > 0 ? MiClass::kRightHand : MiClass::kLeftHand;
  // This axis is done (or blocked): two RESTs in a row change it.
  last_refused_ = false;
  rests_wanted_ = 1;
  return MiClass::kRest;
}

void SimulatedBehaviour::onEvent(const protocol::SessionEvent& e) {
  if (e.type != EventType::kStimulus) return;
  const double at = e.onset_s;  // session time, as the participant's samples
  participant_.stimulus(at);
  const MiClass c = e.cue.cued() ? *e.cue.cls : choose();
  imagined_[e.trial] = c;
  participant_.imagine(c, at, e.duration_s);
}

void SimulatedBehaviour::onAction(const protocol::ActionReport& r) {
  if (r.trial > 0 && !r.ok) last_refused_ = true;
}

void SimulatedBehaviour::askIntent(int trial) { engine_.answerIntent(trial, imagined(trial)); }

std::optional<MiClass> SimulatedBehaviour::imagined(int trial) const {
  auto it = imagined_.find(trial);
  if (it == imagined_.end()) return std::nullopt;
  return it->second;
}

}  // namespace sabci::sim
