#pragma once
// What the simulated participant does in a run: at each stimulus it attends (a P300 follows)
// and imagines for the stimulus' duration. Cued: the class shown. Uncued process control: the
// move that brings the effector towards the target along the current axis, and two RESTs to
// change axis once that axis is done (or a step was refused). Uncued goal selection: a seeded
// random choice of LHIM, RHIM or REST, which it also states when asked for its intent.
#include <map>
#include <random>

#include "sabci/control/process_controller.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/protocol/session_engine.hpp"

namespace sabci::sim {

class SimulatedBehaviour final : public protocol::SessionObserver, public protocol::IntentSource {
 public:
  SimulatedBehaviour(eeg::SimulatedParticipant& participant, protocol::SessionEngine& engine, std::uint64_t seed,
                     const control::ProcessController* process = nullptr);

  void onEvent(const protocol::SessionEvent& e) override;
  void onAction(const protocol::ActionReport& r) override;
  void askIntent(int trial) override;  // answered at once: what it imagined

  // The class it imagined for `trial` (empty if not yet).
  std::optional<MiClass> imagined(int trial) const;

 private:
  MiClass choose();
  eeg::SimulatedParticipant& participant_;
  protocol::SessionEngine& engine_;
  const control::ProcessController* process_;
  std::mt19937_64 rng_;
  std::map<int, MiClass> imagined_;
  bool last_refused_ = false;
  int rests_wanted_ = 0;  // RESTs still to imagine for an axis change
};

}  // namespace sabci::sim
