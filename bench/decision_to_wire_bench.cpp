// Decision to wire (issue 17, docs/architecture.md "Time and threads"): from the epoch's last chunk
// of EEG (62.5 ms of 19 channels at 1000 Hz) to the process-control step's SYNC_WRITE having
// left for the servos: the online decoder's last sub-epoch and vote, the IK, the limits and
// the write, in real time (SystemClock). Goal: within 5 ms.
//
// Side by side in one run, on the in-process simulated bus and on a serial line (a pty with the
// simulated servos behind it, the same bytes as a USB2Dynamixel):
//   fresh = the move starts from the positions the device monitor read (every 50 ms between
//           tasks; robot::ArmSettings::state_fresh 100 ms), what a run does;
//   reads = the peer: state_fresh 0, the four present-position reads before the SYNC_WRITE,
//           what sabci did before.
#include <benchmark/benchmark.h>

#include <chrono>
#include <optional>
#include <thread>

#include "paper_model.hpp"
#include "sabci/control/process_controller.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "servo_line.hpp"

using namespace sabci;
using Clock = std::chrono::steady_clock;

namespace {

using bench::Line;

// The arm on its line; `fresh`: moves start from the monitor's fresh positions (else read first).
struct Bench : bench::ServoLine {
  Bench(Line line, bool fresh) : ServoLine(line, settings(fresh)) {}
  static robot::ArmSettings settings(bool fresh) {
    robot::ArmSettings s;
    if (!fresh) s.state_fresh = time::Nanos::zero();
    return s;
  }
  void runUntil(const bool& done) {
    while (!done) clock.runUntil(clock.now() + std::chrono::milliseconds(5));
  }
};

void BM_DecisionToWire(benchmark::State& state) {
  const auto line = static_cast<Line>(state.range(0));
  const bool fresh = state.range(1) != 0;
  Bench b(line, fresh);
  control::ProcessController pc(*b.arm, b.clock, robot::Arm::homeMm(), std::nullopt);
  bool done = false;
  pc.prepare([&](protocol::ActionReport) { done = true; });
  b.runUntil(done);

  eeg::SimulatedParticipant p(eeg::loadProfileByName("default"), rig::paperMontage(), 1000.0, 1);
  (void)p.start(time::Nanos(0));
  eeg::EegChunk eeg;
  p.generate(4000, eeg);  // one stimulus
  auto dec = decode::OnlineDecoder::fromModel(bench::paperModel(rig::paperMontage()), rig::paperMontage(), 1000.0).value();
  Clock::time_point sent{};
  b.arm->addCommandListener([&](const robot::ArmCommand& c) {
    if (c.kind == ArmCommandKind::kMove) sent = Clock::now();
  });
  int trial = 0;
  double worst_ms = 0, sum_ms = 0;
  dec.process(eeg.data.data(), 4000);  // the stream before the first cue
  for (auto _ : state) {
    // the model's window (0.5-3.5 s after the cue) but its last 62.5 ms, then the monitor's read
    // between tasks (when fresh); the rest of the stimulus after the step
    const std::int64_t start = dec.samplesSeen();
    dec.beginEpoch(start, start + 4000);
    dec.process(eeg.data.data(), 3500 - 62);
    if (fresh) (void)b.arm->refreshPositions();
    const auto t0 = Clock::now();
    dec.process(&eeg.data[(3500 - 62) * 19], 62);
    if (!dec.decisionReady()) {
      state.SkipWithError("no decision at the window's end");
      break;
    }
    const auto d = dec.takeDecision();
    benchmark::DoNotOptimize(d.decision);
    // whatever was decided, a step (up and down the y axis in turn) so that it is sent
    const MiClass step = ++trial % 2 ? MiClass::kRightHand : MiClass::kLeftHand;
    done = false;
    sent = {};
    pc.act(trial, step, [&](protocol::ActionReport r) {
      done = true;
      if (!r.ok) state.SkipWithError(r.error.c_str());
    });
    if (sent == Clock::time_point{}) {
      state.SkipWithError("the step was not sent");
      break;
    }
    const double ms = std::chrono::duration<double, std::milli>(sent - t0).count();
    state.SetIterationTime(ms / 1000.0);
    worst_ms = std::max(worst_ms, ms);
    sum_ms += ms;
    b.runUntil(done);  // the step completes (not timed)
    dec.process(&eeg.data[3500 * 19], 500);
  }
  state.counters["mean_ms"] = sum_ms / static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
  state.counters["worst_ms"] = worst_ms;
  state.SetLabel(std::string(line == Line::kSimulated ? "simulated bus" : "pty") + (fresh ? ", fresh state" : ", reads first"));
}

}  // namespace

BENCHMARK(BM_DecisionToWire)
    ->ArgsProduct({{0, 1}, {1, 0}})
    ->ArgNames({"pty", "fresh"})
    ->UseManualTime()
    ->Iterations(60)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
