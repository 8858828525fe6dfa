// The EEG scope's frame rate (issue 10, must show 3): 19 channels at 1000 Hz, each frame
// appends the 1000/30 samples that arrive between 30 fps frames and redraws the whole scope
// (1200 x 800 px) into an image, as the window does. items_per_second is frames per second;
// "lost" counts samples fed but not held by the scope (must be 0).
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QImage>
#include <QPainter>
#include <cmath>

#include "sabci/ui/eeg_scope.hpp"

namespace {

void scopeFrames(benchmark::State& state) {
  const double time_base_s = static_cast<double>(state.range(0));
  const bool filtered = state.range(1) != 0;
  const std::vector<std::string> labels{"Fp1", "Fp2", "F3", "F4", "C3", "C4", "P3", "P4", "O1", "O2",
                                        "F7",  "F8",  "T3", "T4", "T5", "T6", "Cz", "Fz", "Pz"};
  sabci::ui::EegScope scope;
  scope.resize(1200, 800);
  scope.setStream(labels, 1000);
  scope.setTimeBaseS(time_base_s);
  scope.setFiltered(filtered);
  QImage frame(scope.size(), QImage::Format_RGB32);
  std::int64_t fed = 0;
  std::int64_t next = 0;
  double carry = 0;
  for (auto _ : state) {
    // the samples of one 30 fps frame period (33 or 34)
    carry += 1000.0 / 30.0;
    const int n = static_cast<int>(carry);
    carry -= n;
    sabci::eeg::EegChunk c;
    c.first_index = next;
    c.channels = labels.size();
    c.data.resize(static_cast<std::size_t>(n) * labels.size());
    for (int i = 0; i < n; ++i)
      for (std::size_t ch = 0; ch < labels.size(); ++ch)
        c.data[static_cast<std::size_t>(i) * labels.size() + ch] =
            static_cast<float>(20 * std::sin(0.06 * static_cast<double>(next + i) + static_cast<double>(ch)));
    scope.append(c);
    if ((next / 1000) != ((next + n) / 1000)) scope.addMarker(next, "LHIM");
    next += n;
    fed += n;
    QPainter p(&frame);
    scope.render(&p);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["lost"] = static_cast<double>(fed - scope.samplesReceived());
  state.counters["samples_per_frame"] = 1000.0 / 30.0;
}
BENCHMARK(scopeFrames)
    ->ArgsProduct({{10, 30}, {1, 0}})
    ->ArgNames({"timebase_s", "filtered"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
