// VirtualClock: 10^6 scheduled events run in time order (issue: "well under a second").
#include <benchmark/benchmark.h>

#include <random>

#include "sabci/time/clock.hpp"

using namespace sabci::time;

static void BM_VirtualClockMillionRandomEvents(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    VirtualClock clock;
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::int64_t> t(0, 3'600'000'000'000);  // an hour of session
    std::uint64_t order_hash = 1469598103934665603ull;
    for (int i = 0; i < n; ++i)
      clock.schedule(Nanos(t(rng)), [&order_hash, i] { order_hash = (order_hash ^ i) * 1099511628211ull; });
    clock.runAll();
    benchmark::DoNotOptimize(order_hash);
    state.counters["order_hash"] = static_cast<double>(order_hash % 1000000);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_VirtualClockMillionRandomEvents)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

static void BM_VirtualClockChainedEvents(benchmark::State& state) {
  // Each event schedules the next, as a protocol timeline does (1 kHz sample ticks).
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    VirtualClock clock;
    int left = n;
    std::function<void()> tick = [&] {
      if (--left > 0) clock.scheduleIn(std::chrono::milliseconds(1), tick);
    };
    clock.schedule(Nanos(0), tick);
    clock.runAll();
    benchmark::DoNotOptimize(left);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_VirtualClockChainedEvents)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
