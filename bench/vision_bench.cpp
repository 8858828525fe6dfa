// locate() on a 640 x 480 frame, one core (goal: at least 300 frames per second; the camera gives 30).
#include <benchmark/benchmark.h>

#include "sabci/vision/locator.hpp"
#include "sabci/vision/scene_renderer.hpp"

using namespace sabci::vision;

static void BM_Locate640x480(benchmark::State& state) {
  const CameraModel cam = *CameraModel::preset("paper");
  TableItems items;
  items.disk = {150, 260};
  const cv::Mat frame = renderScene(cam, items);
  VisionSettings s;
  s.calibration = cam.intrinsics;
  const Locator locator(s);
  int found = 0;
  for (auto _ : state) {
    const LocateResult r = locator.locate(frame);
    found += r.ok && r.disk.found;
    benchmark::DoNotOptimize(r.disk.table_mm);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Locate640x480)->Unit(benchmark::kMillisecond);
