// Issue 18, item 1: the decoder a participant meets online is the one validated offline. Real
// recordings are streamed through the online decoder in odd chunk sizes, an epoch opened at each
// cue as the session engine opens it; for every trial the features of every pair and sub-epoch
// equal those the offline pipeline computes for that trial's epoch (makeEpochs) to 1e-9
// relative, and every vote and decision is the same. Every pipeline, through its model file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "sabci/decode/classifier.hpp"
#include "sabci/decode/model.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/eeg/simulated_participant.hpp"
#include "sabci/rig/rig.hpp"

using namespace sabci;
using namespace sabci::decode;

namespace {

struct Case {
  const char* file;
  EventMap map;
};

// The cue samples of the trials makeEpochs keeps, in its order.
std::vector<std::int64_t> cueSamples(const eeg::Recording& r, const EpochSet& e, const EventMap& map) {
  std::vector<std::int64_t> out;
  const auto before = e.samplesBeforeCue(), length = e.epochSamples();
  for (const auto& ev : r.events) {
    const auto it = map.find(ev.label);
    if (it == map.end() || std::find(e.classes.begin(), e.classes.end(), it->second) == e.classes.end()) continue;
    if (ev.sample - before < 0 || ev.sample - before + length > r.samples) continue;
    out.push_back(ev.sample);
  }
  return out;
}

double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

// The artefact gate on (gate): the epochs are the EEG channels less the EOG regression, and the
// potato's rejected trials are left out of the fit; online those epochs come out rejected (NONE,
// no pair voting) and every other one as offline.
void streamAndCompare(const eeg::Recording& recording, const EventMap& map, const std::string& label,
                      const std::string& pipeline, std::size_t chunk, const PipelineOptions& o = {},
                      const AcquisitionChain& acquisition = {}, bool gate = false) {
  SCOPED_TRACE(label + " " + pipeline + " chunk " + std::to_string(chunk));
  const eeg::Recording* rec = &recording;
  const Case c{label.c_str(), map};
  auto e = makeEpochs({*rec}, c.map, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, acquisition, gate);  // 2 s before, 0.5 s after
  ASSERT_TRUE(e.ok()) << e.error().message;
  const auto cues = cueSamples(*rec, *e, c.map);
  ASSERT_EQ(cues.size(), e->size());
  const std::vector<std::size_t> rejected = rejectArtefacts(*e);  // nothing with the gate off
  std::vector<long> kept_index(cues.size(), -1);  // cue k -> its trial among the kept
  for (std::size_t k = 0, r = 0, t = 0; k < cues.size(); ++k) {
    if (r < rejected.size() && rejected[r] == k) {
      ++r;
      continue;
    }
    kept_index[k] = static_cast<long>(t++);
  }
  PairwiseClassifier offline(pipeline, o);
  std::vector<std::size_t> all(e->size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  offline.fit(*e, all);
  // through the model file's text, as a session reads it
  auto model = modelFromJson(nlohmann::json::parse(offline.toJson(*e).dump()));
  ASSERT_TRUE(model.ok()) << model.error().message;
  auto dec = OnlineDecoder::fromModel(*model, rec->info.labels, rec->info.sampling_rate_hz);
  ASSERT_TRUE(dec.ok()) << dec.error().message;
  std::size_t rejected_online = 0;
  const std::size_t nc = rec->info.channelCount();
  std::size_t next = 0, decided = 0;
  double worst = 0;
  for (std::int64_t at = 0; at < rec->samples;) {
    auto n = std::min<std::int64_t>(static_cast<std::int64_t>(chunk), rec->samples - at);
    if (next < cues.size() && cues[next] >= at && cues[next] < at + n) {  // the engine opens the epoch at the onset
      if (cues[next] > at) n = cues[next] - at;
      else dec->beginEpoch(cues[next++], 0);
    }
    dec->process(&rec->data[static_cast<std::size_t>(at) * nc], static_cast<std::size_t>(n));
    at += n;
    if (!dec->decisionReady()) continue;
    const OnlineDecision d = dec->takeDecision();
    ASSERT_TRUE(d.complete);
    if (kept_index[next - 1] < 0) {  // the potato rejected it when it was fitted, and rejects it live
      EXPECT_FALSE(d.rejected.empty()) << "cue " << next - 1;
      EXPECT_TRUE(d.decision.none());
      ++rejected_online;
      continue;
    }
    EXPECT_TRUE(d.rejected.empty()) << d.rejected;
    const auto t = static_cast<std::size_t>(kept_index[next - 1]);
    const auto verdicts = offline.verdicts(*e, t);
    ASSERT_EQ(d.pairs.size(), verdicts.size());
    for (std::size_t p = 0; p < verdicts.size(); ++p) {
      const auto off = offline.pipeline(p).featureVectors(*e, t);
      const auto on = model->classifier->pipeline(p).featureVectors(dec->lastEpoch(), 0);
      ASSERT_EQ(on.size(), off.size());
      for (std::size_t w = 0; w < off.size(); ++w) worst = std::max(worst, relativeDifference(on[w], off[w]));
      EXPECT_EQ(d.pairs[p].votes_b, verdicts[p].score.votes_b) << "trial " << t << " pair " << p;
      EXPECT_EQ(d.pairs[p].sub_epochs, verdicts[p].score.sub_epochs);
      EXPECT_EQ(name(d.pairs[p].winner), e->classes[static_cast<std::size_t>(verdicts[p].winner())]);
    }
    const int o = offline.predict(*e, t);
    EXPECT_EQ(std::string(name(d.decision)), o == kNone ? "NONE" : e->classes[static_cast<std::size_t>(o)])
        << "trial " << t;
    ++decided;
  }
  EXPECT_EQ(decided, e->size());
  EXPECT_EQ(rejected_online, rejected.size());
  EXPECT_LE(worst, 1e-9);
  std::printf("%s %s chunk %zu: %zu trials, largest relative feature difference %g\n", c.file, pipeline.c_str(), chunk,
              decided, worst);
}

void streamAndCompare(const Case& c, const std::string& pipeline, std::size_t chunk, const PipelineOptions& o = {},
                      const AcquisitionChain& acquisition = {}) {
  auto rec = eeg::loadRecording(std::string(SABCI_SHARED_EEG) + "/" + c.file);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  streamAndCompare(*rec, c.map, c.file, pipeline, chunk, o, acquisition);
}

const Case kGraz{"graz/erds_sample.gdf", {{"769", "LHIM"}, {"770", "RHIM"}}};
const Case kMmidb{"eegmmidb/S001R04.edf", {{"T1", "LHIM"}, {"T2", "RHIM"}, {"T0", "REST"}}};

}  // namespace

TEST(OnlineIsOffline, PaperPipelineInOddChunks) {
  for (const std::size_t chunk : {1u, 7u, 97u, 1013u}) streamAndCompare(kGraz, "paper", chunk);
  streamAndCompare(kMmidb, "paper", 33);  // three classes: three pairs and the 2-of-3 vote
}

TEST(OnlineIsOffline, EveryPipelineRunsLive) {
  for (const auto& p : pipelineNames()) {
    streamAndCompare(kGraz, p, 61);
    streamAndCompare(kMmidb, p, 160);
  }
  // the augmented covariance with delays: they reach into the margin, online as offline
  PipelineOptions o;
  o.acm_order = 4;
  o.acm_lag = 3;
  streamAndCompare(kGraz, "acm", 29, o);
  // filtered causally (the model then reads nothing after the window; its epoch is shorter)
  PipelineOptions causal;
  causal.zero_phase = false;
  for (const char* p : {"ts-lr", "csp"}) streamAndCompare(kGraz, p, 97, causal);
}

// The paper's acquisition chain (l.254) runs on the continuous signal: offline over the whole
// recording before the epochs are cut, online over the stream as it arrives, from the same first
// sample: the features are the same (and not those without the chain), in every chunking.
TEST(OnlineIsOffline, TheAcquisitionChainRunsOnTheStreamAsOnTheRecording) {
  AcquisitionChain chain;
  chain.on = true;
  for (const std::size_t chunk : {1u, 97u}) streamAndCompare(kGraz, "paper", chunk, {}, chain);
  streamAndCompare(kMmidb, "paper", 33, {}, chain);  // 160 Hz: the band's top capped below Nyquist
  streamAndCompare(kGraz, "csp", 61, {}, chain);
  // it changes what the pipeline sees, and the model says so
  auto rec = eeg::loadRecording(std::string(SABCI_SHARED_EEG) + "/" + kGraz.file);
  ASSERT_TRUE(rec.ok());
  auto raw = makeEpochs({*rec}, kGraz.map, 0.5, 3.5);
  auto acquired = makeEpochs({*rec}, kGraz.map, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, chain);
  ASSERT_TRUE(raw.ok() && acquired.ok());
  EXPECT_GT((raw->data[0] - acquired->data[0]).cwiseAbs().maxCoeff(), 1.0);  // µV: the DC and the slow drift go
  PairwiseClassifier clf("paper");
  std::vector<std::size_t> all(acquired->size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  clf.fit(*acquired, all);
  const auto j = clf.toJson(*acquired);
  ASSERT_TRUE(j.contains("acquisition"));
  EXPECT_EQ(j["acquisition"]["band_hz"], nlohmann::json({1.0, 100.0}));
  EXPECT_EQ(j["acquisition"]["notch_hz"], 60.0);
  auto bad = j;
  bad["acquisition"]["order"] = 2;
  EXPECT_FALSE(modelFromJson(bad).ok());  // only the paper's chain
}

// A zero-phase model's epoch reaches past the window by its margin after, a causal model's not:
// the decision waits for exactly what the pipeline reads.
TEST(OnlineIsOffline, TheDecisionWaitsForTheMarginAfterOnlyWhenItIsRead) {
  auto rec = eeg::loadRecording(std::string(SABCI_SHARED_EEG) + "/" + kGraz.file);
  ASSERT_TRUE(rec.ok());
  auto e = makeEpochs({*rec}, kGraz.map, 0.5, 3.5);
  ASSERT_TRUE(e.ok());
  std::vector<std::size_t> all(e->size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  for (const bool zero_phase : {true, false}) {
    PipelineOptions o;
    o.zero_phase = zero_phase;
    PairwiseClassifier clf("ts-lr", o);
    clf.fit(*e, all);
    const nlohmann::json j = clf.toJson(*e);
    EXPECT_EQ(j.at("margin_after_s").get<double>(), zero_phase ? 0.5 : 0.0);
    EXPECT_EQ(j.at("pairs")[0].at("filter"), zero_phase ? "zero-phase" : "causal");
    nlohmann::json bad = j;
    bad["pairs"][0]["filter"] = "acausal";
    EXPECT_EQ(modelFromJson(bad).error().message, "model: pairs[0].filter: expected causal or zero-phase");
    bad["pairs"][0]["filter"] = "zero-phase";
    bad["window_s"] = {0.5, 0.55};
    bad["margin_s"] = 0.0;
    bad["margin_after_s"] = 0.0;
    EXPECT_EQ(modelFromJson(bad).error().message, "model: pairs[0].filter: the epoch is too short for zero-phase filtering");
    auto model = modelFromJson(j);
    ASSERT_TRUE(model.ok()) << model.error().message;
    auto dec = OnlineDecoder::fromModel(*model, rec->info.labels, rec->info.sampling_rate_hz);
    ASSERT_TRUE(dec.ok());
    const std::int64_t cue = 5000, end = cue + std::llround((zero_phase ? 4.0 : 3.5) * e->fs);
    const std::size_t nc = rec->info.channelCount();
    dec->process(&rec->data[0], static_cast<std::size_t>(cue));
    dec->beginEpoch(cue, 0);
    dec->process(&rec->data[static_cast<std::size_t>(cue) * nc], static_cast<std::size_t>(end - cue - 1));
    EXPECT_FALSE(dec->decisionReady()) << "one sample before the epoch's end";
    dec->process(&rec->data[static_cast<std::size_t>(end - 1) * nc], 1);
    EXPECT_TRUE(dec->decisionReady());
  }
}

// The artefact gate online (issue 31): a simulated participant whose eyes follow the cue, recorded
// with HEOG and VEOG, one trial hit by a 400 µV electrode pop on C3. The stream goes through the
// model's EOG regression sample by sample and its potato epoch by epoch: the features are the
// offline ones, and the trial the potato rejected offline is rejected live (NONE, no pair voting).
TEST(OnlineIsOffline, TheArtefactGateRunsOnTheStreamAsOnTheRecording) {
  std::vector<std::string> labels = rig::paperMontage();
  labels.insert(labels.end(), {"HEOG", "VEOG"});
  const double fs = 250;
  eeg::SimulatedParticipant p(eeg::loadProfileByName("eyes-only"), labels, fs, 5);
  (void)p.start(time::Nanos(0));
  eeg::Recording r;
  r.info = p.info();
  const char* names[] = {"LHIM", "RHIM", "REST"};  // MiClass order, as imagine() reads k % 3
  const int trials = 36;
  for (int k = 0; k < trials; ++k) {
    const double onset = 3.0 + 7.0 * k;
    p.imagine(static_cast<eeg::Intent>(k % 3), onset, 4.0);
    r.events.push_back({onset, 4.0, names[k % 3], static_cast<std::int64_t>(onset * fs)});
  }
  eeg::EegChunk c;
  p.generate(static_cast<std::size_t>((3.0 + 7.0 * trials + 2) * fs), c);
  r.data = c.data;
  r.samples = static_cast<std::int64_t>(c.samples());
  const std::size_t nc = labels.size(), c3 = 4;
  for (std::int64_t s = static_cast<std::int64_t>((3.0 + 7.0 * 10 + 1.0) * fs); s < (3.0 + 7.0 * 10 + 1.6) * fs; ++s)
    r.data[static_cast<std::size_t>(s) * nc + c3] += 400.0f;  // trial 10: the pop
  const EventMap map{{"LHIM", "LHIM"}, {"RHIM", "RHIM"}, {"REST", "REST"}};
  for (const char* pipeline : {"paper", "csp", "ts-lr"}) streamAndCompare(r, map, "eyes-only", pipeline, 37, {}, {}, true);
  streamAndCompare(r, map, "eyes-only", "csp", 50, {}, AcquisitionChain{true, 60}, true);  // after the chain
  // what the gate did offline: EEG channels only, both EOG channels regressed out, the pop rejected
  auto e = makeEpochs({r}, map, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, {}, true);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->channels.size(), 19u);
  ASSERT_TRUE(e->gate.eog.has_value());
  EXPECT_EQ(e->gate.eog->eog, (std::vector<std::string>{"HEOG", "VEOG"}));
  const auto rejected = rejectArtefacts(*e);
  EXPECT_NE(std::find(rejected.begin(), rejected.end(), 10u), rejected.end()) << "the pop's trial";
  EXPECT_LE(rejected.size(), 3u);
}
