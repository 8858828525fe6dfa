// The XDF writer read back by an independent reader: Debian's libxdf (the reader of SigViewer),
// built from the XDF 1.0 specification by others. Streams, channel counts, rates, formats,
// sample counts, values, time stamps (stated and deduced), markers and clock offsets; and a
// recording killed before its footers.
#include <gtest/gtest.h>
#include <xdf.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sabci/session/xdf_writer.hpp"
#include "support/sim_rig.hpp"

using namespace sabci;
using namespace sabci::session;
namespace fs = std::filesystem;

namespace {

double eeg(int i, int k) { return 100.0 * std::sin(0.01 * i * (k + 1)) + k; }

const Xdf::Stream* byName(const Xdf& x, const std::string& name) {
  for (const auto& s : x.streams)
    if (s.info.name == name) return &s;
  return nullptr;
}

// 8 s of 3-channel EEG at 250 Hz in chunks of 37 samples, 5 markers, an irregular two-channel
// double stream with its own stamps, one stream with a clock of its own.
void record(XdfWriter& w, bool close) {
  const auto e = w.addStream({"sabci-eeg", "EEG", 3, 250.0, XdfFormat::kFloat32, {"C3", "Cz", "C4"}, "microvolts", "sim"});
  const auto m = w.addStream({"sabci-markers", "Markers", 1, 0.0, XdfFormat::kString, {}, "", "sabci"});
  const auto d = w.addStream({"sabci-votes", "Decisions", 2, 0.0, XdfFormat::kDouble64, {"a", "b"}, "", "sabci"});
  const auto o = w.addStream({"other-device", "Gaze", 1, 0.0, XdfFormat::kInt32, {}, "", "eyes"});
  ASSERT_TRUE(e.ok() && m.ok() && d.ok() && o.ok());
  for (int i = 0; i < 2000; i += 37) {
    const int n = std::min(37, 2000 - i);
    std::vector<double> v;
    for (int j = i; j < i + n; ++j)
      for (int k = 0; k < 3; ++k) v.push_back(eeg(j, k));
    ASSERT_TRUE(w.writeNumeric(*e, v, 100.0 + i / 250.0).ok());
    if (i % 370 == 0) {
      const std::string text[] = {"stimulus:LHIM & <more>"};
      ASSERT_TRUE(w.writeStrings(*m, text, 100.0 + i / 250.0 + 0.001).ok());
    }
  }
  const double votes[] = {1.5, -2.25, 3.0, 4.0};
  const double stamps[] = {101.25, 104.5};
  ASSERT_TRUE(w.writeNumeric(*d, votes, 0, stamps).ok());
  ASSERT_TRUE(w.clockOffset(*o, 50.0, 50.25).ok());
  const double gaze[] = {7, -8};
  const double gaze_at[] = {50.5, 51.5};
  ASSERT_TRUE(w.writeNumeric(*o, gaze, 0, gaze_at).ok());
  ASSERT_TRUE(w.clockOffset(*o, 55.0, 50.26).ok());
  if (close) ASSERT_TRUE(w.close().ok());
}

}  // namespace

