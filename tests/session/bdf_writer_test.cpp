// The streaming BDF+ writer against the EDF+ specification (Kemp & Olivan 2003; BioSemi's
// 24-bit BDF): the header's bytes, read back by two independent readers (EDFlib, which checks
// EDF+/BDF+ compliance strictly, and libbiosig), samples, annotations, and crash repair.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <edflib.h>
#include <filesystem>
#include <fstream>

#include "sabci/eeg/recording.hpp"
#include "sabci/session/bdf_writer.hpp"

using namespace sabci::session;
namespace fs = std::filesystem;

namespace {

fs::path tempFile(const std::string& name) {
  return fs::temp_directory_path() / ("sabci_" + std::to_string(::getpid()) + "_" + name);
}

std::string bytes(const fs::path& p, std::size_t at, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(at));
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  return s;
}

BdfHeaderInfo dated() {  // EDFlib refuses a header without a valid start date
  BdfHeaderInfo info;
  info.start.tm_year = 126;
  info.start.tm_mon = 11;
  info.start.tm_mday = 16;
  return info;
}

float signal(int c, std::int64_t s) { return static_cast<float>(50.0 * std::sin(0.01 * (c + 1) * s) + c); }

std::unique_ptr<BdfWriter> writeFile(const fs::path& p, int seconds, int fs_hz = 250) {
  std::vector<BdfChannel> ch = {{"EEG C3"}, {"EEG Cz"}, {"EEG C4"}};
  BdfHeaderInfo info;
  info.start.tm_year = 126;
  info.start.tm_mon = 11;
  info.start.tm_mday = 13;
  info.start.tm_hour = 9;
  info.start.tm_min = 5;
  info.start.tm_sec = 7;
  info.patient = "sub-01 X X X";
  auto w = BdfWriter::create(p, ch, fs_hz, info);
  EXPECT_TRUE(w.ok());
  std::vector<float> block(3 * static_cast<std::size_t>(fs_hz) / 2);
  std::int64_t s = 0;
  for (int k = 0; k < seconds * 2; ++k) {  // half-second chunks: records complete across writes
    for (int i = 0; i < fs_hz / 2; ++i, ++s)
      for (int c = 0; c < 3; ++c) block[static_cast<std::size_t>(i) * 3 + c] = signal(c, s);
    EXPECT_TRUE((*w)->write(block.data(), static_cast<std::size_t>(fs_hz) / 2).ok());
    if (k == 1) (*w)->annotate(0.5, 4.0, "LHIM");
    if (k == 4) (*w)->annotate(2.252, 0, "decision:REST");
  }
  return std::move(*w);
}

}  // namespace

TEST(BdfWriter, HeaderBytesFollowTheEdfPlusSpecification) {
  const fs::path p = tempFile("hdr.bdf");
  auto w = writeFile(p, 3);
  // While recording, the number of data records is -1 (EDF+ section 2.1.3: allowed until closed).
  EXPECT_EQ(bytes(p, 236, 8), "-1      ");
  ASSERT_TRUE(w->close().ok());
  EXPECT_EQ(static_cast<unsigned char>(bytes(p, 0, 1)[0]), 0xFF);
  EXPECT_EQ(bytes(p, 1, 7), "BIOSEMI");
  EXPECT_EQ(bytes(p, 8, 12), "sub-01 X X X");
  EXPECT_EQ(bytes(p, 88, 21), "Startdate 13-DEC-2026");
  EXPECT_EQ(bytes(p, 168, 8), "13.12.26");
  EXPECT_EQ(bytes(p, 176, 8), "09.05.07");
  EXPECT_EQ(bytes(p, 184, 8), "1280    ");  // 256 * (1 + 4 signals)
  EXPECT_EQ(bytes(p, 192, 5), "BDF+C");
  EXPECT_EQ(bytes(p, 236, 8), "3       ");
  EXPECT_EQ(bytes(p, 244, 8), "1       ");
  EXPECT_EQ(bytes(p, 252, 4), "4   ");
  EXPECT_EQ(bytes(p, 256 + 3 * 16, 16), "BDF Annotations ");
  // file size: header + 3 records of (3 x 250 + 256) samples x 3 bytes
  EXPECT_EQ(fs::file_size(p), 1280u + 3u * (3u * 250u + 256u) * 3u);
  // first record's annotation signal starts with the time-keeping TAL "+0\x14\x14\0"
  EXPECT_EQ(bytes(p, 1280 + 3 * 250 * 3, 5), std::string("+0\x14\x14\0", 5));
  fs::remove(p);
}

