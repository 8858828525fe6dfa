// Issue 16: a hostile LSL peer on loopback. Every defect the review found is a test here that
// failed before its fix: headers that threw across the reader thread, sizes a peer states taken
// as given, connections that each kept a thread, a consumer that stops reading, forged
// timestamps, a scope's sockets. Port range 27072.. of its own, machine scope.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <dirent.h>

#include <cstring>
#include <thread>

#include "lsl/loopback.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/eeg/lsl_source.hpp"
#include "sabci/lsl/feed_handshake.hpp"
#include "sabci/lsl/inlet.hpp"
#include "sabci/lsl/limits.hpp"
#include "sabci/lsl/outlet.hpp"

using namespace sabci;
using namespace sabci::lsl;
using namespace std::chrono_literals;

namespace {

Config hostileConfig() {
  return parseConfig("[ports]\nMulticastPort = 27071\nBasePort = 27072\nPortRange = 24\n"
                     "[multicast]\nResolveScope = machine\n[lab]\nSessionID = sabcihostile\n");
}

std::string info(const std::string& inner) {
  return "<?xml version=\"1.0\"?>\n<info><name>x</name><type>EEG</type>" + inner +
         "<channel_format>float32</channel_format><uid>u1</uid></info>";
}

int threadsOfThisProcess() {
  int n = 0;
  if (DIR* d = ::opendir("/proc/self/task")) {
    while (dirent* e = ::readdir(d)) n += e->d_name[0] != '.';
    ::closedir(d);
  }
  return n;
}

}  // namespace

TEST(LslHostile, CharacterReferencesThatAreNotCodePointsStayText) {
  // these threw std::invalid_argument / std::out_of_range out of parseXml (and out of resolve)
  for (const char* name : {"&#;", "&#99999999999;", "&#x;", "&#xD800;", "&#-5;", "&#x110000;"}) {
    auto i = parseXml(info("<channel_count>1</channel_count>").replace(
        info("").find("<name>x</name>"), 14, std::string("<name>") + name + "</name>"));
    ASSERT_TRUE(i.ok()) << name << ": " << i.error().message;
    EXPECT_EQ(i->name, name);
  }
  auto ok = parseXml(info("<channel_count>1</channel_count>").replace(info("").find("<name>x</name>"), 14,
                                                                    "<name>&#67;&#x33;&#233;</name>"));
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->name, "C3\xC3\xA9");  // é in UTF-8
}

TEST(LslHostile, SizesAPeerStatesAreBounded) {
  auto huge = parseXml(info("<channel_count>2000000000</channel_count>"));
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.error().message.find("channel_count"), std::string::npos) << huge.error().message;
  EXPECT_FALSE(parseXml(info("<channel_count>-1</channel_count>")).ok());
  EXPECT_FALSE(parseXml(info("<channel_count>12abc</channel_count>")).ok());
  EXPECT_FALSE(parseXml(info("<channel_count>1</channel_count><nominal_srate>inf</nominal_srate>")).ok());
  EXPECT_FALSE(parseXml(info("<channel_count>1</channel_count><nominal_srate>1e400</nominal_srate>")).ok());
  EXPECT_FALSE(parseXml(info("<channel_count>1</channel_count><v4data_port>99999999999</v4data_port>")).ok());
  EXPECT_FALSE(parseXml(std::string(limits::kMaxHeaderBytes + 1, ' ') + info("<channel_count>1</channel_count>")).ok());
  // labels: never more than the channels
  auto labels = parseXml(info("<channel_count>2</channel_count><desc><channels><channel><label>a</label></channel>"
                              "<channel><label>b</label></channel><channel><label>c</label></channel></channels></desc>"));
  ASSERT_TRUE(labels.ok());
  EXPECT_EQ(labels->channel_labels.size(), 2u);
  // a string longer than the bound in a sample is a protocol error, not an allocation
  std::vector<std::uint8_t> b{kTagDeduced, 8};
  for (int k = 0; k < 8; ++k) b.push_back(k == 4 ? 0x01 : 0);  // 2^32 bytes claimed
  Sample s;
  auto used = decodeSample(ChannelFormat::kString, 1, b, s);
  ASSERT_FALSE(used.ok());
}

