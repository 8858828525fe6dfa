// Model files are outside input: the online decoder and the model reader check every field.
// (That it computes what the offline pipeline computes: online_offline_test.cpp.)
#include <gtest/gtest.h>

#include "sabci/decode/classifier.hpp"
#include "sabci/decode/online_decoder.hpp"

using namespace sabci;
using namespace sabci::decode;

namespace {
// A two-class paper model on C3, C4, Cz at 250 Hz.
nlohmann::json smallModel() {
  return {{"model_version", 2}, {"pipeline", "paper"}, {"classes", {"LHIM", "RHIM"}},
          {"channels", {"C3", "C4", "Cz"}}, {"sampling_rate_hz", 250.0}, {"window_s", {0.5, 3.5}}, {"margin_s", 2.0},
          {"pairs", {{{"classes", {"LHIM", "RHIM"}},
                      {"sub_epochs", {{"length_s", 2.0}, {"step_s", 0.0625}}},
                      {"features", {{{"channel", "C3"}, {"band_hz", {8, 12}}}}},
                      {"lda", {{"w", {1.0}}, {"b", 0.0}}}}}}};
}
}  // namespace

TEST(OnlineDecoder, RefusesModelsItCannotRun) {
  EXPECT_FALSE(OnlineDecoder::fromModel(nlohmann::json{{"pipeline", "csp"}}, {"C3"}, 250).ok());
  const nlohmann::json bad = smallModel();
  EXPECT_TRUE(OnlineDecoder::fromModel(bad, {"C3", "C4", "Cz"}, 250).ok());
  // the Laplacian of C3 reads its neighbours among the model's channels: C4 is not one, Cz is
  EXPECT_TRUE(OnlineDecoder::fromModel(bad, {"C3", "Cz"}, 250).ok());
  const auto missing = OnlineDecoder::fromModel(bad, {"O1", "O2"}, 250);
  ASSERT_FALSE(missing.ok());
  // every channel it needs and the stream lacks is named, not only the first (C3 and its Laplacian's Cz)
  EXPECT_NE(missing.error().message.find("no channels C3, Cz the model needs"), std::string::npos)
      << missing.error().message;
  const auto one = OnlineDecoder::fromModel(bad, {"C3", "O1"}, 250);
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.error().message.find("no channel Cz the model needs"), std::string::npos) << one.error().message;
  const auto rate = OnlineDecoder::fromModel(bad, {"C3", "C4", "Cz"}, 500);
  ASSERT_FALSE(rate.ok());
  EXPECT_NE(rate.error().message.find("trained at 250"), std::string::npos);
  nlohmann::json foot = bad;
  foot["classes"] = {"LHIM", "FOOT"};
  foot["pairs"][0]["classes"] = {"LHIM", "FOOT"};
  ASSERT_TRUE(modelFromJson(foot).ok());  // offline, any classes
  const auto live = OnlineDecoder::fromModel(foot, {"C3", "C4", "Cz"}, 250);
  ASSERT_FALSE(live.ok());
  EXPECT_EQ(live.error().message, "model: classes: 'FOOT' is not LHIM, RHIM or REST");
}

TEST(OnlineDecoder, AnEpochBeforeTheStreamOrOutOfItsBufferIsNotDecided) {
  auto d = OnlineDecoder::fromModel(smallModel(), {"C3", "C4", "Cz"}, 250);
  ASSERT_TRUE(d.ok());
  std::vector<float> x(3 * 250, 1.0f);
  d->beginEpoch(100, 1100);  // the epoch starts 1.5 s before the cue: before the stream's first sample
  ASSERT_TRUE(d->decisionReady());
  EXPECT_FALSE(d->takeDecision().complete);
  for (int k = 0; k < 30; ++k) d->process(x.data(), 250);  // 30 s
  d->beginEpoch(1000, 2000);  // long gone: its first sample left the 15 s buffer
  ASSERT_TRUE(d->decisionReady());
  const auto gone = d->takeDecision();
  EXPECT_FALSE(gone.complete);
  EXPECT_TRUE(gone.decision.none());
  d->beginEpoch(30 * 250 - 500, 30 * 250 + 500);  // 2 s back: in the buffer; decided 3.5 s after the cue
  EXPECT_FALSE(d->decisionReady());
  d->process(x.data(), 250);
  EXPECT_FALSE(d->decisionReady());
  d->process(x.data(), 125);
  ASSERT_TRUE(d->decisionReady());
  const auto ok = d->takeDecision();
  EXPECT_TRUE(ok.complete);
  ASSERT_EQ(ok.pairs.size(), 1u);
  EXPECT_EQ(ok.pairs[0].sub_epochs, 17);
}

// Issue 16: model files are outside input. band_hz with one number read out of bounds, a pair's
// class not in `classes` wrote out of bounds in takeDecision(), length_s 0 divided by zero, -1
// was undefined behaviour, 1e7 allocated 80 GB, and the filter design's exceptions escaped.
TEST(OnlineDecoder, EveryModelFieldIsCheckedAndNamed) {
  const nlohmann::json good = smallModel();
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
  EXPECT_EQ(error("/pairs/0/classes", {"LHIM", "FOOT"}), "model: pairs[0].classes: 'FOOT' is not one of the model's classes");
  EXPECT_EQ(error("/classes", {"LHIM", "FOOT"}), "model: pairs[0].classes: 'RHIM' is not one of the model's classes");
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
  EXPECT_EQ(error("/pairs", nlohmann::json::array()), "model: pairs: expected a list of 1..1 entries");
  EXPECT_EQ(error("/pairs/0/features/0/channel", 7), "model: pairs[0].features[0].channel: expected a string");
  EXPECT_EQ(error("/pairs/0/features/0/channel", "O1"), "model: pairs[0].features[0].channel: 'O1' is not one of the model's channels");
  EXPECT_EQ(error("/window_s", {3.5, 0.5}), "model: window_s: expected [start, end] s with start < end, at most 60 s apart");
  EXPECT_EQ(error("/margin_s", -1), "model: margin_s: must be a finite number in [0, 30]");
  EXPECT_EQ(error("/channels", {"C3", "C3", "Cz"}), "model: channels: 'C3' twice");
  EXPECT_EQ(error("/pipeline", "deep"), "model: pipeline: 'deep' is not one of paper, csp, fbcsp, riemann, ts-lr, ts-en, acm, mdm");
  EXPECT_EQ(error("/model_version", 4), "model: model_version: must be in [1, 3]");
  EXPECT_EQ(error("/model_version", 3), "model: margin_after_s: missing");  // version 3 has it
  EXPECT_EQ(error("/pairs/0/sub_epochs/anchor", "middle"), "model: pairs[0].sub_epochs.anchor: expected inside or ending");
  // a model written is a model read, with the same fields
  const auto m = modelFromJson(good);
  ASSERT_TRUE(m.ok());
  const auto again = modelJson(*m);
  EXPECT_EQ(again["pairs"][0]["lda"]["w"], good["pairs"][0]["lda"]["w"]);
  EXPECT_EQ(again["window_s"], good["window_s"]);
  EXPECT_TRUE(modelFromJson(again).ok());
}