TEST(BdfWriter, EdflibReadsItAsCompliantBdfPlus) {
  const fs::path p = tempFile("edflib.bdf");
  writeFile(p, 4)->close().ok();
  edf_hdr_struct hdr{};
  ASSERT_EQ(edfopen_file_readonly(p.c_str(), &hdr, EDFLIB_READ_ALL_ANNOTATIONS), 0) << "EDFlib error " << hdr.filetype;
  EXPECT_EQ(hdr.filetype, EDFLIB_FILETYPE_BDFPLUS);
  EXPECT_EQ(hdr.edfsignals, 3);
  EXPECT_EQ(hdr.datarecords_in_file, 4);
  EXPECT_EQ(hdr.signalparam[0].smp_in_datarecord, 250);
  EXPECT_STREQ(hdr.signalparam[1].label, "EEG Cz          ");
  ASSERT_EQ(hdr.annotations_in_file, 2);
  edf_annotation_struct a{};
  ASSERT_EQ(edf_get_annotation(hdr.handle, 0, &a), 0);
  EXPECT_EQ(a.onset, 5000000LL);  // units of 100 ns: 0.5 s
  EXPECT_STREQ(a.annotation, "LHIM");
  EXPECT_STREQ(a.duration, "4");
  ASSERT_EQ(edf_get_annotation(hdr.handle, 1, &a), 0);
  EXPECT_EQ(a.onset, 22520000LL);
  EXPECT_STREQ(a.annotation, "decision:REST");
  std::vector<double> buf(1000);
  ASSERT_EQ(edfread_physical_samples(hdr.handle, 2, 1000, buf.data()), 1000);
  double worst = 0;
  for (int s = 0; s < 1000; ++s) worst = std::max(worst, std::abs(buf[static_cast<std::size_t>(s)] - signal(2, s)));
  EXPECT_LT(worst, 1.0 / 32.0);  // 24 bits over ±262144 µV
  edfclose_file(hdr.handle);
  fs::remove(p);
}

TEST(BdfWriter, LibbiosigReadsSamplesAndAnnotations) {
  const fs::path p = tempFile("biosig.bdf");
  writeFile(p, 4)->close().ok();
  auto r = sabci::eeg::loadRecording(p);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->samples, 1000);
  EXPECT_EQ(r->info.labels, (std::vector<std::string>{"C3", "Cz", "C4"}));
  ASSERT_EQ(r->events.size(), 2u);
  EXPECT_EQ(r->events[0].label, "LHIM");
  EXPECT_EQ(r->events[0].sample, 125);
  EXPECT_EQ(r->events[1].label, "decision:REST");
  EXPECT_NEAR(r->events[1].onset_s, 2.252, 1e-6);
  EXPECT_NEAR(r->at(777, 1), signal(1, 777), 1.0 / 32.0);
  fs::remove(p);
}

TEST(BdfWriter, RepairCountsWholeRecordsAndCutsAPartialOne) {
  const fs::path p = tempFile("crash.bdf"), live = tempFile("live.bdf");
  {
    // A crash: what is on disk while the writer is still open (header -1, whole records
    // flushed), and half a record being written when the process died.
    auto w = writeFile(live, 5);
    fs::copy_file(live, p, fs::copy_options::overwrite_existing);
    std::ofstream tail(p, std::ios::app | std::ios::binary);
    tail << std::string(1000, 'x');
  }
  fs::remove(live);
  EXPECT_EQ(bytes(p, 236, 8), "-1      ");
  auto r = repairBdf(p);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->changed);
  EXPECT_EQ(r->header_records, -1);
  EXPECT_EQ(r->records, 5);
  EXPECT_EQ(r->bytes_cut, 1000);
  edf_hdr_struct hdr{};
  ASSERT_EQ(edfopen_file_readonly(p.c_str(), &hdr, EDFLIB_READ_ALL_ANNOTATIONS), 0);
  EXPECT_EQ(hdr.datarecords_in_file, 5);
  EXPECT_EQ(hdr.annotations_in_file, 2);
  edfclose_file(hdr.handle);
  auto again = repairBdf(p);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->changed);
  fs::remove(p);
}

TEST(BdfWriter, TalEncoding) {
  EXPECT_EQ(encodeTal(1.5, 4, "LHIM"), std::string("+1.5\x15" "4\x14LHIM\x14\0", 13));
  EXPECT_EQ(encodeTal(0.001, 0, "a\x14" "b"), std::string("+0.001\x14" "a b\x14\0", 12));
}

