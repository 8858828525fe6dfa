// The cost of fsync in the streaming BDF+ writer (issue 16): one second of 19 channels at
// 1000 Hz written as a record, with fsync after every record, every 5 (the recorder's setting),
// or only at close (the page cache alone), side by side in one run on the same disk.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "sabci/session/bdf_writer.hpp"

using namespace sabci::session;

static void BM_BdfRecord(benchmark::State& state) {
  const auto file = std::filesystem::temp_directory_path() / ("sabci_bench_" + std::to_string(::getpid()) + ".bdf");
  std::vector<BdfChannel> channels(19);
  for (std::size_t c = 0; c < channels.size(); ++c) channels[c].label = "EEG ch" + std::to_string(c);
  BdfHeaderInfo info;
  info.start.tm_year = 126;
  info.start.tm_mday = 16;
  info.sync_every_records = static_cast<int>(state.range(0));
  auto w = BdfWriter::create(file, channels, 1000, info);
  std::vector<float> second(19 * 1000);
  for (std::size_t i = 0; i < second.size(); ++i) second[i] = static_cast<float>(i % 977) - 488.0f;
  for (auto _ : state) {
    if (!(*w)->write(second.data(), 1000)) state.SkipWithError("write failed");
  }
  (void)(*w)->close();
  std::filesystem::remove(file);
  state.SetLabel(state.range(0) == 0 ? "fsync at close only" : "fsync every " + std::to_string(state.range(0)) + " s");
  state.counters["records/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BdfRecord)->Arg(0)->Arg(5)->Arg(1)->Unit(benchmark::kMicrosecond);
