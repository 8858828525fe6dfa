// LSL's 1.00 feed, byte by byte, as liblsl's portable_oarchive.hpp / slimarchive.hpp write it:
// integers as a signed byte count and that many little-endian bytes (hand-computed below), floats
// as their bit patterns, strings as a length and bytes, two class-information bytes before the
// first sample; and an outlet answering an old "LSL:streamfeed" request with it.
#include "sabci/lsl/portable_archive.hpp"

#include <gtest/gtest.h>

#include "lsl/loopback.hpp"
#include "sabci/lsl/outlet.hpp"

using namespace sabci::lsl;
using Bytes = std::vector<std::uint8_t>;

TEST(LslPortableArchive, IntegersFloatsStringsAndTheHeader) {
  Bytes b;
  archive::header(b);
  EXPECT_EQ(b, (Bytes{0x7f, 0x01, 0x09}));  // magic 127 = 'e'|'o'|'s', version 9
  auto enc = [](std::int64_t v) {
    Bytes o;
    archive::integer(o, v);
    return o;
  };
  EXPECT_EQ(enc(0), (Bytes{0x00}));
  EXPECT_EQ(enc(261), (Bytes{0x02, 0x05, 0x01}));
  EXPECT_EQ(enc(-262), (Bytes{0xfe, 0xfa, 0xfe}));  // -262 = 0x..FEFA: two bytes, size -2
  EXPECT_EQ(enc(65541), (Bytes{0x03, 0x05, 0x00, 0x01}));
  EXPECT_EQ(enc(-65542), (Bytes{0xfd, 0xfa, 0xff, 0xfe}));
  EXPECT_EQ(enc(-1), (Bytes{0xff, 0xff}));
  Bytes s;
  archive::string(s, "10");
  EXPECT_EQ(s, (Bytes{0x01, 0x02, '1', '0'}));
  // a float32 test-pattern sample (offset 4): tag 2, the timestamp's bits, each value's bits
  Bytes smp;
  archive::sample(smp, ChannelFormat::kFloat32, 4, testPattern(ChannelFormat::kFloat32, 4, 4), true);
  EXPECT_EQ(smp, (Bytes{0x00, 0x00,                                                     // class information
                        0x01, 0x02,                                                     // tag 2
                        0x08, 0xc9, 0x76, 0xbe, 0x9f, 0x0c, 0x24, 0xfe, 0x40,           // 123456.789
                        0x04, 0x00, 0x00, 0x80, 0x40, 0x04, 0x00, 0x00, 0xa0, 0xc0,     // 4, -5
                        0x04, 0x00, 0x00, 0xc0, 0x40, 0x04, 0x00, 0x00, 0xe0, 0xc0}));  // 6, -7
  archive::Reader r(smp);
  Sample back;
  ASSERT_TRUE(r.sample(ChannelFormat::kFloat32, 4, back, true));
  EXPECT_EQ(back, testPattern(ChannelFormat::kFloat32, 4, 4));
  // every format round-trips
  for (auto f : {ChannelFormat::kDouble64, ChannelFormat::kInt32, ChannelFormat::kInt16, ChannelFormat::kInt8,
                 ChannelFormat::kString, ChannelFormat::kInt64}) {
    Bytes o;
    archive::sample(o, f, 5, testPattern(f, 5, 2), false);
    archive::Reader rr(o);
    Sample got;
    ASSERT_TRUE(rr.sample(f, 5, got, false)) << formatName(f);
    EXPECT_EQ(got, testPattern(f, 5, 2)) << formatName(f);
    EXPECT_EQ(rr.used(), o.size());
  }
}

