// The online paper decoder on 19 channels at 1000 Hz: acquisition chain (notch, band-pass),
// Laplacian, band power of every sub-epoch, three pairwise LDAs with 4 features each
// (goal: at least 500x faster than real time; the decision within 5 ms of the epoch's end).
#include <benchmark/benchmark.h>

#include <chrono>

#include "paper_model.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;

using bench::paperModel;

static void BM_OnlinePaperDecoderOneSecond(benchmark::State& state) {
  eeg::SimulatedParticipant p(eeg::loadProfileByName("default"), rig::paperMontage(), 1000.0, 1);
  (void)p.start(time::Nanos(0));
  eeg::EegChunk c;
  p.generate(10000, c);  // 10 s of EEG, replayed
  auto dec = decode::OnlineDecoder::fromModel(paperModel(), rig::paperMontage(), 1000.0).value();
  std::size_t at = 0;
  double worst_ms = 0;
  for (auto _ : state) {
    const std::int64_t start = dec.samplesSeen();
    dec.beginEpoch(start, start + 1000);  // a decision every second of data (the paper's is every 4 s)
    for (int k = 0; k < 16; ++k) {  // chunks of 62.5 ms
      const auto t0 = std::chrono::steady_clock::now();
      dec.process(&c.data[(at % 10000) * 19], 62);
      at += 62;
      if (k == 15) {
        dec.process(&c.data[(at % 10000) * 19], 8);
        at += 8;
        const auto d = dec.takeDecision();
        benchmark::DoNotOptimize(d.decision);
        worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
    }
  }
  state.counters["x_real_time"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["last_chunk_to_decision_ms"] = worst_ms;
}
BENCHMARK(BM_OnlinePaperDecoderOneSecond)->Unit(benchmark::kMillisecond);
