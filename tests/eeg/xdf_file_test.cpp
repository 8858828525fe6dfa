// Issue 20: sabci's XDF reader against files built from the specification chunk by chunk
// (tests/support/xdf_spec.hpp, not sabci's writer), against Debian's libxdf on sabci's own
// files, and against hostile bytes.
#include "sabci/eeg/xdf_file.hpp"

#include <gtest/gtest.h>
#include <xdf.h>

#include "sabci/session/xdf_writer.hpp"
#include "support/sim_rig.hpp"
#include "support/xdf_spec.hpp"

using namespace sabci;
using test::XdfSpec;

namespace {

constexpr double kT0 = 5000.25;  // the EEG amplifier's first stamp (LSL clocks count from boot)

// 3 EEG channels at 250 Hz as int16, 150 samples in two chunks (the first stamped once, the
// second every sample); a marker stream on a clock 100 s ahead, with its offsets recorded.
XdfSpec specFile() {
  XdfSpec x;
  x.fileHeader().streamHeader(7, "amp", "EEG", 3, 250, "int16", {"c3", "CZ", "C4"}, "microvolts");
  x.streamHeader(2, "cues", "Markers", 1, 0, "string");
  std::vector<std::vector<std::int16_t>> a, b;
  for (int i = 0; i < 100; ++i) a.push_back({static_cast<std::int16_t>(i), static_cast<std::int16_t>(-i), 7});
  std::vector<double> stamps_b;
  for (int i = 100; i < 150; ++i) {
    b.push_back({static_cast<std::int16_t>(i), static_cast<std::int16_t>(-i), 7});
    stamps_b.push_back(kT0 + i / 250.0 + (i % 2 ? 0.0004 : -0.0004));  // jitter of a tenth of a sample
  }
  x.samples<std::int16_t>(7, a, {kT0});
  x.clockOffset(2, kT0 + 100, -100.0);
  x.strings(2, {"T1", "T2"}, {kT0 + 100 + 20 / 250.0, kT0 + 100 + 120.2 / 250.0});
  x.boundary();
  x.samples<std::int16_t>(7, b, stamps_b);
  x.clockOffset(2, kT0 + 101, -100.0);
  x.strings(2, {"late"}, {kT0 + 100 + 400 / 250.0});  // after the EEG ends: not an event of it
  x.streamFooter(7, kT0, kT0 + 149 / 250.0, 150);
  return x;
}

}  // namespace

TEST(XdfFile, ReadsEveryChunkTypeOfAFileBuiltFromTheSpecification) {
  const XdfSpec spec = specFile();
  auto x = eeg::parseXdf(spec.bytes(), "spec.xdf");
  ASSERT_TRUE(x.ok()) << x.error().message;
  EXPECT_FALSE(x->cut);
  EXPECT_EQ(x->whole_bytes, spec.bytes().size());
  EXPECT_EQ(x->boundaries, 1);
  ASSERT_EQ(x->streams.size(), 2u);
  const eeg::XdfStream* e = x->find(7);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->info.name, "amp");
  EXPECT_EQ(e->info.channel_count, 3);
  ASSERT_EQ(e->samples(), 150);
  // omitted stamps: the previous + 1 / 250 Hz (the specification's rule)
  EXPECT_DOUBLE_EQ(e->stamps[0], kT0);
  EXPECT_NEAR(e->stamps[99], kT0 + 99 / 250.0, 1e-9);
  EXPECT_NEAR(e->stamps[101], kT0 + 101 / 250.0 + 0.0004, 1e-9);
  EXPECT_EQ(e->values[3 * 42 + 0], 42.0f);
  EXPECT_EQ(e->values[3 * 142 + 1], -142.0f);
  EXPECT_FALSE(e->footer_xml.empty());
  const eeg::XdfStream* m = x->find(2);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->strings, (std::vector<std::string>{"T1", "T2", "late"}));
  ASSERT_EQ(m->clock_offsets.size(), 2u);
  EXPECT_NEAR(m->synced(kT0 + 100), kT0, 1e-6);  // the marker clock put on the recorder's

  // the builder itself is checked by libxdf: the file is XDF to another reader too
  const auto dir = test::scratch("xdf_spec");
  spec.save(dir / "spec.xdf");
  Xdf other;
  ASSERT_EQ(other.load_xdf((dir / "spec.xdf").string()), 0);
  ASSERT_EQ(other.streams.size(), 2u);
  EXPECT_EQ(other.streams[0].time_stamps.size(), 150u);
  EXPECT_EQ(other.eventMap.size(), 3u);
  std::filesystem::remove_all(dir);

  auto r = eeg::recordingFromXdf(*x);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->format, "XDF");
  EXPECT_EQ(r->info.labels, (std::vector<std::string>{"C3", "Cz", "C4"}));
  EXPECT_EQ(r->info.sampling_rate_hz, 250);
  EXPECT_EQ(r->samples, 150);
  EXPECT_EQ(r->at(77, 0), 77.0f);
  ASSERT_EQ(r->events.size(), 2u) << "the marker after the EEG's end is not one of its events";
  EXPECT_EQ(r->events[0].label, "T1");
  EXPECT_EQ(r->events[0].sample, 20);
  EXPECT_EQ(r->events[1].label, "T2");
  EXPECT_EQ(r->events[1].sample, 120) << "the nearest sample, across the jittered stamps";
  EXPECT_DOUBLE_EQ(r->events[1].onset_s, 120 / 250.0);
}

