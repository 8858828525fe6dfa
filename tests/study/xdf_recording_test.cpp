// Issue 20: every run is also recorded as one XDF file in sourcedata/, the way LabRecorder
// records an LSL session: read back by Debian's libxdf, every stream's sample count and every
// marker agree with the BIDS files of the same run.
#include <gtest/gtest.h>
#include <xdf.h>

#include <fstream>

#include "sabci/common/paths.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/study/run.hpp"
#include "support/sim_rig.hpp"

using namespace sabci;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> rows(const fs::path& tsv) {  // without the header
  std::ifstream in(tsv);
  std::vector<std::string> out;
  std::string l;
  std::getline(in, l);
  while (std::getline(in, l))
    if (!l.empty()) out.push_back(l);
  return out;
}

const Xdf::Stream& stream(const Xdf& x, const std::string& name) {
  for (const auto& s : x.streams)
    if (s.info.name == name) return s;
  ADD_FAILURE() << "no stream " << name;
  static const Xdf::Stream none{};
  return none;
}

std::vector<std::pair<std::string, double>> markers(const Xdf& x, const std::string& name) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [event, s] : x.eventMap)
    if (x.streams[static_cast<std::size_t>(s)].info.name == name) out.emplace_back(event.first, event.second);
  return out;
}

}  // namespace

TEST(XdfRecording, AGoalSelectionRunsXdfHasEveryStreamMatchingItsBidsFiles) {
  const fs::path root = test::scratch("xdf_run");
  study::RunConfig c;
  c.protocol_file = paths::protocolsDir() / "goal-cued.yaml";
  c.rig_file = paths::defaultRig();
  c.model_file = paths::resourcesDir() / "models" / "sim-default.json";
  c.root = root;
  auto run = study::Run::open(c);
  ASSERT_TRUE(run.ok()) << run.error().message;
  auto out = (*run)->start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  const auto& f = out->files;
  EXPECT_EQ(f.xdf, root / "sourcedata" / "sub-01" / "ses-1" / "sub-01_ses-1_task-goalcued_run-1.xdf");

  Xdf x;
  ASSERT_EQ(x.load_xdf(f.xdf.string()), 0);
  ASSERT_EQ(x.streams.size(), 5u);

  auto bdf = eeg::loadRecording(f.eeg);
  ASSERT_TRUE(bdf.ok()) << bdf.error().message;
  const auto& e = stream(x, "sabci-eeg");
  EXPECT_EQ(e.info.channel_count, static_cast<int>(bdf->info.channelCount()));
  EXPECT_EQ(e.info.nominal_srate, bdf->info.sampling_rate_hz);
  ASSERT_EQ(static_cast<std::int64_t>(e.time_stamps.size()), bdf->samples);
  // the same microvolts as the BDF (24-bit steps of 1/32 µV there, float32 here)
  for (std::int64_t i = 0; i < bdf->samples; i += 997)
    EXPECT_NEAR(e.time_series[3][static_cast<std::size_t>(i)], bdf->at(i, 3), 1.0 / 32) << i;
  EXPECT_NEAR(e.time_stamps.back(), static_cast<double>(bdf->samples - 1) / bdf->info.sampling_rate_hz, 1e-6);

  // the event log: one marker per row, at its onset, named as LSL markers are
  const auto events = rows(f.events);
  const auto m = markers(x, "sabci-markers");
  ASSERT_EQ(m.size(), events.size());
  std::size_t stimuli = 0;
  for (const auto& [text, t] : m) stimuli += text.rfind("stimulus:", 0) == 0;
  EXPECT_EQ(stimuli, static_cast<std::size_t>(out->trials));
  EXPECT_EQ(markers(x, "sabci-decisions").size(), rows(f.decisions).size());
  EXPECT_EQ(markers(x, "sabci-robot").size(), rows(f.robot).size());
  EXPECT_EQ(markers(x, "sabci-vision").size(), rows(f.vision).size());
  EXPECT_GT(rows(f.robot).size(), 10u) << "a goal-selection run moves the arm";
  fs::remove_all(root);
}

TEST(XdfRecording, ARunsXdfRehearsesAnotherRunThroughTheRigsFilePlayback) {
  const fs::path root = test::scratch("xdf_rehearse");
  study::RunConfig first;
  first.protocol_file = paths::protocolsDir() / "training.yaml";
  first.rig_file = paths::defaultRig();
  first.root = root / "recorded";
  auto a = study::Run::open(first);
  ASSERT_TRUE(a.ok()) << a.error().message;
  auto recorded = (*a)->start();
  ASSERT_TRUE(recorded.ok()) << recorded.error().message;

  // a rig that plays the XDF's EEG stream back in real time, with a short protocol of its own
  const fs::path proto = root / "short.yaml";
  std::ofstream(proto) << "name: short\nbci: any\nbaseline_s: 2\nstimuli:\n  total: 2\n  classes: {LHIM: 1, RHIM: 1}\n"
                          "pre_stimulus: {cross_s: 0.5}\nstimulus_s: 1\ninter_stimulus_s: [0.5, 0.5]\nclassify: false\n";
  study::RunConfig c;
  c.protocol_file = proto;
  c.rig_file = test::simRigWithEeg(root / "xdf_rig.yaml", "file:" + recorded->files.xdf.string() + "#sabci-eeg");
  c.root = root / "rehearsal";
  c.speed = study::Speed::kRealTime;
  auto b = study::Run::open(c);
  ASSERT_TRUE(b.ok()) << b.error().message;
  auto out = (*b)->start();
  ASSERT_TRUE(out.ok()) << out.error().message;
  auto played = eeg::loadRecording(out->files.eeg);
  auto source = eeg::loadRecording(recorded->files.eeg);
  ASSERT_TRUE(played.ok() && source.ok());
  EXPECT_EQ(played->info.labels, source->info.labels);
  ASSERT_GT(played->samples, 4000);
  for (std::int64_t i = 0; i < 4000; i += 499)
    for (std::size_t ch : {0u, 4u, 18u}) EXPECT_NEAR(played->at(i, ch), source->at(i, ch), 1.0 / 16) << i << " " << ch;
  fs::remove_all(root);
}
