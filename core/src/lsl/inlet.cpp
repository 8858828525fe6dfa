#include "sabci/lsl/inlet.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <map>
#include <random>
#include <sstream>

#include "common/parse_number.hpp"
#include "net.hpp"
#include "sabci/lsl/feed_handshake.hpp"
#include "sabci/lsl/limits.hpp"
#include "sabci/common/log.hpp"
#include "text.hpp"

namespace sabci::lsl {

using text::trim;

namespace {

std::string quoteValue(const std::string& v) { return "'" + v + "'"; }

}  // namespace

std::string queryFor(const std::string& spec) {
  if (spec.find('=') == std::string::npos) return "name=" + quoteValue(spec);
  std::string q;
  std::stringstream ss(spec);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto eq = part.find('=');
    if (eq == std::string::npos) continue;
    std::string v = trim(part.substr(eq + 1));
    if (!v.empty() && v.front() != '\'') v = quoteValue(v);
    q += (q.empty() ? "" : " and ") + trim(part.substr(0, eq)) + "=" + v;
  }
  return q;
}

std::vector<StreamInfo> resolve(const std::string& query, double timeout_s, const Config& config,
                                std::size_t stop_after) {
  std::vector<StreamInfo> found;
  net::Fd sock(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (!sock.ok()) return found;
  const int one = 1;
  const auto targets = config.queryTargets();
  for (const auto& [host, port] : targets)  // broadcast only when the scope's addresses include it
    if (host == "255.255.255.255") ::setsockopt(sock.get(), SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  const int ttl = config.multicastTtl();
  ::setsockopt(sock.get(), IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  sockaddr_in me = net::address(config.bindAddress(), 0);
  if (::bind(sock.get(), reinterpret_cast<sockaddr*>(&me), sizeof me) != 0) return found;
  const int return_port = net::portOf(sock.get());
  std::mt19937_64 g(static_cast<std::uint64_t>(lslClock() * 1e6));
  const std::string id = std::to_string(g() % 1000000000);
  const std::string full_query = "session_id='" + config.session_id + "'" + (query.empty() ? "" : " and " + query);
  const std::string msg = "LSL:shortinfo\r\n" + full_query + "\r\n" + std::to_string(return_port) + " " + id + "\r\n";
  std::map<std::string, StreamInfo> by_uid;
  const double end = lslClock() + timeout_s;
  double next_wave = 0;
  while (lslClock() < end) {
    if (lslClock() >= next_wave) {  // repeat the query every 0.5 s (UDP may drop it)
      for (const auto& [host, port] : targets) {
        sockaddr_in to = net::address(host, port);
        ::sendto(sock.get(), msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
      }
      next_wave = lslClock() + 0.5;
    }
    if (!net::readable(sock.get(), 50)) continue;
    char buf[65536];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(sock.get(), buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) continue;
    const std::string reply(buf, static_cast<std::size_t>(n));
    const auto eol = reply.find("\r\n");
    if (eol == std::string::npos || trim(reply.substr(0, eol)) != id) continue;  // not an answer to us
    auto info = parseXml(reply.substr(eol + 2));
    if (!info) {
      log::warn("lsl", "a malformed stream header from ", net::hostOf(from), ": ", info.error().message);
      continue;
    }
    info->from_address = net::hostOf(from);
    by_uid[info->uid] = *info;
    if (stop_after && by_uid.size() >= stop_after) break;
    if (by_uid.size() >= 1024) break;  // however many hosts answer
  }
  for (auto& [uid, info] : by_uid) found.push_back(info);
  return found;
}

Result<StreamInfo> fetchFullInfo(const StreamInfo& info, double timeout_s) {
  const std::string host = !info.from_address.empty() ? info.from_address : "127.0.0.1";
  net::Fd fd(::socket(AF_INET, SOCK_STREAM, 0));
  sockaddr_in a = net::address(host, info.v4data_port);
  if (!fd.ok() || ::connect(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return makeError(ErrorCode::kIo, "LSL: cannot connect to " + info.name);
  const std::string req = "LSL:fullinfo\r\n";
  net::sendAll(fd.get(), req.data(), req.size());
  std::string xml;
  const double end = lslClock() + timeout_s;
  while (lslClock() < end && xml.find("</info>") == std::string::npos) {
    if (xml.size() > limits::kMaxHeaderBytes)
      return makeError(ErrorCode::kProtocol, "LSL: " + info.name + ": full header longer than " +
                                                 std::to_string(limits::kMaxHeaderBytes) + " bytes");
    if (!net::readable(fd.get(), 100)) continue;
    char buf[8192];
    const ssize_t n = ::recv(fd.get(), buf, sizeof buf, 0);
    if (n <= 0) break;
    xml.append(buf, static_cast<std::size_t>(n));
  }
  auto full = parseXml(xml);
  if (!full) return full.error();
  full->from_address = info.from_address;
  return full;
}

Result<std::unique_ptr<Inlet>> Inlet::open(const StreamInfo& info, const Config& config, std::size_t max_buffered) {
  std::unique_ptr<Inlet> in(new Inlet());
  in->config_ = config;
  in->info_ = info;
  in->max_buffered_ = max_buffered;
  if (info.channel_count < 0 || info.channel_count > limits::kMaxChannels)
    return makeError(ErrorCode::kBadInput, "LSL: " + info.name + " states " + std::to_string(info.channel_count) +
                                               " channels (at most " + std::to_string(limits::kMaxChannels) + ")");
  if (auto s = in->connect(info); !s) return s.error();
  in->thread_ = std::thread([p = in.get()] { p->run(); });
  in->probe_thread_ = std::thread([p = in.get()] { p->probeLoop(); });
  return in;
}

Inlet::~Inlet() { close(); }

void Inlet::close() {
  {
    std::lock_guard lock(probe_mutex_);
    stop_ = true;
  }
  probe_wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (probe_thread_.joinable()) probe_thread_.join();
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
}

StreamInfo Inlet::info() const {
  std::lock_guard lock(info_mutex_);
  return info_;
}

void Inlet::probeLoop() {
  for (;;) {
    {
      std::unique_lock lock(probe_mutex_);
      if (stop_.load()) return;
    }
    if (connected_.load()) {
      if (auto c = timeCorrection(1.0); c) {
        correction_ = *c;
        correction_known_ = true;
      }
    }
    std::unique_lock lock(probe_mutex_);
    probe_wake_.wait_for(lock, std::chrono::duration<double>(correction_known_ ? kProbeInterval_s : 0.5),
                         [&] { return stop_.load(); });
    if (stop_.load()) return;
  }
}

Status Inlet::connect(const StreamInfo& target) {
  const std::string host = !target.from_address.empty() ? target.from_address
                           : !target.v4address.empty()  ? target.v4address
                                                        : "127.0.0.1";
  net::Fd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  sockaddr_in a = net::address(host, target.v4data_port);
  if (!fd.ok() || ::connect(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return makeError(ErrorCode::kIo, "LSL: cannot connect to " + target.name + " at " + host + ":" +
                                         std::to_string(target.v4data_port) + ": " + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  std::ostringstream req;
  req << "LSL:streamfeed/110 " << target.uid << "\r\nNative-Byte-Order: 1234\r\nEndian-Performance: 0\r\n"
      << "Has-IEEE754-Floats: 1\r\nSupports-Subnormals: 1\r\nValue-Size: " << formatBytes(target.format)
      << "\r\nData-Protocol-Version: 110\r\nMax-Buffer-Length: " << max_buffered_ << "\r\nMax-Chunk-Length: 0\r\n"
      << "Hostname: " << target.hostname << "\r\nSource-Id: " << target.source_id
      << "\r\nSession-Id: " << target.session_id << "\r\n\r\n";
  const std::string r = req.str();
  if (!net::sendAll(fd.get(), r.data(), r.size())) return makeError(ErrorCode::kIo, "LSL: handshake send failed");
  // status line, headers, blank line; then the two test patterns
  std::string buf;
  const double until = lslClock() + 3.0;
  while (buf.find("\r\n\r\n") == std::string::npos) {
    if (lslClock() > until) return makeError(ErrorCode::kTimeout, "LSL: no handshake reply from " + target.name);
    if (!net::readable(fd.get(), 100)) continue;
    char tmp[4096];
    const ssize_t n = ::recv(fd.get(), tmp, sizeof tmp, 0);
    if (n <= 0) return makeError(ErrorCode::kIo, "LSL: " + target.name + " closed the feed during the handshake");
    buf.append(tmp, static_cast<std::size_t>(n));
    if (buf.size() > limits::kMaxHandshakeBytes && buf.find("\r\n\r\n") == std::string::npos)
      return makeError(ErrorCode::kProtocol, "LSL: " + target.name + ": handshake reply longer than " +
                                                 std::to_string(limits::kMaxHandshakeBytes) + " bytes");
  }
  const auto head_end = buf.find("\r\n\r\n");
  const auto reply = parseFeedReply(buf.substr(0, head_end));
  if (!reply) return makeError(ErrorCode::kProtocol, "LSL: " + target.name + ": " + reply.error().message);
  if (reply->status != 200)
    return makeError(ErrorCode::kProtocol, "LSL: " + target.name + " refused the feed: " + reply->status_line);
  if (reply->version < 110) return makeError(ErrorCode::kProtocol, "LSL: " + target.name + " offers only the 1.00 feed");
  reverse_ = reply->byte_order != 1234;
  std::vector<std::uint8_t> data(buf.begin() + static_cast<std::ptrdiff_t>(head_end + 4), buf.end());
  const auto n = static_cast<std::size_t>(target.channel_count);
  for (int offset : {4, 2}) {
    Sample got;
    for (;;) {
      auto used = decodeSample(target.format, n, data, got, reverse_);
      if (!used) return used.error();
      if (*used > 0) {
        data.erase(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(*used));
        break;
      }
      if (lslClock() > until || !net::readable(fd.get(), 200)) {
        if (lslClock() > until) return makeError(ErrorCode::kTimeout, "LSL: test pattern did not arrive");
        continue;
      }
      char tmp[4096];
      const ssize_t k = ::recv(fd.get(), tmp, sizeof tmp, 0);
      if (k <= 0) return makeError(ErrorCode::kIo, "LSL: feed closed before the test patterns");
      data.insert(data.end(), tmp, tmp + k);
      if (data.size() > limits::kMaxSampleBytes)
        return makeError(ErrorCode::kProtocol, "LSL: " + target.name + ": a test-pattern sample longer than " +
                                                   std::to_string(limits::kMaxSampleBytes) + " bytes");
    }
    if (!(got == testPattern(target.format, n, offset)))
      return makeError(ErrorCode::kProtocol, "LSL: " + target.name + ": the test-pattern sample " +
                                                 std::to_string(offset == 4 ? 1 : 2) + " is wrong");
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd.release();
  pending_ = std::move(data);
  {
    std::lock_guard lock(info_mutex_);
    info_ = target;
  }
  connected_ = true;
  return {};
}

void Inlet::run() {
  // nothing a peer sends may end the process: whatever escapes ends this stream, logged
  try {
    readLoop();
  } catch (const std::exception& e) {
    log::error("lsl", "inlet reader stopped: ", e.what());
    connected_ = false;
  }
}

void Inlet::readLoop() {
  const StreamInfo first = info();
  const auto n = static_cast<std::size_t>(first.channel_count);
  std::vector<std::uint8_t> tmp(1 << 16);
  double last_timestamp = -1;
  while (!stop_.load()) {
    if (!connected_.load()) {
      if (fd_ >= 0) ::close(fd_), fd_ = -1;
      pending_.clear();
      // recovery: the same stream (name and source id), possibly a new instance
      std::string q = "name='" + first.name + "'";
      if (!first.source_id.empty()) q += " and source_id='" + first.source_id + "'";
      auto found = resolve(q, 0.5, config_, 1);
      // the same stream again: its shape must not change under the samples already read
      if (!found.empty() && found.front().channel_count == first.channel_count &&
          found.front().format == first.format && connect(found.front())) {
        ++reconnects_;
        log::info("lsl", "stream ", first.name, " is back");
      }
      continue;
    }
    // decode what is pending
    Sample s;
    std::size_t at = 0;
    std::vector<Sample> got;
    for (;;) {
      auto used = decodeSample(first.format, n, std::span<const std::uint8_t>(pending_).subspan(at), s, reverse_);
      if (!used) {
        log::warn("lsl", first.name, ": ", used.error().message, "; reconnecting");
        ++protocol_errors_;
        connected_ = false;
        break;
      }
      if (*used == 0) break;
      at += *used;
      if (!std::isfinite(s.timestamp)) s.timestamp = kDeducedTimestamp;  // a NaN/inf time is no time
      if (s.timestamp == kDeducedTimestamp && last_timestamp >= 0 && first.nominal_srate > 0)
        s.timestamp = last_timestamp + 1.0 / first.nominal_srate;
      last_timestamp = s.timestamp;
      got.push_back(s);
    }
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(at));
    if (!got.empty()) {
      std::lock_guard lock(mutex_);
      for (auto& g : got) {
        if (queue_.size() >= max_buffered_) {
          queue_.pop_front();
          ++lost_;
        }
        queue_.push_back(std::move(g));
      }
      arrived_.notify_all();
    }
    if (!connected_.load()) continue;
    if (pending_.size() > limits::kMaxSampleBytes) {
      log::warn("lsl", first.name, ": a sample longer than ", limits::kMaxSampleBytes, " bytes; reconnecting");
      ++protocol_errors_;
      connected_ = false;
      continue;
    }
    if (!net::readable(fd_, 100)) continue;
    const ssize_t k = ::recv(fd_, tmp.data(), tmp.size(), 0);
    if (k <= 0) {
      log::warn("lsl", "stream ", first.name, " went away; waiting for it to come back");
      ::close(fd_);
      fd_ = -1;
      pending_.clear();
      connected_ = false;
      continue;
    }
    pending_.insert(pending_.end(), tmp.begin(), tmp.begin() + k);
  }
}

std::size_t Inlet::pull(std::vector<Sample>& out, std::size_t max) {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  while (!queue_.empty() && n < max) {
    out.push_back(std::move(queue_.front()));
    queue_.pop_front();
    ++n;
  }
  return n;
}

bool Inlet::wait(double timeout_s) {
  std::unique_lock lock(mutex_);
  return arrived_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !queue_.empty(); });
}

Result<double> Inlet::timeCorrection(double timeout_s) {
  const StreamInfo target = info();
  net::Fd sock(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  sockaddr_in me = net::address(config_.bindAddress(), 0);
  if (!sock.ok() || ::bind(sock.get(), reinterpret_cast<sockaddr*>(&me), sizeof me) != 0)
    return makeError(ErrorCode::kIo, "LSL: no UDP socket for time probes");
  const std::string host = !target.from_address.empty() ? target.from_address : "127.0.0.1";
  sockaddr_in to = net::address(host, target.v4service_port);
  // only the outlet's service socket may answer (connect() filters every other sender)
  if (::connect(sock.get(), reinterpret_cast<sockaddr*>(&to), sizeof to) != 0)
    return makeError(ErrorCode::kIo, "LSL: cannot reach " + target.name + "'s service port");
  double best_rtt = INFINITY, best_offset = 0;
  const double end = lslClock() + timeout_s;
  for (int probe = 0; probe < 8 && lslClock() < end; ++probe) {
    const double t0 = lslClock();
    std::ostringstream m;
    m.precision(16);
    m << "LSL:timedata\r\n" << probe << " " << t0 << "\r\n";
    const std::string msg = m.str();
    ::send(sock.get(), msg.data(), msg.size(), 0);
    while (lslClock() < end && net::readable(sock.get(), 64)) {
      char buf[512];
      const ssize_t n = ::recv(sock.get(), buf, sizeof buf - 1, 0);
      const double t3 = lslClock();
      if (n <= 0) break;
      std::istringstream r(std::string(buf, static_cast<std::size_t>(n)));
      long long id = -1;
      double rt0 = 0, t1 = 0, t2 = 0;
      // the echoed send time is read past and not trusted: our own t0 is used
      if (!(r >> id >> rt0 >> t1 >> t2) || !std::isfinite(t1) || !std::isfinite(t2)) continue;
      if (id != probe) continue;  // a late answer to an earlier probe
      const double rtt = (t3 - t0) - (t2 - t1);
      const double offset = ((t1 - t0) + (t2 - t3)) / 2.0;  // remote minus local
      if (rtt < best_rtt) best_rtt = rtt, best_offset = offset;
      break;
    }
  }
  if (!std::isfinite(best_rtt)) return makeError(ErrorCode::kTimeout, "LSL: no time-probe reply from " + target.name);
  return -best_offset;
}

}  // namespace sabci::lsl
