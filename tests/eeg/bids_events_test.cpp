// A BIDS recording whose file holds no events takes them from its _events.tsv (issue 33: "any
// BIDS-EEG dataset with _events.tsv"): a plain EDF (no annotations; written here byte by byte as
// the EDF specification of Kemp et al. 1992 lays it out) with an events.tsv beside it; and the
// TSV's errors, each naming file:line: field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "sabci/eeg/recording.hpp"

using namespace sabci;
namespace fs = std::filesystem;

namespace {

std::string field(const std::string& s, std::size_t n) { return (s + std::string(n, ' ')).substr(0, n); }

// A plain EDF: `channels` at 100 Hz, `seconds` records of 1 s, a 10 Hz sine of 10 µV each.
void writeEdf(const fs::path& file, const std::vector<std::string>& channels, int seconds) {
  const int ns = static_cast<int>(channels.size()), fs_hz = 100;
  std::string h = field("0", 8) + field("X X X X", 80) + field("Startdate 01-JAN-2020 X X X", 80) + field("01.01.20", 8) +
                  field("00.00.00", 8) + field(std::to_string(256 + 256 * ns), 8) + field("", 44) +
                  field(std::to_string(seconds), 8) + field("1", 8) + field(std::to_string(ns), 4);
  auto each = [&](const std::string& v, std::size_t n) {
    for (int c = 0; c < ns; ++c) h += field(v.empty() ? channels[static_cast<std::size_t>(c)] : v, n);
  };
  each("", 16);
  each("AgAgCl", 80);
  each("uV", 8);
  each("-3276.8", 8);
  each("3276.7", 8);
  each("-32768", 8);
  each("32767", 8);
  each("HP:0.1Hz", 80);
  each(std::to_string(fs_hz), 8);
  each(" ", 32);  // reserved
  std::ofstream out(file, std::ios::binary);
  out << h;
  for (int r = 0; r < seconds; ++r)
    for (int c = 0; c < ns; ++c)
      for (int s = 0; s < fs_hz; ++s) {
        const double t = r + s / 100.0, uv = 10 * std::sin(2 * M_PI * 10 * t);
        const auto v = static_cast<std::int16_t>(std::lround(uv * 10));  // 0.1 µV per unit
        out.put(static_cast<char>(v & 0xff));
        out.put(static_cast<char>((v >> 8) & 0xff));
      }
}

}  // namespace

TEST(BidsEvents, AnEdfWithoutAnnotationsTakesTheEventsOfItsTsv) {
  const fs::path dir = fs::temp_directory_path() / ("sabci_bids_events_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path edf = dir / "sub-01_task-mi_run-1_eeg.edf";
  writeEdf(edf, {"C3", "C4"}, 20);
  {
    const auto r = eeg::loadRecording(edf);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->events.empty());  // nothing in the file itself
    EXPECT_DOUBLE_EQ(r->info.sampling_rate_hz, 100.0);
  }
  std::ofstream(dir / "sub-01_task-mi_run-1_events.tsv") << "onset\tduration\ttrial_type\tvalue\n"
                                                             "2.0\t4.0\tLHIM\t1\n"
                                                             "8.5\tn/a\tRHIM\t2\n"
                                                             "14.25\t4\tn/a\t3\n";
  const auto r = eeg::loadRecording(edf);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->events.size(), 2u);  // the n/a row is no event
  EXPECT_EQ(r->events[0].label, "LHIM");
  EXPECT_DOUBLE_EQ(r->events[0].onset_s, 2.0);
  EXPECT_DOUBLE_EQ(r->events[0].duration_s, 4.0);
  EXPECT_EQ(r->events[0].sample, 200);
  EXPECT_EQ(r->events[1].label, "RHIM");
  EXPECT_EQ(r->events[1].sample, 850);
  fs::remove_all(dir);
}

TEST(BidsEvents, ABadTsvNamesTheLineAndTheField) {
  const fs::path dir = fs::temp_directory_path() / ("sabci_bids_events_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto check = [&](const std::string& text, const std::string& expect) {
    const fs::path f = dir / "x_events.tsv";
    std::ofstream(f) << text;
    const auto r = eeg::readBidsEvents(f, 100);
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(expect), std::string::npos) << r.error().message;
  };
  check("duration\ttrial_type\n1\tA\n", "x_events.tsv:1: onset");
  check("onset\tduration\n1\t2\n", "x_events.tsv:1: trial_type");
  check("onset\ttrial_type\n1\tA\n-3\tB\n", "x_events.tsv:3: onset");
  check("onset\tduration\ttrial_type\n1\tlong\tA\n", "x_events.tsv:2: duration");
  check("onset\ttrial_type\n1\tA\textra\n", "x_events.tsv:2: 3 columns");
  // the value column serves when there is no trial_type
  std::ofstream(dir / "v_events.tsv") << "onset\tvalue\n1.5\t769\n";
  const auto v = eeg::readBidsEvents(dir / "v_events.tsv", 250);
  ASSERT_TRUE(v);
  ASSERT_EQ(v->size(), 1u);
  EXPECT_EQ((*v)[0].label, "769");
  EXPECT_EQ((*v)[0].sample, 375);
  EXPECT_EQ(eeg::bidsEventsFile("/d/sub-1_task-a_run-2_eeg.bdf"), fs::path("/d/sub-1_task-a_run-2_events.tsv"));
  EXPECT_TRUE(eeg::bidsEventsFile("/d/recording.edf").empty());
  fs::remove_all(dir);
}
