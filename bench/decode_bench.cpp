// The online decoder on 19 channels at 1000 Hz (issue 18, item 7): for the paper's shape (three
// pairwise LDAs of four Laplacian band powers, every sub-epoch) and for every pipeline trained on
// a simulated participant's three classes: the epoch cut from the stream and classified. Goal:
// at least 500x faster than real time, the decision within 5 ms of the epoch's last sample. The
// same with the artefact gate (issue 31): 21 channels with HEOG and VEOG, the EOG regression on
// every sample and the potato on every epoch; and with re-centering besides (transfer models, all
// but paper): the reference updated at each cue (the rest before it, the last trial), each epoch
// whitened, and each pair's bias adapted after each decision (adaptation.hpp). worst_chunk_ms: the slowest chunk of all, the cue's (the reference's update) included.
#include <benchmark/benchmark.h>

#include <chrono>

#include "paper_model.hpp"
#include "sabci/decode/adaptation.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;

using bench::paperModel;

// One 4 s stimulus per iteration, in 62.5 ms chunks; the epoch (window 0.5-3.5 s after the cue
// with its 2 s margin) is cut and classified in the chunk that completes it.
namespace {

// 30 trials (10 per class) of the simulated participant, one every 8 s, as a recording.
std::vector<std::string> eogMontage() {
  auto m = rig::paperMontage();
  m.insert(m.end(), {"HEOG", "VEOG"});
  return m;
}

eeg::Recording simulatedTraining(const std::vector<std::string>& labels) {
  eeg::SimulatedParticipant p(eeg::loadProfileByName("skilled"), labels, 1000.0, 7);
  (void)p.start(time::Nanos(0));
  eeg::Recording r;
  r.info.labels = labels;
  r.info.sampling_rate_hz = 1000.0;
  const MiClass cls[3] = {MiClass::kLeftHand, MiClass::kRest, MiClass::kRightHand};
  eeg::EegChunk c;
  for (int t = 0; t < 30; ++t) {
    const double onset = 8.0 * t + 3.0;
    p.imagine(cls[t % 3], onset);
    p.stimulus(onset);
    r.events.push_back({onset, 4.0, std::string(name(cls[t % 3])), static_cast<std::int64_t>(onset * 1000)});
  }
  p.generate(8000 * 30 + 2000, c);
  r.data = c.data;
  r.samples = static_cast<std::int64_t>(c.data.size() / labels.size());
  return r;
}

nlohmann::json trainedModel(const std::string& pipeline, bool gate = false, bool transfer = false) {
  static const eeg::Recording plain = simulatedTraining(rig::paperMontage()), with_eog = simulatedTraining(eogMontage());
  auto e = decode::makeEpochs({gate ? with_eog : plain}, {{"LHIM", "LHIM"}, {"REST", "REST"}, {"RHIM", "RHIM"}}, 0.5, 3.5,
                              2.0, {}, decode::kMarginAfter_s, {}, gate)
               .value();
  if (transfer) decode::recentreSession(e, decode::Recentring{});
  decode::rejectArtefacts(e);
  decode::PairwiseClassifier clf(pipeline);
  std::vector<std::size_t> all(e.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  clf.fit(e, all);
  nlohmann::json j = clf.toJson(e);
  if (transfer) j["adaptation"] = decode::adaptationJson(decode::fitAdaptation(clf, e));  // and co-adaptive
  return j;
}

}  // namespace

static void runTrials(benchmark::State& state, const nlohmann::json& model,
                      const std::vector<std::string>& labels = rig::paperMontage()) {
  eeg::SimulatedParticipant p(eeg::loadProfileByName("default"), labels, 1000.0, 1);
  (void)p.start(time::Nanos(0));
  eeg::EegChunk c;
  p.generate(10100, c);  // 10 s of EEG, replayed (and the chunk that starts at its end)
  const std::size_t nc = labels.size();
  auto dec = decode::OnlineDecoder::fromModel(model, labels, 1000.0).value();
  dec.process(c.data.data(), 4000);  // the stream before the first cue
  std::size_t at = 4000;
  double worst_ms = 0, worst_chunk_ms = 0;
  std::int64_t decided = 0;
  for (auto _ : state) {
    const std::int64_t cue = dec.samplesSeen();
    auto t0 = std::chrono::steady_clock::now();
    dec.beginEpoch(cue, cue + 4000, kMiClasses[static_cast<std::size_t>(decided % 3)]);
    for (int k = 0; k < 64; ++k) {
      if (k > 0) t0 = std::chrono::steady_clock::now();
      dec.process(&c.data[(at % 10000) * nc], 62);
      at += 62;
      if (k == 63) {
        dec.process(&c.data[(at % 10000) * nc], 32);
        at += 32;
      }
      if (dec.decisionReady()) {
        const auto d = dec.takeDecision();
        benchmark::DoNotOptimize(d.decision);
        decided += d.complete;
        worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      worst_chunk_ms = std::max(worst_chunk_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  if (decided != state.iterations()) state.SkipWithError("a trial was not decided");
  state.counters["x_real_time"] = benchmark::Counter(4.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["last_chunk_to_decision_ms"] = worst_ms;
  state.counters["worst_chunk_ms"] = worst_chunk_ms;
}

static void BM_OnlinePaperShapedModel(benchmark::State& state) { runTrials(state, paperModel(rig::paperMontage())); }
BENCHMARK(BM_OnlinePaperShapedModel)->Unit(benchmark::kMillisecond);

static void BM_OnlineTrainedModel(benchmark::State& state) {
  const std::string name = decode::pipelineNames().at(static_cast<std::size_t>(state.range(0)));
  state.SetLabel(name);
  runTrials(state, trainedModel(name));
}
BENCHMARK(BM_OnlineTrainedModel)->DenseRange(0, 7)->Unit(benchmark::kMillisecond);

static void BM_OnlineGatedModel(benchmark::State& state) {
  const std::string name = decode::pipelineNames().at(static_cast<std::size_t>(state.range(0)));
  state.SetLabel(name + " + artefact gate");
  runTrials(state, trainedModel(name, true), eogMontage());
}
BENCHMARK(BM_OnlineGatedModel)->DenseRange(0, 7)->Unit(benchmark::kMillisecond);

static void BM_OnlineTransferModel(benchmark::State& state) {
  const std::string name = decode::pipelineNames().at(static_cast<std::size_t>(state.range(0)));
  state.SetLabel(name + " + gate + re-centering + adaptation");
  runTrials(state, trainedModel(name, true, true), eogMontage());
}
BENCHMARK(BM_OnlineTransferModel)->DenseRange(1, 7)->Unit(benchmark::kMillisecond);
