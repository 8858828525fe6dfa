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

void streamAndCompare(const Case& c, const std::string& pipeline, std::size_t chunk, const PipelineOptions& o = {},
                      const AcquisitionChain& acquisition = {}) {
  SCOPED_TRACE(std::string(c.file) + " " + pipeline + " chunk " + std::to_string(chunk));
  auto rec = eeg::loadRecording(std::string(SABCI_SHARED_EEG) + "/" + c.file);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  auto e = makeEpochs({*rec}, c.map, 0.5, 3.5, kMarginBefore_s, {}, kMarginAfter_s, acquisition);  // 2 s before, 0.5 s after
  ASSERT_TRUE(e.ok()) << e.error().message;
  PairwiseClassifier offline(pipeline, o);
  std::vector<std::size_t> all(e->size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  offline.fit(*e, all);
  // through the model file's text, as a session reads it
  auto model = modelFromJson(nlohmann::json::parse(offline.toJson(*e).dump()));
  ASSERT_TRUE(model.ok()) << model.error().message;
  auto dec = OnlineDecoder::fromModel(*model, rec->info.labels, rec->info.sampling_rate_hz);
  ASSERT_TRUE(dec.ok()) << dec.error().message;
  const auto cues = cueSamples(*rec, *e, c.map);
  ASSERT_EQ(cues.size(), e->size());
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
    const std::size_t t = next - 1;
    const OnlineDecision d = dec->takeDecision();
    ASSERT_TRUE(d.complete);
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
  EXPECT_LE(worst, 1e-9);
  std::printf("%s %s chunk %zu: %zu trials, largest relative feature difference %g\n", c.file, pipeline.c_str(), chunk,
              decided, worst);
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
