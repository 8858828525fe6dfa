// The online paper decoder on 19 channels at 1000 Hz: the epoch cut from the stream, Laplacian,
// band power of every sub-epoch, three pairwise LDAs with 4 features each (goal: at least 500x
// faster than real time; the decision within 5 ms of the epoch's end).
#include <benchmark/benchmark.h>

#include <chrono>

#include "paper_model.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;

using bench::paperModel;

// One 4 s stimulus per iteration, in 62.5 ms chunks; the epoch (window 0.5-3.5 s after the cue
// with its 2 s margin) is cut and classified in the chunk that completes it.
static void BM_OnlinePaperDecoderOneTrial(benchmark::State& state) {
  eeg::SimulatedParticipant p(eeg::loadProfileByName("default"), rig::paperMontage(), 1000.0, 1);
  (void)p.start(time::Nanos(0));
  eeg::EegChunk c;
  p.generate(10000, c);  // 10 s of EEG, replayed
  auto dec = decode::OnlineDecoder::fromModel(paperModel(rig::paperMontage()), rig::paperMontage(), 1000.0).value();
  dec.process(c.data.data(), 4000);  // the stream before the first cue
  std::size_t at = 4000;
  double worst_ms = 0;
  std::int64_t decided = 0;
  for (auto _ : state) {
    const std::int64_t cue = dec.samplesSeen();
    dec.beginEpoch(cue, cue + 4000);
    for (int k = 0; k < 64; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      dec.process(&c.data[(at % 10000) * 19], 62);
      at += 62;
      if (k == 63) {
        dec.process(&c.data[(at % 10000) * 19], 32);
        at += 32;
      }
      if (dec.decisionReady()) {
        const auto d = dec.takeDecision();
        benchmark::DoNotOptimize(d.decision);
        decided += d.complete;
        worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
    }
  }
  if (decided != state.iterations()) state.SkipWithError("a trial was not decided");
  state.counters["x_real_time"] = benchmark::Counter(4.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["last_chunk_to_decision_ms"] = worst_ms;
}
BENCHMARK(BM_OnlinePaperDecoderOneTrial)->Unit(benchmark::kMillisecond);