TEST(LslHostile, HandshakeNumbersNeverThrow) {
  // std::stoi on these ended the inlet's reader thread with std::terminate
  for (const char* v : {"", "x", "99999999999999999999", "-"}) {
    auto r = parseFeedReply(std::string("LSL/110 200 OK\r\nByte-Order: ") + v + "\r\nData-Protocol-Version: 110");
    EXPECT_FALSE(r.ok()) << v;
    auto p = parseFeedReply(std::string("LSL/110 200 OK\r\nData-Protocol-Version: ") + v);
    EXPECT_FALSE(p.ok()) << v;
  }
  EXPECT_FALSE(parseFeedReply("LSL/110 200 OK\r\nByte-Order: 1111").ok());
  EXPECT_FALSE(parseFeedReply("HTTP/1.1 200 OK").ok());
  auto good = parseFeedReply("LSL/110 200 OK\r\nUID: u\r\nbyte-order: 4321 ; big\r\nData-Protocol-Version: 110");
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_EQ(good->byte_order, 4321);
  // a request's Max-Buffer-Length is read, in range or not at all
  auto req = parseFeedRequest("LSL:streamfeed/110 u\r\nMax-Buffer-Length: 2000000000000\r\nValue-Size: 4");
  ASSERT_TRUE(req.ok());
  EXPECT_EQ(req->max_buffered, -1);
  EXPECT_EQ(req->value_size, 4);
  EXPECT_FALSE(parseFeedRequest("LSL:streamfeed/9999999999999 u").ok());
}

TEST(LslHostile, ConfigValuesOutOfRangeNameTheirLine) {
  try {
    (void)parseConfig("[ports]\nBasePort = 16572\nPortRange = 2147483647\n");
    FAIL() << "accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "ports.PortRange");
  }
  EXPECT_THROW((void)parseConfig("[ports]\nBasePort = 65000\nPortRange = 1000\n"), LoadError);
  // a resolve queries every port of the range on every peer: 22545 ports took 0.5 s of a fuzzer's
  // run each (and would flood the peers); the range is bounded like the other sizes
  try {
    (void)parseConfig("[ports]\nBasePort = 20000\nPortRange = 22545\n");
    FAIL() << "accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "ports.PortRange");
  }
  EXPECT_EQ(parseConfig("[ports]\nPortRange = 1024\n").port_range, 1024);
  EXPECT_THROW((void)parseConfig("[multicast]\nListenAddress = lab-pc\n"), LoadError);
  EXPECT_THROW((void)parseConfig("[multicast]\nTTLOverride = 256\n"), LoadError);
  // liblsl's keys: the scope's addresses, IPv6 ones skipped; machine scope binds loopback only
  const Config site = parseConfig("[multicast]\nResolveScope = site\nListenAddress = 10.1.2.3\n"
                                  "SiteAddresses = {239.255.172.215, FF05:113D:6FDD:2C17:A643:FFE2:1BD1:3CD2}\n");
  EXPECT_EQ(site.scopeAddresses(), (std::vector<std::string>{"255.255.255.255", "224.0.0.183", "239.255.172.215"}));
  EXPECT_EQ(site.bindAddress(), "10.1.2.3");
  EXPECT_EQ(site.multicastTtl(), 24);
  const Config link = parseConfig("[multicast]\nResolveScope = link\n");
  EXPECT_EQ(link.scopeAddresses(), (std::vector<std::string>{"255.255.255.255", "224.0.0.183"}));
  EXPECT_TRUE(hostileConfig().scopeAddresses().empty());
  EXPECT_EQ(hostileConfig().bindAddress(), "127.0.0.1");
  for (const auto& [host, port] : hostileConfig().queryTargets()) EXPECT_EQ(host, "127.0.0.1");
}

// Thousands of connections opened and reset: each used to keep a thread until close().
TEST(LslHostile, ConnectionsOpenedAndResetLeaveNoThreadsBehind) {
  StreamInfo i;
  i.name = "hostile-threads";
  i.channel_count = 2;
  i.nominal_srate = 100;
  auto out = Outlet::open(i, hostileConfig());
  ASSERT_TRUE(out.ok()) << out.error().message;
  const int before = threadsOfThisProcess();
  int connected = 0;
  for (int k = 0; k < 500; ++k) {
    const int fd = connectLoopback((*out)->info().v4data_port);
    if (fd < 0) continue;
    ++connected;
    if (k % 2) {
      linger l{1, 0};  // reset, not a clean close
      ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    } else {
      ::send(fd, "LSL:streamfeed/110 nope\r\n", 25, MSG_NOSIGNAL);
    }
    ::close(fd);
  }
  EXPECT_GT(connected, 100);
  // at most kMaxConsumers sessions at once, each joined when it ends
  EXPECT_LE(threadsOfThisProcess(), before + limits::kMaxConsumers);
  for (int k = 0; k < 100 && (*out)->consumers() > 0; ++k) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(2500ms);  // the handshake deadline of any still waiting
  const int fd = connectLoopback((*out)->info().v4data_port);  // and it still serves
  ASSERT_GE(fd, 0);
  ::close(fd);
  EXPECT_LE(threadsOfThisProcess(), before + 2);
  (*out)->close();
}