TEST(XdfFile, ChoosesTheStreamByNameOrTypeAndScalesVolts) {
  XdfSpec x;
  x.fileHeader().streamHeader(1, "acc", "Accelerometer", 6, 100, "float32");
  x.streamHeader(2, "amp-volts", "EEG", 2, 100, "double64", {"O1", "O2"}, "volts");
  x.samples<double>(2, {{1e-6, -2e-6}, {3e-6, 0}}, {10.0});
  x.samples<float>(1, {{1, 2, 3, 4, 5, 6}}, {10.0});
  auto f = eeg::parseXdf(x.bytes(), "two.xdf");
  ASSERT_TRUE(f.ok()) << f.error().message;
  auto eeg = eeg::recordingFromXdf(*f);  // the EEG-typed stream, not the one with more channels
  ASSERT_TRUE(eeg.ok()) << eeg.error().message;
  EXPECT_EQ(eeg->info.channelCount(), 2u);
  EXPECT_NEAR(eeg->at(0, 0), 1.0, 1e-5);  // µV
  EXPECT_NEAR(eeg->at(0, 1), -2.0, 1e-5);
  auto acc = eeg::recordingFromXdf(*f, "acc");
  ASSERT_TRUE(acc.ok()) << acc.error().message;
  EXPECT_EQ(acc->info.channelCount(), 6u);
  EXPECT_EQ(acc->info.labels[0], "Ch1");
  auto by_type = eeg::recordingFromXdf(*f, "accelerometer");
  ASSERT_TRUE(by_type.ok());
  EXPECT_EQ(by_type->samples, 1);
  auto none = eeg::recordingFromXdf(*f, "nirs");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("nirs"), std::string::npos);
  EXPECT_EQ(eeg::splitXdfReference("a/b.xdf#amp-volts"), std::make_pair(std::filesystem::path("a/b.xdf"), std::string("amp-volts")));
  EXPECT_EQ(eeg::splitXdfReference("a/b.edf#x").second, "");
}

TEST(XdfFile, AFileCutInsideAChunkKeepsEveryWholeChunk) {
  const XdfSpec spec = specFile();
  std::vector<std::uint8_t> bytes = spec.bytes();
  // cut inside the second EEG chunk: the first 100 samples and the first two markers remain
  const std::size_t keep = bytes.size() - 700;
  bytes.resize(keep);
  auto x = eeg::parseXdf(bytes, "cut.xdf");
  ASSERT_TRUE(x.ok()) << x.error().message;
  EXPECT_TRUE(x->cut);
  EXPECT_LT(x->whole_bytes, keep);
  EXPECT_EQ(x->find(7)->samples(), 100);
  EXPECT_EQ(x->find(2)->samples(), 2);
  EXPECT_TRUE(x->find(7)->footer_xml.empty());
  // a single length byte at the very end is a chunk cut short too
  std::vector<std::uint8_t> one(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(x->whole_bytes));
  one.push_back(4);
  auto y = eeg::parseXdf(one, "cut1.xdf");
  ASSERT_TRUE(y.ok());
  EXPECT_TRUE(y->cut);
}

