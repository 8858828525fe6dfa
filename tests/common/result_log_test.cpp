#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sabci/common/format.hpp"
#include "sabci/common/log.hpp"
#include "sabci/common/result.hpp"

using namespace sabci;

TEST(Result, HoldsAValueOrAnError) {
  Result<int> good = 3;
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  Result<int> bad = makeError(ErrorCode::kTimeout, "servo 3 did not answer");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kTimeout);
  EXPECT_EQ(bad.valueOr(7), 7);
  Status s;
  EXPECT_TRUE(s.ok());
  Status f = makeError(ErrorCode::kRefused, "e-stop");
  EXPECT_FALSE(f.ok());
  EXPECT_STREQ(toString(f.error().code), "refused");
}

TEST(Log, SinksReceiveRecords) {
  std::vector<log::Record> got;
  const auto level = log::stderrLevel();
  log::setStderrLevel(log::Level::kError);
  const auto id = log::addSink([&](const log::Record& r) { got.push_back(r); });
  log::info("robot", "moved ", 3, " mm");
  log::warn("vision", "marker cyan missing");
  log::removeSink(id);
  log::info("robot", "not seen");
  log::setStderrLevel(level);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].message, "moved 3 mm");
  EXPECT_EQ(got[1].module, "vision");
  EXPECT_NE(log::format(got[1]).find("WARN  vision: marker cyan missing"), std::string::npos);
}

TEST(Format, NumbersAsPeopleWriteThem) {
  EXPECT_EQ(sabci::decimal(256.0), "256");
  EXPECT_EQ(sabci::decimal(582.0), "582");
  EXPECT_EQ(sabci::decimal(0.5), "0.5");
  EXPECT_EQ(sabci::decimal(-12.25), "-12.25");
  EXPECT_EQ(sabci::decimal(1.0 / 3.0), "0.333");
  EXPECT_EQ(sabci::decimal(1.0 / 3.0, 1), "0.3");
  EXPECT_EQ(sabci::decimal(-0.0001), "0");  // no "-0"
  EXPECT_EQ(sabci::decimal(1e-9, 3), "0");
  EXPECT_EQ(sabci::decimal(std::nan("")), "NaN");
  EXPECT_EQ(sabci::decimal(std::numeric_limits<double>::infinity()), "inf");
}
