#pragma once
// The simulated rig's timing sensors (rig `sensors:`, docs/timing.md; issue "Timing a lab can
// prove"). Drives the simulated amplifier's photodiode channel from the frames the participant
// window actually flushed (its displayed reports: the console's window, or, in a run with no
// window, the simulated display below) and its audio channel from each beep's output time.
//
// The simulated display (flips_itself): with no participant window, each on-screen event
// (shownOnScreen: baseline, cross, stimulus) is shown on the display's next vertical blank after
// its software onset (a refresh_hz display whose blanks fall at a phase drawn from the seed), and
// its displayed onset is reported to the engine then, as the window reports its flushed frame.
#include <cstdint>
#include <set>

#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/protocol/session_engine.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::sim {

// The simulated participant's sensors from the rig: channel indexes in `labels` (the stream's).
eeg::SimulatedSensors simulatedSensors(const rig::Sensors& s, const std::vector<std::string>& labels);

class SimulatedSensorsHook final : public protocol::SessionObserver {
 public:
  SimulatedSensorsHook(eeg::SimulatedParticipant& participant, protocol::SessionEngine& engine, time::Clock& clock,
                       const rig::Sensors& sensors, double beep_s, std::uint64_t seed, bool flips_itself);
  void onEvent(const protocol::SessionEvent& e) override;
  void onDisplayed(std::int64_t id, double displayed_s) override;
  // The first vertical blank at or after t (session seconds).
  double nextFlip(double t) const;

 private:
  eeg::SimulatedParticipant& participant_;
  protocol::SessionEngine& engine_;
  time::Clock& clock_;
  double period_s_, phase_s_, beep_s_;
  bool flips_itself_;
  std::set<std::int64_t> stimuli_;  // the ids of stimulus events not yet displayed
};

}  // namespace sabci::sim
