// The health rules, headless: what turns a traffic light amber or red.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sabci/study/device_health.hpp"

using namespace sabci;
using study::Health;

namespace {
std::vector<robot::ServoState> servos(int hottest_c, std::uint8_t error = 0) {
  std::vector<robot::ServoState> s(5);
  for (int i = 0; i < 5; ++i) {
    s[static_cast<std::size_t>(i)].id = i + 1;
    s[static_cast<std::size_t>(i)].temperature_c = 40;
    s[static_cast<std::size_t>(i)].torque = true;
  }
  s[2].temperature_c = hottest_c;
  s[3].error = error;
  s[4].load = -612;
  return s;
}
}  // namespace

TEST(DeviceHealth, ServosWarnAbove70DegreesAndFailOnAnyErrorOrTheStop) {
  EXPECT_EQ(study::servoHealth(servos(70), false, false), Health::kOk);
  EXPECT_EQ(study::servoHealth(servos(71), false, false), Health::kWarning);
  EXPECT_EQ(study::servoHealth(servos(40, 0x04), false, false), Health::kError);  // overheating bit
  EXPECT_EQ(study::servoHealth(servos(40), true, false), Health::kError);
  EXPECT_EQ(study::servoHealth(servos(40), false, true), Health::kError);
  study::HealthRules cooler;
  cooler.servo_warning_c = 60;
  EXPECT_EQ(study::servoHealth(servos(65), false, false, cooler), Health::kWarning);
  const auto s = study::summarise(servos(66, 0x20));
  EXPECT_EQ(s.servos, 5);
  EXPECT_EQ(s.torque_on, 5);
  EXPECT_EQ(s.max_temperature_c, 66);
  EXPECT_EQ(s.max_load, 612);
  EXPECT_EQ(s.with_errors, 1);
}

TEST(DeviceHealth, EegByRateAndByTheWorstChannel) {
  // one second of 19 channels at 1000 Hz: 10 µV alpha is good; a flat channel is bad
  const std::size_t n = 1000, nc = 19;
  std::vector<float> x(n * nc);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < nc; ++c)
      x[i * nc + c] = c == 7 ? 0.0f : static_cast<float>(10.0 * std::sin(2 * std::numbers::pi * 10.0 * i / 1000.0));
  std::vector<eeg::ChannelQuality> q;
  for (std::size_t c = 0; c < nc; ++c) q.push_back(eeg::channelQuality(x.data() + c, n, nc, 1000.0));
  EXPECT_EQ(q[0].quality, eeg::Quality::kGood);
  EXPECT_EQ(q[7].quality, eeg::Quality::kBad);
  std::vector<eeg::ChannelQuality> good(q.begin(), q.begin() + 7);
  EXPECT_EQ(study::eegHealth(1000, 1000, good), Health::kOk);
  EXPECT_EQ(study::eegHealth(1000, 1000, q), Health::kWarning);
  EXPECT_EQ(study::eegHealth(899, 1000, good), Health::kWarning);  // below 90 % of nominal
  EXPECT_EQ(study::eegHealth(0, 1000, good), Health::kError);
}

TEST(DeviceHealth, CameraAndDisplay) {
  EXPECT_EQ(study::cameraHealth(true, false), Health::kOk);
  EXPECT_EQ(study::cameraHealth(true, true), Health::kWarning);
  EXPECT_EQ(study::cameraHealth(false, false), Health::kWarning);
  EXPECT_EQ(study::displayHealth(0), Health::kOk);
  EXPECT_EQ(study::displayHealth(1), Health::kWarning);
  EXPECT_STREQ(study::healthName(Health::kWarning), "warning");
}