// A consumer that completes the handshake and stops reading: its queue is bounded by the
// outlet's buffer whatever Max-Buffer-Length it asked for, it is dropped once its socket takes
// nothing for kSendTimeout, and close() does not wait for it.
TEST(LslHostile, AConsumerThatStopsReadingIsDroppedAndCannotDelayClose) {
  StreamInfo i;
  i.name = "hostile-stall";
  i.channel_count = 64;
  i.nominal_srate = 1000;
  auto out = Outlet::open(i, hostileConfig(), 2.0);  // 2 s kept per consumer
  ASSERT_TRUE(out.ok());
  const int fd = connectLoopback((*out)->info().v4data_port);
  ASSERT_GE(fd, 0);
  int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  const std::string req = "LSL:streamfeed/110 " + (*out)->info().uid +
                          "\r\nMax-Buffer-Length: 2000000000\r\nValue-Size: 4\r\nData-Protocol-Version: 110\r\n\r\n";
  ::send(fd, req.data(), req.size(), 0);
  for (int k = 0; k < 100 && (*out)->consumers() == 0; ++k) std::this_thread::sleep_for(10ms);
  ASSERT_EQ((*out)->consumers(), 1);
  std::vector<double> v(64, 1.0);
  for (int round = 0; round < 150 && (*out)->counters().dropped_consumers == 0; ++round) {
    for (int k = 0; k < 5000; ++k) (*out)->push(v);
    std::this_thread::sleep_for(100ms);
  }
  const auto c = (*out)->counters();
  EXPECT_EQ(c.dropped_consumers, 1);
  EXPECT_GT(c.samples_dropped, 0);  // the queue held at most the outlet's 2000 samples
  EXPECT_EQ((*out)->consumers(), 0);
  (*out)->close();
  ::close(fd);
}

// Queries answered at most kRepliesPerSecond a second per sender: no reflector.
TEST(LslHostile, QueriesAreAnsweredOnlyToTheSenderAndRateLimited) {
  StreamInfo i;
  i.name = "hostile-udp";
  i.channel_count = 1;
  auto out = Outlet::open(i, hostileConfig());
  ASSERT_TRUE(out.ok());
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in me = loopbackAddress(0);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&me), sizeof me), 0);
  socklen_t len = sizeof me;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&me), &len);
  const std::string q = "LSL:shortinfo\r\nname='hostile-udp'\r\n" + std::to_string(ntohs(me.sin_port)) + " 77\r\n";
  sockaddr_in to = loopbackAddress((*out)->info().v4service_port);
  for (int k = 0; k < 200; ++k) ::sendto(s, q.data(), q.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  // malformed datagrams are counted and answered with nothing
  for (const char* bad : {"LSL:shortinfo\r\nname='x'\r\n99999999 1\r\n", "LSL:timedata\r\nnan nan\r\n", "garbage"})
    ::sendto(s, bad, std::strlen(bad), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  timeval tv{0, 300000};
  ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  int replies = 0;
  char buf[4096];
  while (::recv(s, buf, sizeof buf, 0) > 0) ++replies;
  ::close(s);
  EXPECT_GE(replies, 1);
  EXPECT_LE(replies, 2 * Outlet::kRepliesPerSecond);  // within the budget of at most two seconds
  EXPECT_GE((*out)->counters().rate_limited, 200 - 2 * Outlet::kRepliesPerSecond);
  EXPECT_GE((*out)->counters().bad_requests, 3);
}

// Timestamps that jump 100 s a sample: 200 samples became 2 million zeros (151 MB) in one read.
// Now gaps are filled only as far as real time admits, and recorded as eeg_gap incidents.
TEST(LslHostile, ForgedTimestampJumpsCannotRunAheadOfRealTime) {
  StreamInfo i;
  i.name = "hostile-gaps";
  i.type = "EEG";
  i.channel_count = 4;
  i.nominal_srate = 1000;
  i.source_id = "hostile-gaps";
  auto out = Outlet::open(i, hostileConfig());
  ASSERT_TRUE(out.ok());
  auto src = eeg::LslSource::open("hostile-gaps", 3.0, hostileConfig());
  ASSERT_TRUE(src.ok()) << src.error().message;
  const double started = lslClock();
  ASSERT_TRUE((*src)->start(sabci::time::Nanos(0)).ok());
  for (int k = 0; k < 100 && (*out)->consumers() == 0; ++k) std::this_thread::sleep_for(10ms);
  for (int k = 0; k < 200; ++k) (*out)->push(std::vector<double>(4, k), 1000.0 + 100.0 * k);
  std::this_thread::sleep_for(300ms);
  eeg::EegChunk chunk;
  auto n = (*src)->read(sabci::time::Nanos(0), chunk);
  const double elapsed = lslClock() - started;
  ASSERT_TRUE(n.ok());
  EXPECT_GE(*n, 200u);  // every real sample is there
  EXPECT_LE(static_cast<double>(*n), (elapsed + eeg::LslSource::kSlack_s) * 1000 + 200);
  const auto incidents = (*src)->takeIncidents();
  ASSERT_FALSE(incidents.empty());
  EXPECT_EQ(incidents.front().label, "eeg_gap");
  (*src)->stop();
  (*out)->close();
}
