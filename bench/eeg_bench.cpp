// The simulated participant: 19 channels at 1000 Hz (goal: at least 100x faster than real time).
#include <benchmark/benchmark.h>

#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;

static void BM_SimulatedParticipantOneSecond(benchmark::State& state) {
  eeg::SimulatedParticipant p(eeg::loadProfileByName("default"), rig::paperMontage(), 1000.0, 1);
  (void)p.start(time::Nanos(0));
  double t = 0;
  for (auto _ : state) {
    eeg::EegChunk c;
    p.imagine(eeg::Intent::kRightHand, t + 0.2);  // imagery and a P300 in every second
    p.stimulus(t + 0.2);
    p.generate(1000, c);
    t += 1.0;
    benchmark::DoNotOptimize(c.data.data());
  }
  // real-time factor: seconds of EEG generated per second of CPU
  state.counters["x_real_time"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatedParticipantOneSecond)->Unit(benchmark::kMillisecond);