// Issue 16: a normal end loses nothing. 2.6 s of samples are 3 records; the last is padded,
// annotated where the real samples end, and durationS() (the sidecar's RecordingDuration) is 2.6.
TEST(BdfWriter, CloseWritesTheLastPartialRecordPaddedAndSaysWhereItEnds) {
  const fs::path p = tempFile("partial.bdf");
  std::vector<BdfChannel> ch = {{"EEG C3"}, {"EEG Cz"}};
  auto w = BdfWriter::create(p, ch, 250, dated());
  ASSERT_TRUE(w.ok());
  std::vector<float> block(2 * 650);
  for (int s = 0; s < 650; ++s) block[2 * s] = block[2 * s + 1] = static_cast<float>(s);
  ASSERT_TRUE((*w)->write(block.data(), 650).ok());
  EXPECT_EQ((*w)->records(), 2);
  ASSERT_TRUE((*w)->close().ok());
  EXPECT_EQ((*w)->records(), 3);
  EXPECT_DOUBLE_EQ((*w)->durationS(), 2.6);
  EXPECT_EQ((*w)->paddedSamples(), 100u);
  edf_hdr_struct hdr{};
  ASSERT_EQ(edfopen_file_readonly(p.c_str(), &hdr, EDFLIB_READ_ALL_ANNOTATIONS), 0) << "EDFlib error " << hdr.filetype;
  EXPECT_EQ(hdr.datarecords_in_file, 3);
  std::vector<double> buf(750);
  ASSERT_EQ(edfread_physical_samples(hdr.handle, 1, 750, buf.data()), 750);
  EXPECT_NEAR(buf[649], 649.0, 1.0 / 32);  // the last real sample
  EXPECT_NEAR(buf[650], 0.0, 1.0 / 32);    // padding
  ASSERT_EQ(hdr.annotations_in_file, 1);
  edf_annotation_struct a{};
  ASSERT_EQ(edf_get_annotation(hdr.handle, 0, &a), 0);
  EXPECT_EQ(a.onset, 26000000LL);
  EXPECT_NE(std::string(a.annotation).find("recording ends"), std::string::npos);
  edfclose_file(hdr.handle);
  fs::remove(p);
}

// An annotation longer than one record's annotation signal (3 x 256 bytes) was never written,
// and held every later one back. Now it is split into TALs of the same onset; all arrive.
TEST(BdfWriter, AnAnnotationLongerThanARecordIsSplitAndNothingIsHeldBack) {
  const fs::path p = tempFile("long.bdf");
  std::vector<BdfChannel> ch = {{"EEG C3"}};
  auto w = BdfWriter::create(p, ch, 100, dated());
  ASSERT_TRUE(w.ok());
  std::string text;
  for (int i = 0; i < 300; ++i) text += static_cast<char>('a' + i % 26);
  text += std::string(1800, 'x');
  (*w)->annotate(0.25, 0, text);
  (*w)->annotate(0.5, 0, "after");
  std::vector<float> block(100, 1.0f);
  for (int k = 0; k < 8; ++k) ASSERT_TRUE((*w)->write(block.data(), 100).ok());
  EXPECT_EQ((*w)->pendingAnnotations(), 0u);
  ASSERT_TRUE((*w)->close().ok());
  edf_hdr_struct hdr{};
  ASSERT_EQ(edfopen_file_readonly(p.c_str(), &hdr, EDFLIB_READ_ALL_ANNOTATIONS), 0) << "EDFlib error " << hdr.filetype;
  // pieces of at most 500 bytes, so that EDFlib (512 characters an annotation) keeps each whole
  std::string joined;
  bool after = false;
  for (long long i = 0; i < hdr.annotations_in_file; ++i) {
    edf_annotation_struct a{};
    ASSERT_EQ(edf_get_annotation(hdr.handle, static_cast<int>(i), &a), 0);
    if (std::string(a.annotation) == "after") after = true;
    else if (a.onset == 2500000LL) joined += a.annotation;
  }
  edfclose_file(hdr.handle);
  EXPECT_EQ(joined, text);
  EXPECT_TRUE(after);
  fs::remove(p);
}

// NaN and infinities have no BDF code: written as the ends of the range (NaN the bottom), counted.
TEST(BdfWriter, NonFiniteSamplesAreClippedAndCounted) {
  const fs::path p = tempFile("nan.bdf");
  std::vector<BdfChannel> ch = {{"EEG C3"}};
  auto w = BdfWriter::create(p, ch, 4, dated());
  ASSERT_TRUE(w.ok());
  const float v[4] = {std::nanf(""), INFINITY, -INFINITY, 12.5f};
  ASSERT_TRUE((*w)->write(v, 4).ok());
  ASSERT_TRUE((*w)->close().ok());
  EXPECT_EQ((*w)->nonFiniteSamples(), 3);
  edf_hdr_struct hdr{};
  ASSERT_EQ(edfopen_file_readonly(p.c_str(), &hdr, EDFLIB_DO_NOT_READ_ANNOTATIONS), 0);
  int d[4];
  ASSERT_EQ(edfread_digital_samples(hdr.handle, 0, 4, d), 4);
  EXPECT_EQ(d[0], -8388608);
  EXPECT_EQ(d[1], 8388607);
  EXPECT_EQ(d[2], -8388608);
  EXPECT_NEAR(d[3], 400, 1);  // 12.5 µV in 1/32 µV steps
  edfclose_file(hdr.handle);
  fs::remove(p);
}
