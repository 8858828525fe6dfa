// LSL on loopback only (127.0.0.1, ResolveScope machine, its own port range): a sabci outlet is
// discovered and pulled by a sabci inlet; the handshake, shortinfo and timedata exchanges are
// checked byte by byte against the formats of liblsl's tcp_server.cpp and udp_server.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "lsl/loopback.hpp"
#include "sabci/lsl/inlet.hpp"
#include "sabci/lsl/outlet.hpp"

using namespace sabci::lsl;

namespace {

Config testConfig() {
  // a port range of our own, machine-local discovery (never leaves the host)
  Config c = parseConfig(
      "[ports]\nMulticastPort = 26571\nBasePort = 26572\nPortRange = 24\n"
      "[multicast]\nResolveScope = machine\n[lab]\nSessionID = sabcitest\n");
  return c;
}

StreamInfo eegInfo(const std::string& name) {
  StreamInfo i;
  i.name = name;
  i.type = "EEG";
  i.channel_count = 19;
  i.format = ChannelFormat::kFloat32;
  i.nominal_srate = 1000;
  i.source_id = "sabci-test-" + name;
  for (int k = 0; k < 19; ++k) i.channel_labels.push_back("ch" + std::to_string(k + 1));
  return i;
}

std::string exchangeTcp(int port, const std::string& request, std::size_t want, double timeout_s = 2.0) {
  const int fd = connectLoopback(port);
  EXPECT_GE(fd, 0);
  ::send(fd, request.data(), request.size(), 0);
  std::string got;
  const double end = lslClock() + timeout_s;
  timeval tv{0, 100000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  while (got.size() < want && lslClock() < end) {
    char buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0) break;
    if (n > 0) got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return got;
}

}  // namespace

TEST(LslStreamInfo, XmlRoundTripAndQueries) {
  StreamInfo i = eegInfo("amp");
  i.uid = "0123-abcd";
  i.hostname = "lab<pc>";
  i.v4data_port = 16573;
  auto back = parseXml(toXml(i, true));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->name, "amp");
  EXPECT_EQ(back->hostname, "lab<pc>");  // escaped on the way
  EXPECT_EQ(back->channel_count, 19);
  EXPECT_EQ(back->format, ChannelFormat::kFloat32);
  EXPECT_EQ(back->nominal_srate, 1000);
  EXPECT_EQ(back->version, 110);
  EXPECT_EQ(back->v4data_port, 16573);
  EXPECT_EQ(back->channel_labels.size(), 19u);
  const std::string xml = toXml(i);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"?>\n<info>\n\t<name>amp</name>\n\t<type>EEG</type>\n", 0), 0u) << xml;
  EXPECT_NE(xml.find("\t<version>1.1000000000000001</version>\n"), std::string::npos);  // liblsl writes 110/100.
  EXPECT_TRUE(matchesQuery(i, ""));
  EXPECT_TRUE(matchesQuery(i, "name='amp'"));
  EXPECT_TRUE(matchesQuery(i, "session_id='default' and (type='EEG' and source_id='sabci-test-amp')"));
  EXPECT_FALSE(matchesQuery(i, "name='other'"));
  EXPECT_FALSE(matchesQuery(i, "starts-with(name,'a')"));  // unsupported XPath matches nothing
  EXPECT_FALSE(parseXml("<info><name>x</name></info>").ok());
  EXPECT_FALSE(parseXml("<info><name>x</name><channel_count>2</channel_count><channel_format>float</channel_format>"
                        "<uid>u</uid></info>")
                   .ok());
}

