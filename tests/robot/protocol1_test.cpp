// Dynamixel Protocol 1.0 codec against the ROBOTIS e-manual's published packets.
#include <gtest/gtest.h>

#include "sabci/robot/protocol1.hpp"

using namespace sabci::robot::protocol1;
using B = Bytes;

TEST(Protocol1, GoldenPacketsOfTheEManual) {
  EXPECT_EQ(ping(1), (B{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));                      // PING ID 1
  EXPECT_EQ(status(1, 0), (B{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}));                  // its status reply
  EXPECT_EQ(read(1, 0x2B, 1), (B{0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC}));  // read temperature
  const std::uint8_t temp[] = {0x20};
  EXPECT_EQ(status(1, 0, temp), (B{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB}));      // 32 °C
}

TEST(Protocol1, SyncWriteByteByByte) {
  // The e-manual's SYNC_WRITE example: goal position and moving speed (address 0x1E, 4 bytes)
  // for IDs 0..3: (0x010, 0x150), (0x220, 0x360), (0x030, 0x170), (0x220, 0x380).
  std::vector<SyncEntry> e;
  const int values[4][2] = {{0x010, 0x150}, {0x220, 0x360}, {0x030, 0x170}, {0x220, 0x380}};
  for (std::uint8_t id = 0; id < 4; ++id) {
    Bytes d;
    putWord(d, values[id][0]);
    putWord(d, values[id][1]);
    e.push_back({id, d});
  }
  const auto p = syncWrite(0x1E, 4, e);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(*p, (B{0xFF, 0xFF, 0xFE, 0x18, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00, 0x50, 0x01, 0x01, 0x20, 0x02,
                   0x60, 0x03, 0x02, 0x30, 0x00, 0x70, 0x01, 0x03, 0x20, 0x02, 0x80, 0x03, 0x12}));
  EXPECT_FALSE(syncWrite(0x1E, 4, {{1, {0x01, 0x02}}}).has_value());  // wrong data length
}

TEST(Protocol1, WriteActionResetRegWrite) {
  const std::uint8_t goal[] = {0x00, 0x02};  // goal position 512
  const Bytes w = write(1, 0x1E, goal);
  EXPECT_EQ(w, (B{0xFF, 0xFF, 0x01, 0x05, 0x03, 0x1E, 0x00, 0x02, 0xD6}));
  EXPECT_EQ(regWrite(1, 0x1E, goal)[4], kRegWrite);
  EXPECT_EQ(action(), (B{0xFF, 0xFF, 0xFE, 0x02, 0x05, 0xFA}));
  EXPECT_EQ(reset(0), (B{0xFF, 0xFF, 0x00, 0x02, 0x06, 0xF7}));
}

TEST(Protocol1, ErrorBitsInWords) {
  EXPECT_EQ(describeErrors(0), "");
  EXPECT_EQ(describeErrors(kOverloadError), "overload");
  EXPECT_EQ(describeErrors(kInputVoltageError | kOverheatingError | kInstructionError),
            "input voltage, overheating, instruction");
  EXPECT_EQ(describeErrors(0x7F), "input voltage, angle limit, overheating, range, checksum, overload, instruction");
}

TEST(PacketParser, SurvivesNoisePartialAndCorruptBytes) {
  PacketParser parser;
  const Bytes good = status(3, 0, std::vector<std::uint8_t>{0x00, 0x02});
  Bytes corrupt = status(4, 0);
  corrupt.back() ^= 0x01;
  Bytes stream{0x00, 0x13, 0xFF, 0x42};         // noise, a lone FF
  stream.insert(stream.end(), corrupt.begin(), corrupt.end());
  stream.push_back(0xFF);                        // FF FF FF: the extra FF is skipped
  stream.insert(stream.end(), good.begin(), good.end());
  // feed in two halves, splitting the good packet
  const std::size_t half = stream.size() - 3;
  parser.feed(std::span(stream).first(half));
  EXPECT_FALSE(parser.next().has_value());  // the good one is partial
  parser.feed(std::span(stream).subspan(half));
  const auto p = parser.next();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->id, 3);
  EXPECT_EQ(p->code, 0);
  EXPECT_EQ(p->params, (Bytes{0x00, 0x02}));
  EXPECT_FALSE(parser.next().has_value());
  EXPECT_EQ(parser.checksumErrors(), 1u);
  EXPECT_GT(parser.discardedBytes(), 3u);
  EXPECT_EQ(parser.packets(), 1u);
}

TEST(PacketParser, RandomGarbageNeverCrashesAndGoodPacketsStillArrive) {
  PacketParser parser;
  std::uint32_t x = 12345;
  int found = 0;
  for (int round = 0; round < 2000; ++round) {
    Bytes junk;
    for (int i = 0; i < 7; ++i) {
      x = x * 1664525u + 1013904223u;
      junk.push_back(static_cast<std::uint8_t>(x >> 24));
    }
    parser.feed(junk);
    while (parser.next()) {
    }
    parser.feed(ping(7));
    while (auto p = parser.next()) found += p->id == 7 && p->code == kPing;
  }
  EXPECT_GT(found, 1900);  // garbage may occasionally swallow the packet that follows it
}
