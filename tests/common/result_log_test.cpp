#include <gtest/gtest.h>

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