TEST(LslPortableArchive, AnOutletAnswersTheOldStreamfeedRequest) {
  const Config c = parseConfig(
      "[ports]\nMulticastPort = 26871\nBasePort = 26872\nPortRange = 16\n"
      "[multicast]\nResolveScope = machine\n");
  StreamInfo i;
  i.name = "old-client";
  i.type = "EEG";
  i.channel_count = 4;
  i.nominal_srate = 100;
  auto out = Outlet::open(i, c);
  ASSERT_TRUE(out.ok()) << out.error().message;
  const int fd = connectLoopback((*out)->info().v4data_port);
  ASSERT_GE(fd, 0);
  const std::string req = "LSL:streamfeed\r\n100 0\r\n";
  ::send(fd, req.data(), req.size(), 0);
  timeval tv{0, 200000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  Bytes got;
  bool pushed = false;
  for (int k = 0; k < 30; ++k) {
    std::uint8_t buf[8192];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n > 0) got.insert(got.end(), buf, buf + n);
    if (!pushed && got.size() > 40) {
      (*out)->push({1.0, -2.0, 0.5, 0.0}, 42.0);
      pushed = true;
    }
  }
  ::close(fd);
  archive::Reader r(got);
  ASSERT_TRUE(r.header());
  std::string shortinfo;
  ASSERT_TRUE(r.string(shortinfo));
  EXPECT_NE(shortinfo.find("<name>old-client</name>"), std::string::npos);
  Sample s;
  ASSERT_TRUE(r.sample(ChannelFormat::kFloat32, 4, s, true));
  EXPECT_EQ(s, testPattern(ChannelFormat::kFloat32, 4, 4));
  ASSERT_TRUE(r.sample(ChannelFormat::kFloat32, 4, s, false));
  EXPECT_EQ(s, testPattern(ChannelFormat::kFloat32, 4, 2));
  ASSERT_TRUE(r.sample(ChannelFormat::kFloat32, 4, s, false));
  EXPECT_EQ(s.timestamp, 42.0);
  EXPECT_EQ(s.values, (std::vector<double>{1.0, -2.0, 0.5, 0.0}));
  EXPECT_EQ(r.used(), got.size());
}

TEST(LslPortableArchive, A110ClientAskingForProtocol100GetsTheArchive) {
  const Config c = parseConfig(
      "[ports]\nMulticastPort = 26891\nBasePort = 26892\nPortRange = 8\n"
      "[multicast]\nResolveScope = machine\n");
  StreamInfo i;
  i.name = "v100";
  i.channel_count = 2;
  auto out = Outlet::open(i, c);
  ASSERT_TRUE(out.ok());
  const int fd = connectLoopback((*out)->info().v4data_port);
  ASSERT_GE(fd, 0);
  const std::string req =
      "LSL:streamfeed/110 " + (*out)->info().uid + "\r\nProtocol-Version: 100\r\nValue-Size: 4\r\n\r\n";
  ::send(fd, req.data(), req.size(), 0);
  timeval tv{0, 300000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string got;
  for (int k = 0; k < 5 && got.find("\r\n\r\n") == std::string::npos; ++k) {
    char buf[8192];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n > 0) got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  const auto end = got.find("\r\n\r\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(got.substr(0, end).find("Data-Protocol-Version: 100"), std::string::npos) << got.substr(0, end);
  ASSERT_GE(got.size(), end + 7);
  EXPECT_EQ(got.substr(end + 4, 3), std::string("\x7f\x01\x09", 3));
}

// Found by the lsl_archive fuzzer (tests/fuzz/regressions/lsl_archive/string-length-wraps): a
// string length near 2^64 wrapped `at + len` past the end check, and assign() threw
// std::length_error out of the reader (std::terminate on the inlet's thread).
TEST(LslPortableArchive, AStringLengthThatWrapsIsRefused) {
  Bytes b;
  archive::header(b);
  b.push_back(8);  // an 8-byte length: 0xFFFF...F0
  for (int i = 0; i < 8; ++i) b.push_back(i == 0 ? 0xF0 : 0xFF);
  b.insert(b.end(), {'a', 'b', 'c'});
  archive::Reader r(b);
  ASSERT_TRUE(r.header());
  std::string s;
  EXPECT_FALSE(r.string(s));
  // and the longest string a peer may send is bounded
  Bytes big;
  archive::header(big);
  archive::string(big, std::string((1 << 20) + 1, 'x'));
  archive::Reader r2(big);
  ASSERT_TRUE(r2.header());
  EXPECT_FALSE(r2.string(s));
}
