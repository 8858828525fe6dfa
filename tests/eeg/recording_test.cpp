// The shared real recordings (../shared/data/eeg): exact metadata and event counts.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "sabci/eeg/file_playback.hpp"
#include "sabci/eeg/recording.hpp"

using namespace sabci;
using namespace sabci::eeg;

namespace {
const std::filesystem::path kData = SABCI_SHARED_EEG;
Recording load(const char* rel) {
  auto r = loadRecording(kData / rel);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r.value()) : Recording{};
}
}  // namespace

TEST(SharedRecordings, ChecksumsVerify) {
  ASSERT_TRUE(std::filesystem::exists(kData / "SHA256SUMS")) << kData;
  const std::string cmd = "cd '" + kData.string() + "' && sha256sum --quiet -c SHA256SUMS";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST(SharedRecordings, EegmmidbRunsHave30CuesOf15Rest) {
  for (const char* f : {"eegmmidb/S001R03.edf", "eegmmidb/S001R04.edf", "eegmmidb/S001R07.edf", "eegmmidb/S001R08.edf"}) {
    const Recording r = load(f);
    EXPECT_EQ(r.info.channelCount(), 64u) << f;
    EXPECT_DOUBLE_EQ(r.info.sampling_rate_hz, 160.0);
    EXPECT_EQ(r.samples, 20000);
    EXPECT_DOUBLE_EQ(r.durationS(), 125.0);
    const auto c = r.eventCounts();
    EXPECT_EQ(c.at("T0"), 15) << f;
    EXPECT_EQ(c.at("T0") + c.at("T1") + c.at("T2"), 30) << f;
    EXPECT_EQ(r.events.size(), 30u);
    EXPECT_EQ(r.info.labels[0], "FC5");  // "Fc5." normalised
    EXPECT_EQ(r.info.labels[10], "Cz");  // "Cz.."
  }
  const Recording r4 = load("eegmmidb/S001R04.edf");
  EXPECT_EQ(r4.eventCounts().at("T1"), 8);
  EXPECT_EQ(r4.eventCounts().at("T2"), 7);
  EXPECT_NEAR(r4.events[1].onset_s, 4.2, 1e-9);  // T2 after a 4.2 s T0
  EXPECT_NEAR(r4.events[1].duration_s, 4.1, 1e-9);
}

TEST(SharedRecordings, GrazSampleHas20LeftAnd20RightCues) {
  const Recording r = load("graz/erds_sample.gdf");
  EXPECT_EQ(r.format, "GDF");
  EXPECT_EQ(r.info.channelCount(), 4u);
  EXPECT_DOUBLE_EQ(r.info.sampling_rate_hz, 256.0);
  EXPECT_NEAR(r.durationS(), 380.5, 0.5);
  const auto c = r.eventCounts();
  EXPECT_EQ(c.at("769"), 20);
  EXPECT_EQ(c.at("770"), 20);
  EXPECT_EQ(c.at("768"), 40);
  EXPECT_EQ(c.at("786"), 40);
  EXPECT_EQ(c.at("785"), 40);
  EXPECT_EQ(c.at("781"), 40);
}

TEST(SharedRecordings, Bci2000P300SpellerFlashesAndTargets) {
  const Recording r = load("bci2000/eeg3_1.dat");
  EXPECT_EQ(r.format, "BCI2000");
  EXPECT_EQ(r.info.labels, (std::vector<std::string>{"Fz", "Cz", "P3", "Pz", "P4", "PO7", "Oz", "PO8"}));
  EXPECT_DOUBLE_EQ(r.info.sampling_rate_hz, 256.0);
  EXPECT_NEAR(r.durationS(), 222.0, 0.5);
  int flashes = 0;
  for (const auto& [label, n] : r.eventCounts())
    if (label.rfind("StimulusCode=", 0) == 0) flashes += n;
  EXPECT_EQ(flashes, 720);
  EXPECT_EQ(r.eventCounts().at("StimulusType=1"), 120);
  EXPECT_EQ(r.eventCounts().at("StimulusType=0"), 600);
  for (int code = 1; code <= 12; ++code) EXPECT_EQ(r.eventCounts().at("StimulusCode=" + std::to_string(code)), 60);
}

TEST(SharedRecordings, Bci2000OddballTargets) {
  const Recording r = load("bci2000/eeg2_1.dat");
  EXPECT_EQ(r.info.channelCount(), 64u);
  EXPECT_DOUBLE_EQ(r.info.sampling_rate_hz, 160.0);
  EXPECT_NEAR(r.durationS(), 158.0, 0.5);
  EXPECT_EQ(r.eventCounts().at("StimulusType=1"), 20);
  EXPECT_EQ(r.eventCounts().at("StimulusType=0") + r.eventCounts().at("StimulusType=1"), 100);
}

TEST(SharedRecordings, BadFilesAreClearErrors) {
  const auto missing = loadRecording("/nonexistent.edf");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no such file"), std::string::npos);
  const auto not_eeg = loadRecording(kData / "README.md");
  ASSERT_FALSE(not_eeg.ok());
}

TEST(FilePlayback, RealTimePacingAndEventsOnTheSessionClock) {
  auto p = FilePlayback::open(kData / "eegmmidb/S001R04.edf", FilePlayback::Pacing::kRealTime);
  ASSERT_TRUE(p.ok());
  FilePlayback& pb = *p.value();
  ASSERT_TRUE(pb.start(time::fromSeconds(10.0)).ok());
  EegChunk c;
  EXPECT_EQ(*pb.read(time::fromSeconds(10.0 + 1.0), c), 161u);  // samples 0..160
  EXPECT_DOUBLE_EQ(c.first_time_s, 10.0);
  EXPECT_EQ(c.at(3, 0), pb.recording().at(3, 0));
  const auto ev = pb.takeEvents();
  ASSERT_EQ(ev.size(), 1u);  // T0 at 0 s
  EXPECT_EQ(ev[0].label, "T0");
  EXPECT_DOUBLE_EQ(ev[0].onset_s, 10.0);
  EegChunk rest;
  auto fast = FilePlayback::open(kData / "eegmmidb/S001R04.edf", FilePlayback::Pacing::kAsFastAsPossible);
  ASSERT_TRUE(fast.value()->start(time::Nanos(0)).ok());
  std::size_t total = 0;
  while (!fast.value()->finished()) total += *fast.value()->read(time::Nanos(0), rest);
  EXPECT_EQ(total, 20000u);
  EXPECT_EQ(fast.value()->takeEvents().size(), 30u);
}

// Issue 16: BCI2000 headers whose states lie outside the state vector read out of bounds
// (`sabci-cli eeg info` segfaulted), a 0-byte record divided by zero, a HeaderLen past the end
// underflowed, non-numbers threw from stoi, and ChannelNames= 2147483647 looped for minutes.
TEST(Bci2000Header, EverythingItStatesIsCheckedAgainstTheFile) {
  auto header = [](const std::string& first, const std::string& rest, std::size_t pad = 64) {
    std::string h = first + "\r\n" + rest;  // "HeaderLen= 0000": four characters for the length
    const std::string len = std::to_string(h.size());
    h.replace(h.find("HeaderLen= ") + 11, 4, len + std::string(4 - len.size(), ' '));
    return h + std::string(pad, '\0');
  };
  const std::string states = "[ State Vector Definition ]\r\nStimulusCode 5 0 0 0\r\n";
  auto ok = parseBci2000Header(header("HeaderLen= 0000 SourceCh= 2 StatevectorLen= 1", states), "ok.dat");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  ASSERT_EQ(ok->states.size(), 1u);
  auto err = [&](const std::string& first, const std::string& rest) {
    auto h = parseBci2000Header(header(first, rest), "bad.dat");
    return h ? std::string("accepted") : h.error().message;
  };
  EXPECT_EQ(err("HeaderLen= 0000 SourceCh= 2 StatevectorLen= 1", "[ State Vector Definition ]\r\nStimulusCode 16 0 0 0\r\n"),
            "bad.dat:3: State Vector Definition: StimulusCode: bits 0..15 lie outside the state vector of 1 bytes");
  EXPECT_EQ(err("HeaderLen= 0000 SourceCh= 2 StatevectorLen= 1", "[ State Vector Definition ]\r\nX 1 0 7 9\r\n"),
            "bad.dat:3: State Vector Definition: X: length 1..32, byte and bit 0..7 expected");
  EXPECT_EQ(err("HeaderLen= 0000 SourceCh= x StatevectorLen= 1", states),
            "bad.dat:1: SourceCh: 'x' is not a channel count in 1..4096");
  EXPECT_EQ(err("HeaderLen= 0000 SourceCh= 2 StatevectorLen= 99999999999", states),
            "bad.dat:1: StatevectorLen: '99999999999' is not a length in 0..4096");
  EXPECT_EQ(err("HeaderLen= 0000 SourceCh= 2 StatevectorLen= 1", "[ Parameter Definition ]\r\nSource list ChannelNames= 2147483647 C3 C4\r\n"),
            "bad.dat:3: ChannelNames: '2147483647' is not a count in 0..4096");
  auto past = parseBci2000Header("HeaderLen= 99999 SourceCh= 2 StatevectorLen= 1\r\n", "past.dat");
  ASSERT_FALSE(past.ok());
  EXPECT_NE(past.error().message.find("past the end of the file"), std::string::npos) << past.error().message;
  // a record of 0 bytes cannot be formed (SourceCh >= 1), and a state read stays inside each record
  const std::string data = header("HeaderLen= 0000 SourceCh= 1 StatevectorLen= 1", states, 0) + std::string("\x01\x00\x1f", 3);
  auto h = parseBci2000Header(data, "rec.dat");
  ASSERT_TRUE(h.ok()) << h.error().message;
  auto code = bci2000State(data, *h, "StimulusCode");
  ASSERT_TRUE(code.ok());
  ASSERT_EQ(code->size(), 1u);  // one record of 2 + 1 bytes
  EXPECT_EQ((*code)[0], 0x1fu);
}
