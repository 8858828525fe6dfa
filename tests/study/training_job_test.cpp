// Training as a job (issue 28, items 1 and 7): the one orchestration behind `sabci-cli train` and
// the console. It trains every candidate on the same folds, keeps the best, reports its progress,
// ends early when aborted (from another thread, as the console's Stop does), and writes the same
// provenance whichever front end asked. On a real recording (the Graz sample, BioSig's).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "sabci/decode/model.hpp"
#include "sabci/study/training.hpp"

using namespace sabci;

namespace {

study::TrainingConfig graz(const std::string& choice) {
  study::TrainingConfig c;
  c.inputs = {std::string(SABCI_SHARED_EEG) + "/graz/erds_sample.gdf"};
  c.events = "769=LHIM,770=RHIM";
  c.candidates = study::trainingCandidates(choice, {}).value();
  c.repeats = 2;
  return c;
}

}  // namespace

TEST(TrainingJob, TheBestOfAllIsEveryPipelineButAcmAndThePapersProcedure) {
  const auto best = study::trainingCandidates("best", {});
  ASSERT_TRUE(best.ok());
  std::vector<std::string> names;
  for (const auto& c : *best) names.push_back(c.pipeline);
  std::vector<std::string> expected;
  for (const auto& n : decode::pipelineNames())
    if (n != "acm") expected.push_back(n);
  EXPECT_EQ(names, expected);
  EXPECT_TRUE((*best)[0].options.paper_procedure);
  EXPECT_EQ((*best)[0].label(), "paper (Table III procedure)");
  const auto bad = study::trainingCandidates("csp,nothere", {});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("nothere"), std::string::npos);
  EXPECT_NE(bad.error().message.find("ts-lr"), std::string::npos) << "the known ones are listed";
}

TEST(TrainingJob, TrainsEveryCandidateKeepsTheBestAndSaysWhereItCameFrom) {
  auto job = study::Training::open(graz("csp,ts-lr"));
  ASSERT_TRUE(job.ok()) << job.error().message;
  struct Progress final : study::TrainingObserver {
    std::vector<int> done;
    void onProgress(const study::JobProgress& p) override { done.push_back(p.done); }
  } progress;
  (*job)->addObserver(&progress);
  const auto out = (*job)->start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_EQ(out->trained.size(), 2u);
  EXPECT_EQ(out->best, decode::chooseBest(out->trained));
  // 2 candidates x 2 repeats x 5 folds, one snapshot after each fold, in order
  ASSERT_EQ(progress.done.size(), 20u);
  for (std::size_t i = 0; i < progress.done.size(); ++i) EXPECT_EQ(progress.done[i], static_cast<int>(i) + 1);
  EXPECT_EQ((*job)->jobProgress().done, (*job)->jobProgress().total);
  const auto& prov = out->chosen().model["provenance"];
  EXPECT_EQ(prov["inputs"].size(), 1u);
  EXPECT_EQ(prov["events"], "769=LHIM,770=RHIM");
  EXPECT_EQ(prov["window_s"], nlohmann::json::array({0.5, 3.5}));
  EXPECT_EQ(prov["n_trials"], out->epochs->epochs.size());
  EXPECT_TRUE(decode::modelFromJson(out->chosen().model).ok()) << "a model the decoder loads";
}

TEST(TrainingJob, AnAbortFromAnotherThreadEndsItAfterTheFoldInProgress) {
  auto c = graz("ts-lr,csp,riemann");
  c.repeats = 10;
  auto job = study::Training::open(c);
  ASSERT_TRUE(job.ok()) << job.error().message;
  struct AbortAt final : study::TrainingObserver {
    study::Training* job = nullptr;
    std::thread stopper;
    void onProgress(const study::JobProgress& p) override {
      if (p.done == 3) stopper = std::thread([j = job] { j->emergencyStop(); });  // the console's Stop
    }
  } abort_at;
  abort_at.job = job->get();
  (*job)->addObserver(&abort_at);
  const auto out = (*job)->start();
  abort_at.stopper.join();
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.error().code, ErrorCode::kAborted);
  EXPECT_LT((*job)->jobProgress().done, 60) << "it did not go on to the end";
  EXPECT_FALSE((*job)->stopEngaged()) << "training holds no arm";
}

TEST(TrainingJob, BadInputsAreRefusedWhenOpened) {
  auto c = graz("csp");
  c.inputs = {"/nonexistent/run.gdf"};
  EXPECT_FALSE(study::Training::open(c).ok());
  c = graz("csp");
  c.folds = 1;
  EXPECT_FALSE(study::Training::open(c).ok());
  c = graz("csp");
  c.candidates.clear();
  EXPECT_FALSE(study::Training::open(c).ok());
}
