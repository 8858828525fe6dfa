#pragma once
// Resolving LSL streams (liblsl src/resolve_attempt_udp.cpp: "LSL:shortinfo\r\n<query>\r\n
// <return port> <query id>\r\n" to every target of the scope, replies "<query id>\r\n<info>"),
// and an inlet: the LSL:streamfeed/110 handshake (the two test-pattern samples checked), a
// reader thread, time correction by LSL:timedata probes (the offset of the probe with the
// smallest round trip, as liblsl's time_receiver), and recovery: when the feed breaks, the
// stream is resolved again by its name and source id and the feed resumes; the samples missed
// meanwhile are counted as a gap.
//
// The reader thread never lets an exception out; everything a peer states is bounded
// (limits.hpp): a header, handshake or sample beyond the bounds ends that connection with the
// reason logged and counted. Time probes run on their own thread (every kProbeInterval_s) and
// accept replies only from the outlet's own address and service port, so neither an unanswered
// probe nor a forged reply reaches the thread that reads the samples or the session's.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/lsl/config.hpp"
#include "sabci/lsl/stream_info.hpp"

namespace sabci::lsl {

// Every stream answering `query` within `timeout_s` (duplicates by uid removed).
std::vector<StreamInfo> resolve(const std::string& query, double timeout_s, const Config& config = loadConfig(),
                                std::size_t stop_after = 0);
// The full header (LSL:fullinfo over TCP), with the channel labels of <desc>.
Result<StreamInfo> fetchFullInfo(const StreamInfo& info, double timeout_s = 2.0);
// "name='X'" etc. for the CLI and rig files: NAME, or name=..., type=..., source_id=...
std::string queryFor(const std::string& spec);

class Inlet {
 public:
  // Connects and checks the test patterns; kNotFound/kIo/kProtocol with the reason.
  static Result<std::unique_ptr<Inlet>> open(const StreamInfo& info, const Config& config = loadConfig(),
                                             std::size_t max_buffered = 600000);
  ~Inlet();
  Inlet(const Inlet&) = delete;
  Inlet& operator=(const Inlet&) = delete;

  // Moves the samples received so far into `out` (timestamps on the outlet's clock).
  std::size_t pull(std::vector<Sample>& out, std::size_t max = SIZE_MAX);
  // Waits up to timeout_s for at least one sample.
  bool wait(double timeout_s);
  // Remote -> local clock: add to the outlet's timestamps (8 probes, smallest round trip).
  // Blocks up to timeout_s: for the CLI and tests; a session reads lastTimeCorrection().
  Result<double> timeCorrection(double timeout_s = 2.0);
  // The newest correction the probe thread measured (0 until the first; never blocks).
  double lastTimeCorrection() const { return correction_.load(); }
  bool timeCorrectionKnown() const { return correction_known_.load(); }  // a probe has answered
  static constexpr double kProbeInterval_s = 5.0;
  StreamInfo info() const;  // the stream connected to (a copy: the reader thread may reconnect)
  bool connected() const { return connected_.load(); }
  int reconnects() const { return reconnects_.load(); }
  std::int64_t lostSamples() const { return lost_.load(); }  // dropped for a full buffer
  std::int64_t protocolErrors() const { return protocol_errors_.load(); }  // connections ended for bad bytes
  void close();

 private:
  Inlet() = default;
  Status connect(const StreamInfo& target);
  void run();
  void readLoop();
  void probeLoop();
  mutable std::mutex info_mutex_;
  StreamInfo info_;
  Config config_;
  std::size_t max_buffered_ = 0;
  int fd_ = -1;
  bool reverse_ = false;
  std::vector<std::uint8_t> pending_;  // bytes read but not yet a whole sample
  std::atomic<bool> stop_{false}, connected_{false};
  std::atomic<int> reconnects_{0};
  std::atomic<std::int64_t> lost_{0}, protocol_errors_{0};
  std::atomic<double> correction_{0.0};
  std::atomic<bool> correction_known_{false};
  std::mutex probe_mutex_;
  std::condition_variable probe_wake_;
  std::thread probe_thread_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Sample> queue_;
  std::thread thread_;
};

}  // namespace sabci::lsl
