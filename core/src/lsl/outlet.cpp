#include "sabci/lsl/outlet.hpp"

#include <random>
#include <sstream>

#include "common/parse_number.hpp"
#include "net.hpp"
#include "sabci/lsl/feed_handshake.hpp"
#include "sabci/lsl/limits.hpp"
#include "sabci/common/log.hpp"
#include "sabci/lsl/portable_archive.hpp"
#include "text.hpp"

namespace sabci::lsl {

using text::trim;

struct Outlet::Session {
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<Sample> queue;
  std::size_t max = 1000;
  bool closed = false;      // no more samples wanted (ended, dropped, or the outlet closes)
  bool wants_data = false;  // a feed past its handshake
  std::atomic<bool> finished{false};  // the thread has returned and may be joined
  int fd = -1;
  std::thread thread;
};

namespace {

std::string randomUid() {
  std::random_device rd;
  std::mt19937_64 g((static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(lslClock() * 1e9));
  const char* hex = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < 32; ++i) {
    if (i == 8 || i == 12 || i == 16 || i == 20) s += '-';
    s += hex[g() & 15];
  }
  return s;
}

std::string hostname() {
  char buf[256] = {0};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// Binds to the first free port of the range; returns the port or -1.
int bindInRange(int fd, const std::string& host, const Config& c) {
  for (int p = c.base_port; p < c.base_port + c.port_range; ++p) {
    sockaddr_in a = net::address(host, p);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return p;
  }
  return -1;
}

// Reads from fd until `delim` has arrived (or 2 s pass); what was read, delim included.
bool readUntil(int fd, std::string& buf, const std::string& delim) {
  const double until = lslClock() + 2.0;
  while (buf.find(delim) == std::string::npos) {
    if (lslClock() > until || !net::readable(fd, 200)) {
      if (lslClock() > until) return false;
      continue;
    }
    char tmp[4096];
    const ssize_t n = ::recv(fd, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buf.append(tmp, static_cast<std::size_t>(n));
    if (buf.size() > 65536) return false;
  }
  return true;
}

}  // namespace

Result<std::unique_ptr<Outlet>> Outlet::open(StreamInfo info, Config config, double buffer_s) {
  std::unique_ptr<Outlet> o(new Outlet());
  o->config_ = config;
  const std::string bind_host = config.bindAddress();
  // the unicast UDP service socket and the TCP data server, each on a free port of the range
  net::Fd udp(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)), tcp(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!udp.ok() || !tcp.ok())
    return makeError(ErrorCode::kIo, std::string("LSL outlet: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(tcp.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  info.v4service_port = bindInRange(udp.get(), bind_host, config);
  info.v4data_port = bindInRange(tcp.get(), bind_host, config);
  if (info.v4service_port < 0 || info.v4data_port < 0)
    return makeError(ErrorCode::kIo, "LSL outlet: no free port on " + bind_host + " in " +
                                         std::to_string(config.base_port) + ".." +
                                         std::to_string(config.base_port + config.port_range - 1));
  if (::listen(tcp.get(), 16) != 0) return makeError(ErrorCode::kIo, "LSL outlet: listen failed");
  // Discovery on the multicast port (shared with every other outlet of this host). Multicast and
  // broadcast datagrams reach only a socket bound to the wildcard address, so outside machine
  // scope it binds 0.0.0.0 but receives only the groups joined (IP_MULTICAST_ALL off).
  net::Fd mc(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  ::setsockopt(mc.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const std::string mc_host = config.machineOnly() ? "127.0.0.1" : "0.0.0.0";
  sockaddr_in ma = net::address(mc_host, config.multicast_port);
  std::string groups;
  if (::bind(mc.get(), reinterpret_cast<sockaddr*>(&ma), sizeof ma) != 0) {
    log::warn("lsl", "multicast port ", config.multicast_port,
              " not available: discovery through the service port only");
    mc.reset();
  } else if (!config.machineOnly()) {
    const int off = 0;
    ::setsockopt(mc.get(), IPPROTO_IP, IP_MULTICAST_ALL, &off, sizeof off);
    for (const auto& group : config.scopeAddresses()) {
      ip_mreq m{};
      if (::inet_pton(AF_INET, group.c_str(), &m.imr_multiaddr) != 1) continue;
      if ((ntohl(m.imr_multiaddr.s_addr) >> 28) != 0xE) continue;  // broadcast needs no membership
      m.imr_interface = net::address(bind_host, 0).sin_addr;      // ListenAddress's interface, or any
      if (::setsockopt(mc.get(), IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) == 0) groups += " " + group;
    }
  }
  info.uid = randomUid();
  info.hostname = hostname();
  info.created_at = lslClock();
  info.session_id = config.session_id;
  info.version = 110;
  o->info_ = info;
  o->shortinfo_ = toXml(info, false);
  o->fullinfo_ = toXml(info, true);
  o->max_buffered_ =
      static_cast<std::size_t>(std::max(1.0, buffer_s * (info.nominal_srate > 0 ? info.nominal_srate : 100)));
  o->udp_service_ = udp.release();
  o->tcp_ = tcp.release();
  o->udp_multicast_ = mc.release();
  o->udp_thread_ = std::thread([p = o.get()] { p->serveUdp(); });
  o->tcp_thread_ = std::thread([p = o.get()] { p->serveTcp(); });
  log::info("lsl", "outlet ", info.name, " (", info.type, ", ", info.channel_count, " ch, scope ", config.scope,
            ") on ", bind_host, ": data port ", info.v4data_port, ", service port ", info.v4service_port,
            o->udp_multicast_ >= 0 ? ", discovery on " + mc_host + ":" + std::to_string(config.multicast_port) : "",
            groups.empty() ? std::string() : ", groups" + groups);
  return o;
}

Outlet::~Outlet() { close(); }

void Outlet::close() {
  if (stop_.exchange(true)) return;
  if (tcp_ >= 0) ::shutdown(tcp_, SHUT_RDWR);
  if (udp_thread_.joinable()) udp_thread_.join();
  if (tcp_thread_.joinable()) tcp_thread_.join();
  std::vector<std::shared_ptr<Session>> sessions;
  {
    std::lock_guard lock(mutex_);
    sessions.swap(sessions_);
  }
  for (auto& s : sessions) {
    {
      std::lock_guard l(s->mutex);
      s->closed = true;
      if (s->fd >= 0) ::shutdown(s->fd, SHUT_RDWR);  // a send in progress returns at once
      s->wake.notify_all();
    }
    if (s->thread.joinable()) s->thread.join();
  }
  for (int* fd : {&udp_service_, &udp_multicast_, &tcp_})
    if (*fd >= 0) ::close(*fd), *fd = -1;
}

Outlet::Counters Outlet::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

int Outlet::consumers() const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& s : sessions_) {
    std::lock_guard l(s->mutex);
    n += !s->closed && s->wants_data;
  }
  return n;
}

void Outlet::push(Sample s) {
  if (s.timestamp < 0) s.timestamp = lslClock();
  std::lock_guard lock(mutex_);
  for (auto& session : sessions_) {
    std::lock_guard l(session->mutex);
    if (session->closed || !session->wants_data) continue;
    if (session->queue.size() >= session->max) {  // the oldest goes, as in liblsl
      session->queue.pop_front();
      ++counters_.samples_dropped;
    }
    session->queue.push_back(s);
    session->wake.notify_one();
  }
}

void Outlet::push(const std::vector<double>& values, double timestamp) {
  Sample s;
  s.timestamp = timestamp;
  s.values = values;
  push(std::move(s));
}

void Outlet::pushString(const std::string& marker, double timestamp) {
  Sample s;
  s.timestamp = timestamp;
  s.strings = {marker};
  push(std::move(s));
}

bool Outlet::replyAllowed(std::uint32_t address, double now) {
  std::lock_guard lock(mutex_);
  if (reply_budget_.size() > 4096) reply_budget_.clear();  // bounded however many senders there are
  auto& [second, n] = reply_budget_[address];
  if (now - second >= 1.0) second = now, n = 0;
  if (n >= kRepliesPerSecond) {
    ++counters_.rate_limited;
    return false;
  }
  ++n;
  return true;
}

void Outlet::serveUdp() {
  std::vector<pollfd> fds;
  for (int fd : {udp_service_, udp_multicast_})
    if (fd >= 0) fds.push_back({fd, POLLIN, 0});
  std::vector<char> buf(65536);
  auto bad = [&] {
    std::lock_guard lock(mutex_);
    ++counters_.bad_requests;
  };
  while (!stop_.load()) {
    if (::poll(fds.data(), fds.size(), 100) <= 0) continue;
    for (const auto& p : fds) {
      if (!(p.revents & POLLIN)) continue;
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(p.fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0 || len != sizeof from || from.sin_family != AF_INET || from.sin_port == 0) continue;
      const double t1 = lslClock();
      std::istringstream req(std::string(buf.data(), static_cast<std::size_t>(n)));
      std::string method;
      std::getline(req, method);
      method = trim(method);
      if (method == "LSL:shortinfo") {
        std::string query, tail;
        std::getline(req, query);
        std::getline(req, tail);
        std::istringstream t(tail);
        std::string port_text, query_id;
        t >> port_text >> query_id;
        const auto return_port = parse::integer(port_text, 1, 65535);
        if (!return_port || query_id.empty() || query_id.size() > 64) {
          bad();
          continue;
        }
        if (!matchesQuery(info_, trim(query))) continue;
        if (!replyAllowed(from.sin_addr.s_addr, t1)) continue;
        const std::string reply = query_id + "\r\n" + shortinfo_;
        sockaddr_in to = from;  // the sender's own address; never another host
        to.sin_port = htons(static_cast<uint16_t>(*return_port));
        ::sendto(p.fd, reply.data(), reply.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
      } else if (method == "LSL:timedata" && p.fd == udp_service_) {
        std::string line;
        std::getline(req, line);
        std::istringstream t(line);
        std::string id_text, t0_text;
        t >> id_text >> t0_text;
        const auto wave_id = parse::integer(id_text);
        const auto t0 = parse::real(t0_text);
        if (!wave_id || !t0) {
          bad();
          continue;
        }
        if (!replyAllowed(from.sin_addr.s_addr, t1)) continue;
        std::ostringstream reply;
        reply.precision(16);
        reply << " " << *wave_id << " " << *t0 << " " << t1 << " " << lslClock();
        const std::string r = reply.str();
        ::sendto(p.fd, r.data(), r.size(), 0, reinterpret_cast<sockaddr*>(&from), len);
      } else {
        bad();
      }
    }
  }
}

void Outlet::reapFinished() {
  std::vector<std::shared_ptr<Session>> done;
  {
    std::lock_guard lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();)
      if ((*it)->finished.load()) {
        done.push_back(*it);
        it = sessions_.erase(it);
      } else {
        ++it;
      }
  }
  for (auto& s : done)
    if (s->thread.joinable()) s->thread.join();
}

void Outlet::serveTcp() {
  while (!stop_.load()) {
    reapFinished();
    if (!net::readable(tcp_, 100)) continue;
    const int fd = ::accept4(tcp_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    // a consumer that takes nothing for kSendTimeout ends its own send with EAGAIN
    timeval tv{};
    tv.tv_sec = limits::kSendTimeout.count() / 1000;
    tv.tv_usec = (limits::kSendTimeout.count() % 1000) * 1000;
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    auto s = std::make_shared<Session>();
    s->max = max_buffered_;
    s->fd = fd;
    std::lock_guard lock(mutex_);
    if (static_cast<int>(sessions_.size()) >= limits::kMaxConsumers) {
      ++counters_.refused_connections;
      ::close(fd);
      continue;
    }
    try {
      s->thread = std::thread([this, s] { serveClient(s); });
    } catch (const std::system_error&) {
      ++counters_.refused_connections;
      ::close(fd);
      continue;
    }
    sessions_.push_back(std::move(s));
  }
}

void Outlet::serveClient(std::shared_ptr<Session> s) {
  net::Fd fd(s->fd);
  auto finish = [&] {
    {
      std::lock_guard l(s->mutex);
      s->closed = true;
      s->fd = -1;
      fd.reset();
    }
    s->finished = true;
  };
  auto malformed = [&] {
    {
      std::lock_guard lock(mutex_);
      ++counters_.bad_requests;
    }
    finish();
  };
  std::string buf;
  if (!readUntil(fd.get(), buf, "\r\n")) return finish();
  const std::string method = trim(buf.substr(0, buf.find("\r\n")));
  std::string rest = buf.substr(buf.find("\r\n") + 2);
  if (method == "LSL:fullinfo") {
    net::sendAll(fd.get(), fullinfo_.data(), fullinfo_.size());
    return finish();
  }
  if (method == "LSL:shortinfo") {
    if (readUntil(fd.get(), rest, "\r\n") && matchesQuery(info_, trim(rest.substr(0, rest.find("\r\n")))))
      net::sendAll(fd.get(), shortinfo_.data(), shortinfo_.size());
    return finish();
  }
  const auto n = static_cast<std::size_t>(info_.channel_count);
  std::vector<std::uint8_t> out;
  bool v100 = false, reverse = false;
  int max_buffered = -1;
  Result<FeedRequest> req = makeError(ErrorCode::kProtocol, "");
  if (method == "LSL:streamfeed") {
    // the 1.00 feed: "<max buffered> <chunk granularity>" and then the portable archive
    if (!readUntil(fd.get(), rest, "\r\n")) return malformed();
    req = parseFeedRequest(method + "\r\n" + rest.substr(0, rest.find("\r\n")));
  } else if (method.rfind("LSL:streamfeed/", 0) == 0) {
    // LSL:streamfeed/110 [UID] then header lines until an empty line (right after the request
    // line when there are none)
    if (buf.find("\r\n\r\n") == std::string::npos && !readUntil(fd.get(), buf, "\r\n\r\n")) return malformed();
    req = parseFeedRequest(buf.substr(0, buf.find("\r\n\r\n")));
  } else {
    return malformed();
  }
  if (!req) return malformed();
  max_buffered = req->max_buffered;
  if (req->version == 100 && method == "LSL:streamfeed") {
    v100 = true;
  } else {
    auto status = [&](const std::string& text) {
      const std::string m = "LSL/110 " + text + "\r\n";
      net::sendAll(fd.get(), m.data(), m.size());
    };
    if (req->version / 100 > 1) return status("505 Version not supported"), finish();
    if (!req->uid.empty() && req->uid != info_.uid) return status("404 Not found"), finish();
    const int own_size = static_cast<int>(formatBytes(info_.format));
    const int value_size = req->value_size >= 0 ? req->value_size : own_size;
    // as liblsl: the lesser protocol, and 1.00 when the value sizes differ
    v100 = req->client_version < 110 || (info_.format != ChannelFormat::kString && value_size != own_size);
    reverse = !v100 && req->byte_order == 4321;
    std::ostringstream resp;
    resp << "LSL/110 200 OK\r\nUID: " << info_.uid << "\r\nByte-Order: " << (reverse ? 4321 : 1234)
         << "\r\nSuppress-Subnormals: " << (req->subnormals || v100 ? 0 : 1)
         << "\r\nData-Protocol-Version: " << (v100 ? 100 : 110) << "\r\n\r\n";
    const std::string r = resp.str();
    out.assign(r.begin(), r.end());
  }
  if (v100) {
    archive::header(out);
    archive::string(out, shortinfo_);
    archive::sample(out, info_.format, n, testPattern(info_.format, n, 4), true);
    archive::sample(out, info_.format, n, testPattern(info_.format, n, 2), false);
  } else {
    encodeSample(info_.format, n, testPattern(info_.format, n, 4), out, reverse);
    encodeSample(info_.format, n, testPattern(info_.format, n, 2), out, reverse);
  }
  {
    // a consumer may ask for less buffering than the outlet keeps, never for more
    std::lock_guard l(s->mutex);
    s->wants_data = max_buffered != 0;
    if (max_buffered > 0) s->max = std::min(s->max, static_cast<std::size_t>(max_buffered));
  }
  if (!net::sendAll(fd.get(), out.data(), out.size())) return finish();
  std::vector<Sample> batch;
  while (!stop_.load()) {
    {
      std::unique_lock l(s->mutex);
      s->wake.wait_for(l, std::chrono::milliseconds(100), [&] { return s->closed || !s->queue.empty(); });
      if (s->closed) break;
      batch.assign(s->queue.begin(), s->queue.end());
      s->queue.clear();
    }
    if (batch.empty()) {
      // a closed peer shows as readable with nothing to read
      if (net::readable(fd.get(), 0)) {
        char c;
        if (::recv(fd.get(), &c, 1, MSG_PEEK | MSG_DONTWAIT) == 0) break;
      }
      continue;
    }
    out.clear();
    for (const auto& smp : batch) {
      if (v100)
        archive::sample(out, info_.format, n, smp, false);
      else
        encodeSample(info_.format, n, smp, out, reverse);
    }
    if (!net::sendAll(fd.get(), out.data(), out.size())) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) {  // stalled past kSendTimeout
        std::lock_guard lock(mutex_);
        ++counters_.dropped_consumers;
        log::warn("lsl", info_.name, ": a consumer took no data for ",
                  limits::kSendTimeout.count() / 1000.0, " s and was dropped");
      }
      break;
    }
  }
  finish();
}

}  // namespace sabci::lsl