TEST(XdfWriter, LibxdfReadsEveryStreamWithItsSamplesStampsMarkersAndClockOffsets) {
  const fs::path dir = test::scratch("xdf");
  const fs::path file = dir / "run.xdf";
  {
    auto w = XdfWriter::create(file);
    ASSERT_TRUE(w.ok()) << w.error().message;
    record(**w, true);
  }
  Xdf x;
  ASSERT_EQ(x.load_xdf(file.string()), 0);
  EXPECT_FLOAT_EQ(x.version, 1.0f);
  ASSERT_EQ(x.streams.size(), 4u);

  const Xdf::Stream* e = byName(x, "sabci-eeg");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->info.type, "EEG");
  EXPECT_EQ(e->info.channel_count, 3);
  EXPECT_EQ(e->info.nominal_srate, 250.0);
  EXPECT_EQ(e->info.channel_format, "float32");
  ASSERT_EQ(e->info.channels.size(), 3u);
  EXPECT_EQ(e->info.channels[2].at("label"), "C4");
  ASSERT_EQ(e->time_series.size(), 3u);
  ASSERT_EQ(e->time_series[0].size(), 2000u);
  ASSERT_EQ(e->time_stamps.size(), 2000u);
  for (int i = 0; i < 2000; ++i) {
    // stated on each chunk's first sample, deduced by the reader from the rate for the rest
    EXPECT_NEAR(e->time_stamps[static_cast<std::size_t>(i)], 100.0 + i / 250.0, 1e-9) << i;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(e->time_series[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)], static_cast<float>(eeg(i, k)));
  }
  EXPECT_EQ(e->info.sample_count, 2000);  // the footer
  EXPECT_NEAR(e->info.first_timestamp, 100.0, 1e-9);
  EXPECT_NEAR(e->info.last_timestamp, 100.0 + 1999 / 250.0, 1e-9);
  // recorded on the session clock: an offset of 0 every 5 s (LabRecorder's interval)
  ASSERT_EQ(e->clock_times.size(), 2u);
  EXPECT_NEAR(e->clock_times[0], 100.0, 1e-9);
  EXPECT_NEAR(e->clock_times[1], 100.0 + 1258 / 250.0, 1e-9);  // the first chunk 5 s later
  EXPECT_EQ(e->clock_values[0], 0.0);

  // markers: libxdf collects every string sample into its event map
  int markers = 0;
  for (const auto& [event, stream] : x.eventMap) {
    EXPECT_EQ(event.first, "stimulus:LHIM & <more>");
    EXPECT_EQ(x.streams[static_cast<std::size_t>(stream)].info.name, "sabci-markers");
    EXPECT_NEAR(event.second, 100.0 + markers * 370 / 250.0 + 0.001, 1e-9);
    ++markers;
  }
  EXPECT_EQ(markers, 6);

  const Xdf::Stream* d = byName(x, "sabci-votes");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->info.channel_format, "double64");
  ASSERT_EQ(d->time_stamps.size(), 2u);
  EXPECT_EQ(d->time_stamps[1], 104.5);
  EXPECT_EQ(d->time_series[1][0], -2.25f);  // libxdf keeps floats

  const Xdf::Stream* o = byName(x, "other-device");
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->info.channel_format, "int32");
  EXPECT_EQ(o->time_series[0][1], -8.0f);
  ASSERT_EQ(o->clock_times.size(), 2u) << "its own clock: only the offsets it was given";
  EXPECT_EQ(o->clock_values[1], 50.26);
  fs::remove_all(dir);
}

TEST(XdfWriter, ARecordingKilledBeforeItsFootersIsReadUpToItsLastChunk) {
  const fs::path dir = test::scratch("xdf_killed");
  const fs::path file = dir / "run.xdf", killed = dir / "killed.xdf";
  {
    auto w = XdfWriter::create(file);
    ASSERT_TRUE(w.ok());
    record(**w, false);
    fs::copy_file(file, killed);  // what a kill -9 leaves: every chunk was flushed, no footers
  }
  Xdf x;
  ASSERT_EQ(x.load_xdf(killed.string()), 0);
  const Xdf::Stream* e = byName(x, "sabci-eeg");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->time_series[0].size(), 2000u);
  EXPECT_LT(fs::file_size(killed), fs::file_size(file)) << "the closed file has the footers";
  fs::remove_all(dir);
}

TEST(XdfWriter, BadStreamsAndSamplesAreRefusedAndWriteNothing) {
  const fs::path dir = test::scratch("xdf_bad");
  auto w = XdfWriter::create(dir / "bad.xdf");
  ASSERT_TRUE(w.ok());
  EXPECT_FALSE((*w)->addStream({"x", "EEG", 0, 250.0, XdfFormat::kFloat32, {}, "", ""}).ok());
  EXPECT_FALSE((*w)->addStream({"x", "EEG", 2, 250.0, XdfFormat::kFloat32, {"only one"}, "", ""}).ok());
  EXPECT_FALSE((*w)->addStream({"x", "EEG", 2, -1.0, XdfFormat::kFloat32, {}, "", ""}).ok());
  const auto size = fs::file_size(dir / "bad.xdf");
  const auto e = (*w)->addStream({"e", "EEG", 2, 250.0, XdfFormat::kFloat32, {}, "", ""});
  const auto m = (*w)->addStream({"m", "Markers", 1, 0.0, XdfFormat::kString, {}, "", ""});
  ASSERT_TRUE(e.ok() && m.ok());
  const auto headers = fs::file_size(dir / "bad.xdf");
  EXPECT_GT(headers, size);
  const double three[] = {1, 2, 3};
  EXPECT_FALSE((*w)->writeNumeric(*e, three, 0).ok()) << "a partial sample";
  EXPECT_FALSE((*w)->writeNumeric(*m, three, 0).ok()) << "numbers into a string stream";
  EXPECT_FALSE((*w)->writeNumeric(99, three, 0).ok());
  const std::string two[] = {"a", "b"};
  EXPECT_FALSE((*w)->writeStrings(*m, two, 0).ok()) << "two strings for one channel";
  EXPECT_EQ(fs::file_size(dir / "bad.xdf"), headers);
  EXPECT_TRUE((*w)->close().ok());
  EXPECT_TRUE((*w)->close().ok());
  fs::remove_all(dir);
}
