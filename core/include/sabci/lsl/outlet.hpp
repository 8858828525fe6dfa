#pragma once
// An LSL outlet spoken natively (liblsl src/tcp_server.cpp, udp_server.cpp): a UDP service
// socket in the port range answering LSL:shortinfo (queries matched against the header) and
// LSL:timedata (time-correction probes: " id t0 t1 t2"), a UDP socket on the multicast port for
// discovery, and a TCP data server answering LSL:shortinfo, LSL:fullinfo and the
// LSL:streamfeed/110 handshake (UID check, 505 for newer protocols, 404 for another UID, the
// byte order the client asks for, then liblsl's two test-pattern samples and the samples).
// The 1.00 feed (Boost portable archives, lsl/portable_archive.hpp) is answered too: to an old
// "LSL:streamfeed" request, or to a 1.10 request from a client of another value size or
// protocol version 100 (liblsl's UseProtocolVersion = 100), as liblsl's server does.
//
// Facing the network (every peer is hostile until it has proven otherwise):
// - every socket binds Config::bindAddress() (127.0.0.1 in machine scope); the multicast
//   listener joins only the groups of the configured scope, on ListenAddress's interface; the
//   addresses bound are named in the log;
// - UDP replies go only to the sender's own address (at the return port its query names, as
//   liblsl's resolvers receive on another socket than they send from), at most kRepliesPerSecond
//   per sender address: a spoofed query cannot aim the outlet at a third host, nor make it a
//   reflector of more than a few kB/s;
// - at most limits::kMaxConsumers TCP sessions at once (more are closed at once and counted);
//   each has its own thread, joined when it ends; a consumer's Max-Buffer-Length is capped by
//   the outlet's own buffer; a consumer that takes no bytes for limits::kSendTimeout is dropped
//   and counted, so it can delay neither push() nor close().
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/lsl/config.hpp"
#include "sabci/lsl/stream_info.hpp"

namespace sabci::lsl {

class Outlet {
 public:
  // Opens the sockets and starts serving; the info's uid, ports, hostname and created_at are
  // filled in. `buffer_s` of samples are kept for each consumer.
  static Result<std::unique_ptr<Outlet>> open(StreamInfo info, Config config = loadConfig(), double buffer_s = 30);
  ~Outlet();
  Outlet(const Outlet&) = delete;
  Outlet& operator=(const Outlet&) = delete;

  // Thread-safe. Timestamp on lslClock() (default: now).
  void push(const std::vector<double>& values, double timestamp = -1);
  void pushString(const std::string& marker, double timestamp = -1);
  void push(Sample s);

  const StreamInfo& info() const { return info_; }
  int consumers() const;
  void close();

  struct Counters {
    std::int64_t refused_connections = 0;  // over kMaxConsumers, or no thread could be started
    std::int64_t dropped_consumers = 0;    // stalled past kSendTimeout
    std::int64_t bad_requests = 0;         // malformed datagrams or handshakes
    std::int64_t rate_limited = 0;         // UDP replies not sent (sender over its budget)
    std::int64_t samples_dropped = 0;      // oldest samples dropped from full consumer queues
  };
  Counters counters() const;
  static constexpr int kRepliesPerSecond = 20;

 private:
  struct Session;
  Outlet() = default;
  void serveUdp();
  void serveTcp();
  void serveClient(std::shared_ptr<Session> s);
  bool replyAllowed(std::uint32_t address, double now);
  void reapFinished();
  std::string shortinfo_, fullinfo_;
  StreamInfo info_;
  Config config_;
  std::size_t max_buffered_ = 1000;
  int udp_service_ = -1, udp_multicast_ = -1, tcp_ = -1;
  std::atomic<bool> stop_{false};
  std::thread udp_thread_, tcp_thread_;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<Session>> sessions_;  // each owns its thread
  Counters counters_;
  std::map<std::uint32_t, std::pair<double, int>> reply_budget_;  // sender -> (second, replies in it)
};

}  // namespace sabci::lsl
