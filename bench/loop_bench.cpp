// The loop to the arm (issue 32, docs/timing.md): the epoch's last chunk of EEG (62.5 ms of 19
// channels at 1000 Hz) -> the decision -> the process-control step's first goal byte on the wire
// -> the arm's first movement, seen in a read-back position (the arm's own wait, polled back to
// back here; a run polls every 20 ms), in real time (SystemClock). On the in-process simulated bus
// and on a serial line (a pty with the simulated AX-18A servos behind it, the same bytes as a
// USB2Dynamixel), side by side; beside them the physical limit of a real AX-18A at 1 Mbit/s
// (counters phys_*): the SYNC_WRITE's bytes / baud (10 bits a byte, 8N1), and one present-position
// read (8 bytes out, 8 back) plus the servo's return delay time (register 5, default 250 = 500 us;
// 0 when set to 0). How soon the real motor moves after its goal arrives the e-manual does not
// state: the simulated servo moves from its next integration step at the moving speed, so its
// first movement is the time to cover kMotionTicks.
#include <benchmark/benchmark.h>

#include <chrono>
#include <optional>

#include "paper_model.hpp"
#include "sabci/control/process_controller.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "servo_line.hpp"

using namespace sabci;
using Clock = std::chrono::steady_clock;

namespace {

using bench::Line;

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

void BM_LoopToMotion(benchmark::State& state) {
  const auto line = static_cast<Line>(state.range(0));
  bench::ServoLine b(line, robot::ArmSettings{});
  control::ProcessController pc(*b.arm, b.clock, robot::Arm::homeMm(), std::nullopt);
  bool done = false;
  const auto runUntilDone = [&] {
    while (!done) b.clock.runUntil(b.clock.now() + std::chrono::milliseconds(5));
  };
  pc.prepare([&](protocol::ActionReport) { done = true; });
  runUntilDone();

  eeg::SimulatedParticipant p(eeg::loadProfileByName("default"), rig::paperMontage(), 1000.0, 1);
  (void)p.start(time::Nanos(0));
  eeg::EegChunk eeg;
  p.generate(4000, eeg);
  auto dec = decode::OnlineDecoder::fromModel(bench::paperModel(rig::paperMontage()), rig::paperMontage(), 1000.0).value();
  Clock::time_point sent{}, moved{};
  std::size_t sync_bytes = 0;
  b.arm->addCommandListener([&](const robot::ArmCommand& c) {
    if (c.kind == ArmCommandKind::kMove && sent == Clock::time_point{}) sent = Clock::now();
  });
  b.arm->addMotionListener([&](const robot::ArmMotion&) {
    if (moved == Clock::time_point{}) moved = Clock::now();
  });
  b.servos->onInstruction([&](const robot::protocol1::Packet& pkt) {
    if (pkt.code == robot::protocol1::kSyncWrite) sync_bytes = 6 + pkt.params.size();
  });
  double sum[3] = {0, 0, 0}, worst[3] = {0, 0, 0};
  int trial = 0;
  dec.process(eeg.data.data(), 4000);
  for (auto _ : state) {
    const std::int64_t start = dec.samplesSeen();
    dec.beginEpoch(start, start + 4000);
    dec.process(eeg.data.data(), 3500 - 62);
    (void)b.arm->refreshPositions();  // the device monitor's read between tasks
    const auto t0 = Clock::now();     // the epoch's last chunk arrives
    dec.process(&eeg.data[(3500 - 62) * 19], 62);
    if (!dec.decisionReady()) {
      state.SkipWithError("no decision at the window's end");
      break;
    }
    (void)dec.takeDecision();
    const auto t1 = Clock::now();
    const MiClass step = ++trial % 2 ? MiClass::kRightHand : MiClass::kLeftHand;
    done = false;
    sent = moved = {};
    pc.act(trial, step, [&](protocol::ActionReport r) {
      done = true;
      if (!r.ok) state.SkipWithError(r.error.c_str());
    });
    if (sent == Clock::time_point{}) {
      state.SkipWithError("the step was not sent");
      break;
    }
    robot::Arm::Wait w = b.arm->beginWait();
    while (moved == Clock::time_point{} && Clock::now() - sent < std::chrono::seconds(2))
      if (!b.arm->pollWait(w)) break;
    if (moved == Clock::time_point{}) {
      state.SkipWithError("no movement read back");
      break;
    }
    const double part[3] = {ms(t0, t1), ms(t1, sent), ms(sent, moved)};
    for (int k = 0; k < 3; ++k) sum[k] += part[k], worst[k] = std::max(worst[k], part[k]);
    state.SetIterationTime((part[0] + part[1] + part[2]) / 1000.0);
    runUntilDone();  // the step completes (not timed)
    dec.process(&eeg.data[3500 * 19], 500);
  }
  const double n = static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
  state.counters["epoch_to_decision_ms"] = sum[0] / n;
  state.counters["decision_to_wire_ms"] = sum[1] / n;
  state.counters["wire_to_motion_ms"] = sum[2] / n;
  state.counters["wire_to_motion_worst_ms"] = worst[2];
  // a real AX-18A at 1 Mbit/s
  state.counters["phys_sync_write_bytes"] = static_cast<double>(sync_bytes);
  state.counters["phys_wire_ms"] = static_cast<double>(sync_bytes) * 10 / 1000.0;
  state.counters["phys_read_ms"] = (8 + 8) * 10 / 1000.0 + 0.5;  // + the default return delay (500 us)
  state.counters["phys_read_rd0_ms"] = (8 + 8) * 10 / 1000.0;     // return delay time set to 0
  state.SetLabel(line == Line::kSimulated ? "simulated bus" : "pty + simulated AX-18A");
}

}  // namespace

BENCHMARK(BM_LoopToMotion)->Arg(0)->Arg(1)->ArgName("pty")->UseManualTime()->Iterations(40)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
