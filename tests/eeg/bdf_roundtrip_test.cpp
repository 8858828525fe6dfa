// BDF+ (24-bit) read through libbiosig: a file written with EDFlib (an independent writer) is
// read back with its samples, rate, labels and annotations.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <edflib.h>

#include "sabci/eeg/recording.hpp"

using namespace sabci::eeg;

TEST(Recording, ReadsABdfPlusWrittenByEdflib) {
  const std::string file = "/tmp/sabci_bdf_" + std::to_string(::getpid()) + ".bdf";
  const int fs = 256, seconds = 4, nc = 3;
  const char* labels[nc] = {"C3", "Cz", "C4"};
  const int h = edfopen_file_writeonly(file.c_str(), EDFLIB_FILETYPE_BDFPLUS, nc);
  ASSERT_GE(h, 0);
  for (int c = 0; c < nc; ++c) {
    edf_set_samplefrequency(h, c, fs);
    edf_set_physical_maximum(h, c, 1000.0);
    edf_set_physical_minimum(h, c, -1000.0);
    edf_set_digital_maximum(h, c, 8388607);
    edf_set_digital_minimum(h, c, -8388608);
    edf_set_label(h, c, labels[c]);
    edf_set_physical_dimension(h, c, "uV");
  }
  std::vector<double> buf(fs);
  for (int s = 0; s < seconds; ++s)
    for (int c = 0; c < nc; ++c) {
      for (int i = 0; i < fs; ++i) buf[i] = 100.0 * std::sin(2 * M_PI * (c + 1) * (s * fs + i) / fs);
      ASSERT_EQ(edfwrite_physical_samples(h, buf.data()), 0);
    }
  // EDFlib annotation times are in units of 100 µs
  ASSERT_EQ(edfwrite_annotation_utf8(h, 15000, 40000, "LHIM"), 0);
  ASSERT_EQ(edfwrite_annotation_utf8(h, 25000, 10000, "RHIM"), 0);
  ASSERT_EQ(edfclose_file(h), 0);

  const auto r = loadRecording(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->format, "BDF");
  EXPECT_EQ(r->info.labels, (std::vector<std::string>{"C3", "Cz", "C4"}));
  EXPECT_DOUBLE_EQ(r->info.sampling_rate_hz, fs);
  EXPECT_EQ(r->samples, fs * seconds);
  double worst = 0;  // 24 bits over ±1000 µV: a step of 1.2e-4 µV
  for (int s = 0; s < fs * seconds; ++s)
    for (int c = 0; c < nc; ++c)
      worst = std::max(worst, std::abs(r->at(s, c) - 100.0 * std::sin(2 * M_PI * (c + 1) * s / fs)));
  EXPECT_LT(worst, 1e-3);
  ASSERT_EQ(r->events.size(), 2u);
  EXPECT_EQ(r->events[0].label, "LHIM");
  EXPECT_NEAR(r->events[0].onset_s, 1.5, 1e-6);
  EXPECT_NEAR(r->events[0].duration_s, 4.0, 1e-6);
  EXPECT_EQ(r->events[0].sample, 384);
  EXPECT_EQ(r->events[1].label, "RHIM");
  std::remove(file.c_str());
}
