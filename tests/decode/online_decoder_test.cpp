// The online decoder runs a saved paper model on a stream and agrees with the offline classifier.
#include <gtest/gtest.h>

#include "sabci/decode/classifier.hpp"
#include "sabci/decode/online_decoder.hpp"

using namespace sabci;
using namespace sabci::decode;

TEST(OnlineDecoder, RunsASavedPaperModelOnTheStream) {
  auto rec = eeg::loadRecording(std::string(SABCI_SHARED_EEG) + "/graz/erds_sample.gdf");
  ASSERT_TRUE(rec.ok());
  const EventMap map{{"769", "LHIM"}, {"770", "RHIM"}};
  auto e = makeEpochs({*rec}, map, 0.5, 3.5, 2.0);
  ASSERT_TRUE(e.ok());
  PairwiseClassifier clf("paper");
  std::vector<std::size_t> all(e->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  clf.fit(*e, all);
  const nlohmann::json model = clf.toJson(*e);
  auto dec = OnlineDecoder::fromModel(model, rec->info.labels, rec->info.sampling_rate_hz, 0.0);
  ASSERT_TRUE(dec.ok()) << dec.error().message;
  // stream the whole recording in 1/16 s chunks, opening an epoch at each cue
  std::vector<std::pair<std::int64_t, std::string>> cues;
  for (const auto& ev : rec->events)
    if (map.count(ev.label)) cues.emplace_back(ev.sample, map.at(ev.label));
  const std::size_t nc = rec->info.channelCount();
  const auto fs = rec->info.sampling_rate_hz;
  std::size_t next_cue = 0, agree = 0, correct = 0, decided = 0;
  for (std::int64_t s = 0; s < rec->samples; s += 16) {
    if (next_cue < cues.size() && s >= cues[next_cue].first + static_cast<std::int64_t>(0.5 * fs) - 16 &&
        s <= cues[next_cue].first + static_cast<std::int64_t>(0.5 * fs)) {
      const std::int64_t start = cues[next_cue].first + static_cast<std::int64_t>(0.5 * fs);
      dec->beginEpoch(start, start + static_cast<std::int64_t>(3.0 * fs));
    }
    const std::size_t n = static_cast<std::size_t>(std::min<std::int64_t>(16, rec->samples - s));
    dec->process(&rec->data[static_cast<std::size_t>(s) * nc], n);
    if (dec->decisionReady()) {
      const OnlineDecision d = dec->takeDecision();
      ++decided;
      correct += name(d.decision) == cues[next_cue].second;
      agree += name(d.decision) == e->classes[static_cast<std::size_t>(clf.predict(*e, next_cue))];
      ASSERT_EQ(d.pairs.size(), 1u);
      EXPECT_EQ(d.pairs[0].sub_epochs, 17);  // 2 s windows every 62.5 ms inside a 3 s epoch
      ++next_cue;
    }
  }
  EXPECT_EQ(decided, cues.size());
  EXPECT_GE(agree, cues.size() - 3);     // causal streaming vs per-trial filtering: the same decisions but for edge cases
  EXPECT_GE(correct, cues.size() * 9 / 10);  // on its own training data
}

TEST(OnlineDecoder, RefusesModelsItCannotRun) {
  EXPECT_FALSE(OnlineDecoder::fromModel({{"pipeline", "csp"}}, {"C3"}, 250).ok());
  const nlohmann::json bad = {{"pipeline", "paper"}, {"classes", {"LHIM", "RHIM"}},
                              {"pairs", {{{"classes", {"LHIM", "RHIM"}},
                                          {"sub_epochs", {{"length_s", 2.0}, {"step_s", 0.0625}}},
                                          {"features", {{{"channel", "C3"}, {"band_hz", {8, 12}}}}},
                                          {"lda", {{"w", {1.0}}, {"b", 0.0}}}}}}};
  EXPECT_TRUE(OnlineDecoder::fromModel(bad, {"C3", "C4", "Cz"}, 250).ok());
  const auto missing = OnlineDecoder::fromModel(bad, {"O1", "O2"}, 250);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no channel C3"), std::string::npos);
}

// Issue 16: model files are outside input. band_hz with one number read out of bounds, a pair's
// class not in `classes` wrote out of bounds in takeDecision(), length_s 0 divided by zero, -1
// was undefined behaviour, 1e7 allocated 80 GB, and the filter design's exceptions escaped.
TEST(OnlineDecoder, EveryModelFieldIsCheckedAndNamed) {
  const nlohmann::json good = {{"pipeline", "paper"}, {"classes", {"LHIM", "RHIM"}},
                               {"pairs", {{{"classes", {"LHIM", "RHIM"}},
                                           {"sub_epochs", {{"length_s", 2.0}, {"step_s", 0.0625}}},
                                           {"features", {{{"channel", "C3"}, {"band_hz", {8, 12}}}}},
                                           {"lda", {{"w", {1.0}}, {"b", 0.0}}}}}}};
  const std::vector<std::string> chans = {"C3", "C4", "Cz"};
  ASSERT_TRUE(OnlineDecoder::fromModel(good, chans, 250).ok());
  auto error = [&](const std::string& pointer, const nlohmann::json& value) {
    nlohmann::json m = good;
    m[nlohmann::json::json_pointer(pointer)] = value;
    auto d = OnlineDecoder::fromModel(m, chans, 250);
    return d ? std::string("accepted") : d.error().message;
  };
  EXPECT_EQ(error("/pairs/0/features/0/band_hz", {8}),
            "model: pairs[0].features[0].band_hz: expected a list of 2..2 entries");
  EXPECT_EQ(error("/pairs/0/classes", {"LHIM", "REST"}), "model: pairs[0].classes: 'REST' is not one of the model's classes");
  // the online decoder drives a controller: only the participant's classes
  EXPECT_EQ(error("/pairs/0/classes", {"LHIM", "FOOT"}), "model: pairs[0].classes: 'FOOT' is not LHIM, RHIM or REST");
  EXPECT_EQ(error("/classes", {"LHIM", "FOOT"}), "model: classes: 'FOOT' is not LHIM, RHIM or REST");
  EXPECT_NE(error("/pairs/0/sub_epochs/length_s", 0).find("pairs[0].sub_epochs.length_s: must be a finite number"),
            std::string::npos);
  EXPECT_NE(error("/pairs/0/sub_epochs/length_s", -1).find("length_s"), std::string::npos);
  EXPECT_NE(error("/pairs/0/sub_epochs/length_s", 1e7).find("length_s"), std::string::npos);
  EXPECT_NE(error("/pairs/0/features/0/band_hz", {12, 8}).find("band_hz: expected [low, high] Hz"), std::string::npos);
  EXPECT_NE(error("/pairs/0/features/0/band_hz", {0, 8}).find("band_hz"), std::string::npos);
  EXPECT_NE(error("/pairs/0/features/0/band_hz", {8, 500}).find("band_hz"), std::string::npos);
  EXPECT_EQ(error("/pairs/0/lda/w", {1.0, 2.0}), "model: pairs[0].lda.w: expected a list of 1..1 entries");
  EXPECT_NE(error("/pairs/0/lda/b", "zero").find("pairs[0].lda.b: expected a number"), std::string::npos);
  EXPECT_EQ(error("/classes", {"LHIM", "LHIM"}), "model: classes: 'LHIM' twice");
  EXPECT_EQ(error("/pairs", nlohmann::json::array()), "model: pairs: expected a list of 1..3 entries");
  EXPECT_EQ(error("/pairs/0/features/0/channel", 7), "model: pairs[0].features[0].channel: expected a string");
}