TEST(LslOutlet, HandshakeShortinfoAndTimedataBytes) {
  const Config c = testConfig();
  StreamInfo i = eegInfo("bytes");
  i.channel_count = 4;
  auto out = Outlet::open(i, c);
  ASSERT_TRUE(out.ok()) << out.error().message;
  const StreamInfo& info = (*out)->info();
  // the feed handshake (tcp_server.cpp): status line, headers, blank line, two test patterns
  const std::string req = "LSL:streamfeed/110 " + info.uid +
                          "\r\nNative-Byte-Order: 1234\r\nEndian-Performance: 0\r\nHas-IEEE754-Floats: 1\r\n"
                          "Supports-Subnormals: 1\r\nValue-Size: 4\r\nProtocol-Version: 110\r\n"
                          "Max-Buffer-Length: 100\r\nMax-Chunk-Length: 0\r\n\r\n";
  const std::string head = "LSL/110 200 OK\r\nUID: " + info.uid +
                           "\r\nByte-Order: 1234\r\nSuppress-Subnormals: 0\r\nData-Protocol-Version: 110\r\n\r\n";
  std::vector<std::uint8_t> patterns;
  encodeSample(ChannelFormat::kFloat32, 4, testPattern(ChannelFormat::kFloat32, 4, 4), patterns);
  encodeSample(ChannelFormat::kFloat32, 4, testPattern(ChannelFormat::kFloat32, 4, 2), patterns);
  const std::string reply = exchangeTcp(info.v4data_port, req, head.size() + patterns.size());
  ASSERT_EQ(reply.size(), head.size() + patterns.size());
  EXPECT_EQ(reply.substr(0, head.size()), head);
  EXPECT_EQ(std::vector<std::uint8_t>(reply.begin() + static_cast<long>(head.size()), reply.end()), patterns);
  // another UID: 404; a newer protocol: 505
  EXPECT_EQ(exchangeTcp(info.v4data_port, "LSL:streamfeed/110 nope\r\n\r\n", 30), "LSL/110 404 Not found\r\n");
  EXPECT_EQ(exchangeTcp(info.v4data_port, "LSL:streamfeed/200 " + info.uid + "\r\n\r\n", 40),
            "LSL/110 505 Version not supported\r\n");
  // LSL:fullinfo over TCP: the header with the channel labels
  const std::string full = exchangeTcp(info.v4data_port, "LSL:fullinfo\r\n", 100000, 0.5);
  EXPECT_NE(full.find("<label>ch4</label>"), std::string::npos);

  // shortinfo and timedata over UDP (udp_server.cpp), to the service port
  const int u = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in me = loopbackAddress(0);
  ASSERT_EQ(::bind(u, reinterpret_cast<sockaddr*>(&me), sizeof me), 0);
  socklen_t ml = sizeof me;
  ::getsockname(u, reinterpret_cast<sockaddr*>(&me), &ml);
  const sockaddr_in to = loopbackAddress(info.v4service_port);
  timeval tv{1, 0};
  ::setsockopt(u, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const std::string q = "LSL:shortinfo\r\nname='bytes'\r\n" + std::to_string(ntohs(me.sin_port)) + " 4711\r\n";
  ::sendto(u, q.data(), q.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  char buf[65536];
  ssize_t n = ::recv(u, buf, sizeof buf, 0);
  ASSERT_GT(n, 0);
  const std::string short_reply(buf, static_cast<std::size_t>(n));
  EXPECT_EQ(short_reply.rfind("4711\r\n<?xml version=\"1.0\"?>\n<info>", 0), 0u) << short_reply.substr(0, 60);
  const std::string td = "LSL:timedata\r\n7 123.5\r\n";
  ::sendto(u, td.data(), td.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  n = ::recv(u, buf, sizeof buf, 0);
  ASSERT_GT(n, 0);
  std::istringstream tr(std::string(buf, static_cast<std::size_t>(n)));
  EXPECT_EQ(buf[0], ' ');
  long long id = 0;
  double t0 = 0, t1 = 0, t2 = 0;
  ASSERT_TRUE(tr >> id >> t0 >> t1 >> t2);
  EXPECT_EQ(id, 7);
  EXPECT_EQ(t0, 123.5);
  EXPECT_LE(t1, t2);
  ::close(u);
}

TEST(LslLoopback, AMinuteOf19ChannelsAt1000HzWithoutLossAndAStreamThatReturns) {
  const Config c = testConfig();
  auto out = Outlet::open(eegInfo("sabci-sim-eeg"), c);
  ASSERT_TRUE(out.ok()) << out.error().message;
  const auto found = resolve("name='sabci-sim-eeg'", 2.0, c, 1);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].uid, (*out)->info().uid);
  EXPECT_EQ(found[0].from_address, "127.0.0.1");
  auto in = Inlet::open(found[0], c);
  ASSERT_TRUE(in.ok()) << in.error().message;
  for (int i = 0; i < 100 && (*out)->consumers() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ((*out)->consumers(), 1);

  // one minute of 19 channels at 1000 Hz, in real time (blocks of 20 samples every 20 ms, as an
  // amplifier app pushes them), pulled by a reader thread as the session's pump does
  const double t0 = lslClock();
  const int total = 60000;
  std::vector<Sample> got;
  std::thread reader([&] {
    while (static_cast<int>(got.size()) < total && lslClock() - t0 < 90) {
      (*in)->wait(0.1);
      (*in)->pull(got);
    }
  });
  std::vector<double> v(19);
  for (int s = 0; s < total; ++s) {
    for (int k = 0; k < 19; ++k) v[static_cast<std::size_t>(k)] = std::fmod(s * 0.25 + k, 1000.0);
    (*out)->push(v, t0 + s / 1000.0);
    if (s % 20 == 19) {
      const double due = t0 + (s + 1) / 1000.0;
      const double wait = due - lslClock();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
  }
  reader.join();
  ASSERT_EQ(static_cast<int>(got.size()), total);
  EXPECT_EQ((*in)->lostSamples(), 0);
  bool exact = true, monotonic = true;
  for (int s = 0; s < total; ++s) {
    const Sample& g = got[static_cast<std::size_t>(s)];
    exact &= g.values.size() == 19 &&
             g.values[3] == static_cast<double>(static_cast<float>(std::fmod(s * 0.25 + 3, 1000.0)));
    if (s > 0) monotonic &= g.timestamp > got[static_cast<std::size_t>(s - 1)].timestamp;
  }
  EXPECT_TRUE(exact);
  EXPECT_TRUE(monotonic);
  EXPECT_NEAR(got.back().timestamp - got.front().timestamp, 59.999, 1e-6);
  auto corr = (*in)->timeCorrection();
  ASSERT_TRUE(corr.ok()) << corr.error().message;
  EXPECT_LT(std::abs(*corr), 1e-3);  // the same machine, the same clock

  // the stream goes away and comes back (a new outlet of the same name and source)
  (*out)->close();
  out->reset();
  for (int i = 0; i < 100 && (*in)->connected(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE((*in)->connected());
  auto again = Outlet::open(eegInfo("sabci-sim-eeg"), c);
  ASSERT_TRUE(again.ok());
  for (int i = 0; i < 300 && !(*in)->connected(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE((*in)->connected());
  EXPECT_EQ((*in)->reconnects(), 1);
  for (int i = 0; i < 100 && (*again)->consumers() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  (*again)->push(std::vector<double>(19, 5.0));
  ASSERT_TRUE((*in)->wait(2.0));
  std::vector<Sample> more;
  (*in)->pull(more);
  ASSERT_EQ(more.size(), 1u);
  EXPECT_EQ(more[0].values[0], 5.0);
}

TEST(LslLoopback, StringMarkersAndDiscoveryOfSeveralOutlets) {
  const Config c = testConfig();
  StreamInfo m;
  m.name = "sabci-markers";
  m.type = "Markers";
  m.channel_count = 1;
  m.format = ChannelFormat::kString;
  m.source_id = "sabci-markers-test";
  auto markers = Outlet::open(m, c);
  auto eeg = Outlet::open(eegInfo("other-eeg"), c);
  ASSERT_TRUE(markers.ok() && eeg.ok());
  const auto all = resolve("", 1.5, c);
  EXPECT_GE(all.size(), 2u);
  const auto only = resolve("type='Markers'", 1.5, c);
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].name, "sabci-markers");
  auto in = Inlet::open(only[0], c);
  ASSERT_TRUE(in.ok()) << in.error().message;
  for (int i = 0; i < 100 && (*markers)->consumers() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  (*markers)->pushString("stimulus:LHIM");
  (*markers)->pushString(std::string(400, 'y'));
  std::vector<Sample> got;
  for (int i = 0; i < 40 && got.size() < 2; ++i) {
    (*in)->wait(0.1);
    (*in)->pull(got);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].strings, std::vector<std::string>{"stimulus:LHIM"});
  EXPECT_EQ(got[1].strings[0].size(), 400u);
}

TEST(LslResolve, TheQueryDatagramIsLiblslsShortinfoRequest) {
  // Listen where the resolver sends (the last port of the range on 127.0.0.1) and read its query.
  const Config c = testConfig();
  const int u = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in me = loopbackAddress(c.base_port + c.port_range - 1);
  ASSERT_EQ(::bind(u, reinterpret_cast<sockaddr*>(&me), sizeof me), 0);
  std::thread r([&] { (void)resolve("name='nothing-here'", 0.3, c); });
  timeval tv{1, 0};
  ::setsockopt(u, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[2048];
  sockaddr_in from{};
  socklen_t fl = sizeof from;
  const ssize_t n = ::recvfrom(u, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &fl);
  r.join();
  ::close(u);
  ASSERT_GT(n, 0);
  const std::string q(buf, static_cast<std::size_t>(n));
  const std::string head = "LSL:shortinfo\r\nsession_id='sabcitest' and name='nothing-here'\r\n";
  ASSERT_EQ(q.substr(0, head.size()), head);
  // then "<return port> <query id>\r\n", the port being the one it sent from
  std::istringstream tail(q.substr(head.size()));
  int port = 0;
  std::string id;
  ASSERT_TRUE(tail >> port >> id);
  EXPECT_EQ(port, ntohs(from.sin_port));
  EXPECT_EQ(q.substr(q.size() - 2), "\r\n");
  EXPECT_EQ(std::string(inet_ntoa(from.sin_addr)), "127.0.0.1");  // machine scope: never off the host
}
