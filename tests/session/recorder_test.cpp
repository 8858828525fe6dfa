// The recorder's files: BIDS names and columns, displayed onsets filled in when the stimulus
// window reports them (and "n/a" after a second without), refusing to overwrite a run.
#include <gtest/gtest.h>

#include "support/vocabulary.hpp"
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sabci/session/recorder.hpp"

using namespace sabci;
using namespace sabci::session;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RecordingSetup setup(const fs::path& root) {
  RecordingSetup s;
  s.root = root;
  s.participant = "07";
  s.session = 2;
  s.run = 3;
  s.task = "goalcued";
  s.channels = {"C3", "Cz", "C4"};
  s.rate_hz = 100;
  s.expect_displayed = true;
  return s;
}

void feed(Recorder& r, double seconds) {
  eeg::EegChunk c;
  c.channels = 3;
  c.data.assign(static_cast<std::size_t>(seconds * 100) * 3, 1.0f);
  r.onEeg(c);
}

}  // namespace

TEST(Recorder, BidsNamesAndDisplayedOnsets) {
  const fs::path root = fs::temp_directory_path() / ("sabci_rec_" + std::to_string(::getpid()));
  fs::remove_all(root);
  auto rec = Recorder::create(setup(root));
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  Recorder& r = **rec;
  EXPECT_EQ(r.files().eeg, root / "sub-07/ses-2/eeg/sub-07_ses-2_task-goalcued_run-3_eeg.bdf");
  r.onEvent(test::event(1, 0.0, 15.0, "baseline", "", 0));
  r.onDisplayed(1, 0.016);
  r.onEvent(test::event(2, 15.0, 2.0, "cross", "", 1));
  r.onEvent(test::event(3, 17.0, 4.0, "stimulus", "LHIM", 1));
  r.onDisplayed(3, 17.021);
  feed(r, 16.5);  // the cross was not reported within a second: written without
  r.onDisplayed(2, 15.5);  // too late: its row is on disk already
  feed(r, 2.0);
  r.onFinished(19.0, false);  // a live source that lags: 18.5 s arrived of 19
  const std::string ev = slurp(r.files().events);
  EXPECT_EQ(ev,
            "onset\tduration\ttrial_type\tvalue\tsample\tdisplayed_onset\n"
            "0\t15\tbaseline\tn/a\t0\t0.016\n"
            "15\t2\tcross\tn/a\t1500\tn/a\n"
            "17\t4\tstimulus\tLHIM\t1700\t17.021\n");
  EXPECT_NE(slurp(r.files().channels).find("C3\tEEG\tuV\tgood\n"), std::string::npos);
  // nothing is lost at a normal end: the last half second is a 19th record, padded, and the
  // sidecar states the real length
  EXPECT_NE(slurp(r.files().sidecar).find("\"RecordingDuration\": 18.5"), std::string::npos);
  EXPECT_EQ(r.samplesWritten(), 1850);
  EXPECT_EQ(fs::file_size(r.files().eeg), 256u * 5 + 19u * (3 * 100 + 256) * 3);
  // the same run again is refused, the recording untouched
  auto again = Recorder::create(setup(root));
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("exists"), std::string::npos);
  EXPECT_EQ(slurp(r.files().events), ev);
  EXPECT_EQ(nextFreeRun(root, "07", 2, "goalcued"), 1);
  EXPECT_EQ(bidsLabel("goal-cued"), "goalcued");
  fs::remove_all(root);
}

TEST(Recorder, ARowWithoutItsDisplayedOnsetWaitsAtMostOneSecond) {
  const fs::path root = fs::temp_directory_path() / ("sabci_rec2_" + std::to_string(::getpid()));
  fs::remove_all(root);
  auto rec = Recorder::create(setup(root));
  ASSERT_TRUE(rec.ok());
  Recorder& r = **rec;
  r.onEvent(test::event(1, 0.5, 4.0, "stimulus", "RHIM", 1));
  r.onEvent(test::event(2, 0.6, 0.0, "decision", "RHIM", 1));  // not shown on screen, but kept in order
  feed(r, 1.0);
  EXPECT_EQ(slurp(r.files().events).find("RHIM"), std::string::npos);
  feed(r, 0.6);  // 1.6 s: more than a second after the onset
  EXPECT_NE(slurp(r.files().events).find("0.5\t4\tstimulus\tRHIM\t50\tn/a\n0.6\t0\tdecision\tRHIM\t60\tn/a\n"),
            std::string::npos);
  r.onFinished(2.0, false);
  fs::remove_all(root);
}

// Issue 16: with the EEG stalled, rows waiting for their displayed onset were held in memory
// without end. They now follow the events: written once the events are kEegLag_s + 1 s ahead.
TEST(Recorder, RowsWaitingForTheDisplayDoNotPileUpWhileTheEegStalls) {
  const fs::path root = fs::temp_directory_path() / ("sabci_stall_" + std::to_string(::getpid()));
  fs::remove_all(root);
  auto rec = Recorder::create(setup(root));
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  Recorder& r = **rec;
  feed(r, 1.0);  // then the EEG stops
  for (int t = 0; t < 20; ++t) r.onEvent(test::event(t + 1, 2.0 + 4.0 * t, 4.0, "stimulus", "LHIM", t + 1));
  const std::string ev = slurp(r.files().events);  // before the end: on disk already
  const auto rows = std::count(ev.begin(), ev.end(), '\n') - 1;
  EXPECT_GE(rows, 18);  // all but those within 6 s of the last event (onset 78 s)
  EXPECT_LE(rows, 19);
  r.onFinished(80, false);
  const std::string all = slurp(r.files().events);
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n') - 1, 20);
  fs::remove_all(root);
}
