// The Results view for a participant who used both BCIs (issue 29, item 2): each participant and
// BCI apart, with that BCI's runs in the performance chart and its uncued task's P300 only; and
// the run line says no run finished here rather than "No run finished yet" beside an analysis.
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTemporaryDir>
#include <filesystem>

#include "sabci/common/paths.hpp"
#include "sabci/study/run.hpp"
#include "sabci/ui/results_view.hpp"

using namespace sabci;
using namespace sabci::ui;
namespace fs = std::filesystem;

namespace {

// A run of `protocol` for participant 01 at simulated time, recorded under `root`.
void record(const fs::path& root, const std::string& protocol, int session, std::uint64_t seed) {
  study::RunConfig c;
  c.protocol_file = paths::protocolsDir() / (protocol + ".yaml");
  c.rig_file = paths::defaultRig();
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = root;
  c.session = session;
  c.seed = seed;
  auto run = study::Run::open(c);
  ASSERT_TRUE(run) << run.error().message;
  auto out = (*run)->start();
  ASSERT_TRUE(out) << out.error().message;
}

}  // namespace

TEST(ResultsView, AParticipantWhoUsedBothBcisHasEachApart) {
  QTemporaryDir dir;
  const fs::path root = dir.path().toStdString();
  for (int session = 1; session <= 2; ++session) {
    record(root, "goal-uncued", session, 10 + session);
    record(root, "goal-uncued", session, 20 + session);
    record(root, "process-uncued", session, 30 + session);
  }
  ResultsView view;
  view.setRoot(dir.path());
  QSignalSpy analysed(&view, &ResultsView::analysed);
  view.analyse();
  ASSERT_TRUE(analysed.wait(120000) || analysed.count() == 1);
  ASSERT_TRUE(analysed.first().first().toBool()) << view.analysisText().toStdString();
  EXPECT_TRUE(view.runText().startsWith("No run finished in this console session")) << view.runText().toStdString();
  EXPECT_EQ(view.uses(), (QStringList{"01, goal selection", "01, process control"}));

  // goal selection: 2 sessions of uncued runs; its P300 lines hold that task's two runs a session
  ASSERT_TRUE(view.selectUse("01, goal selection"));
  EXPECT_EQ(view.performanceBars(), 2);  // sessions 1 and 2, uncued
  auto lines = view.p300Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines["session 1"], 2);
  EXPECT_EQ(lines["session 2"], 2);
  // process control: one run a session, never joined with the goal-selection runs at the same trial
  ASSERT_TRUE(view.selectUse("01, process control"));
  EXPECT_EQ(view.performanceBars(), 2);
  lines = view.p300Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines["session 1"], 1);
  EXPECT_EQ(lines["session 2"], 1);
  EXPECT_FALSE(view.selectUse("01, training"));
}
