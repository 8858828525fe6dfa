// The montage's go/no-go as a job (issue 31, item 3): the rig's EEG source opened alone, read for
// the seconds asked on the clock given, every channel judged (eeg::checkChannels). The simulated
// rig with HEOG/VEOG and a participant whose eyes follow nothing at rest is a go, its HEOG judged
// as EOG; a job aborted before a second was read says so; bad settings are refused before anything
// is opened.
#include <gtest/gtest.h>

#include "sabci/common/paths.hpp"
#include "sabci/study/montage_check.hpp"

using namespace sabci;

TEST(MontageCheck, TheSimulatedRigWithEogIsAGoAndItsEogIsJudgedAsEog) {
  time::VirtualClock clock;
  study::MontageCheckConfig c;
  c.rig = rig::loadRig(paths::resourcesDir() / "rigs" / "sim-eog.yaml");
  c.sim_profile = "eyes-only";
  c.seconds = 5;
  c.clock = &clock;
  auto job = study::MontageCheck::open(c);
  ASSERT_TRUE(job.ok()) << job.error().message;
  EXPECT_FALSE((*job)->movesArm());
  EXPECT_EQ((*job)->kind(), study::JobKind::kMontageCheck);
  auto out = (*job)->start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  ASSERT_EQ(out->labels.size(), 21u);
  EXPECT_NEAR(out->seconds, 5.0, 0.01);
  EXPECT_TRUE(out->check.go) << out->check.summary;
  EXPECT_EQ(out->labels[19], "HEOG");
  EXPECT_EQ(out->check.channels[19].quality, eeg::Quality::kGood) << out->check.channels[19].reason;
  for (std::size_t k = 0; k < 19; ++k) EXPECT_GT(out->check.channels[k].rms_uv, 3.0) << out->labels[k];  // not flat
  EXPECT_EQ((*job)->jobProgress().step, "go");
  EXPECT_FALSE((*job)->start().ok()) << "once";
}

TEST(MontageCheck, AnAbortBeforeASecondAndBadSettingsAreSaid) {
  time::VirtualClock clock;
  study::MontageCheckConfig c;
  c.rig = rig::loadRig(paths::defaultRig());
  c.clock = &clock;
  auto job = study::MontageCheck::open(c);
  ASSERT_TRUE(job.ok()) << job.error().message;
  (*job)->emergencyStop();  // no arm: an abort
  auto out = (*job)->start();
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.error().code, ErrorCode::kAborted);
  c.seconds = 0;
  EXPECT_FALSE(study::MontageCheck::open(c).ok());
  c.seconds = 10;
  c.mains_hz = 55;
  EXPECT_FALSE(study::MontageCheck::open(c).ok());
  c.mains_hz = 50;
  c.rig.eeg = *rig::parseDeviceSpec("file:/nonexistent/x.bdf");
  auto missing = study::MontageCheck::open(c);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/x.bdf"), std::string::npos) << missing.error().message;
}