TEST(XdfFile, HostileBytesAreRefusedNamingTheByteAndTheChunk) {
  auto refused = [](const XdfSpec& x, const std::string& says) {
    auto f = eeg::parseXdf(x.bytes(), "bad.xdf");
    ASSERT_FALSE(f.ok()) << says;
    EXPECT_EQ(f.error().code, ErrorCode::kBadInput);
    EXPECT_NE(f.error().message.find("bad.xdf: byte "), std::string::npos) << f.error().message;
    EXPECT_NE(f.error().message.find(says), std::string::npos) << f.error().message;
  };
  {
    auto f = eeg::parseXdf(std::vector<std::uint8_t>{'X', 'M', 'L', ':'}, "bad.xdf");
    ASSERT_FALSE(f.ok());
    EXPECT_NE(f.error().message.find("magic"), std::string::npos);
  }
  refused(XdfSpec().fileHeader().samples<float>(3, {{1.0f}}, {1.0}), "before its header");
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 5000, 100, "float32"), "channel_count");
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 1, 100, "complex128"), "header");
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 1, 100, "float32").streamHeader(1, "b", "EEG", 1, 100, "float32"),
          "a second header");
  // a sample count that the chunk cannot hold (a reader that believed it would reserve 4 GB)
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 2, 100, "float32").raw({1, 11, 3, 0, 1, 0, 0, 0, 4, 0xFF, 0xFF, 0xFF, 0x7F}),
          "do not fit");
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 1, 100, "float32").raw({1, 13, 3, 0, 1, 0, 0, 0, 1, 1, 3, 0, 0, 0, 0}),
          "a time stamp of 3 bytes");
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 1, 100, "float32").samples<float>(1, {{1.0f}}, {std::nan("")}),
          "is not a time");
  refused(XdfSpec().fileHeader().raw({2, 5}), "a chunk length of 2 bytes");
  refused(XdfSpec().fileHeader().raw({1, 1, 0}), "shorter than its tag");
  refused(XdfSpec().fileHeader().streamHeader(1, "m", "Markers", 1, 0, "string").raw({1, 11, 3, 0, 1, 0, 0, 0, 1, 1, 0, 1, 9}),
          "string 0 cut");
  refused(XdfSpec().fileHeader().streamHeader(1, "a", "EEG", 1, 100, "float32").clockOffset(1, std::nan(""), 0),
          "not a time");
}

TEST(XdfFile, AgreesWithLibxdfOnTheFilesSabcisWriterMakes) {
  const auto dir = test::scratch("xdf_reader_vs_libxdf");
  const auto file = dir / "w.xdf";
  {
    auto w = session::XdfWriter::create(file);
    ASSERT_TRUE(w.ok()) << w.error().message;
    auto eeg = (*w)->addStream({"sabci-eeg", "EEG", 2, 512, session::XdfFormat::kFloat32, {"C3", "C4"}, "microvolts", "sim"});
    auto mk = (*w)->addStream({"sabci-markers", "Markers", 1, 0, session::XdfFormat::kString, {}, "", "m"});
    ASSERT_TRUE(eeg.ok() && mk.ok());
    std::vector<double> v(2 * 64);
    for (int chunk = 0; chunk < 200; ++chunk) {  // 25 s
      for (int i = 0; i < 64; ++i) v[2 * i] = chunk * 64 + i, v[2 * i + 1] = -0.5 * (chunk * 64 + i);
      ASSERT_TRUE((*w)->writeNumeric(*eeg, v, chunk * 64 / 512.0).ok());
      if (chunk % 16 == 0) {
        const std::string s[] = {"stimulus:LHIM"};
        ASSERT_TRUE((*w)->writeStrings(*mk, s, chunk * 64 / 512.0 + 0.01).ok());
      }
    }
    ASSERT_TRUE((*w)->close().ok());
  }
  auto ours = eeg::readXdf(file);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  Xdf theirs;
  ASSERT_EQ(theirs.load_xdf(file.string()), 0);
  ASSERT_EQ(theirs.streams.size(), ours->streams.size());
  for (std::size_t k = 0; k < ours->streams.size(); ++k) {
    const auto& a = ours->streams[k];
    const auto& b = theirs.streams[k];
    EXPECT_EQ(a.info.name, b.info.name);
    EXPECT_EQ(a.clock_offsets.size(), b.clock_times.size()) << a.info.name;
    if (!a.numeric()) {  // libxdf keeps a string stream's samples in its event map
      std::size_t events = 0;
      for (const auto& [e, s] : theirs.eventMap) events += s == static_cast<int>(k);
      EXPECT_EQ(events, a.strings.size());
      continue;
    }
    ASSERT_EQ(a.stamps.size(), b.time_stamps.size()) << a.info.name;
    for (std::size_t i = 0; i < a.stamps.size(); i += 97) EXPECT_NEAR(a.stamps[i], b.time_stamps[i], 1e-9) << a.info.name << " " << i;
    for (std::size_t i = 0; i < a.stamps.size(); i += 97) EXPECT_EQ(a.values[2 * i + 1], b.time_series[1][i]);
  }
  EXPECT_EQ(ours->find(1)->samples(), 200 * 64);
  EXPECT_GE(ours->boundaries, 2);  // every 10 s of 25
  std::filesystem::remove_all(dir);
}
