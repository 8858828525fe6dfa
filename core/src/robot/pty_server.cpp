#include "sabci/robot/pty_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace sabci::robot {

Result<std::unique_ptr<PtyServoServer>> PtyServoServer::open(SimulatedServoChain& chain) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
    return makeError(ErrorCode::kIo, std::string("cannot create a pseudo-terminal: ") + std::strerror(errno));
  char name[256];
  if (::ptsname_r(master, name, sizeof name) != 0) {
    ::close(master);
    return makeError(ErrorCode::kIo, "ptsname failed");
  }
  // Keep the slave open in raw mode, so nothing is echoed or line-buffered before (or after)
  // a client opens it, and the master does not see a hang-up when the client closes.
  const int slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0) {
    ::close(master);
    return makeError(ErrorCode::kIo, std::string("cannot open ") + name);
  }
  termios tio{};
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  int wake[2];
  if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0) {
    ::close(master);
    ::close(slave);
    return makeError(ErrorCode::kIo, "pipe failed");
  }
  return std::unique_ptr<PtyServoServer>(new PtyServoServer(chain, master, slave, wake[0], wake[1], name));
}

PtyServoServer::PtyServoServer(SimulatedServoChain& chain, int master, int slave, int wake_read, int wake_write,
                               std::string path)
    : chain_(chain), master_(master), slave_(slave), wake_read_(wake_read), wake_write_(wake_write), path_(std::move(path)) {}

PtyServoServer::~PtyServoServer() {
  ::close(master_);
  ::close(slave_);
  ::close(wake_read_);
  ::close(wake_write_);
}

void PtyServoServer::stop() {
  stopping_.store(true);
  const char c = 1;
  [[maybe_unused]] const auto n = ::write(wake_write_, &c, 1);
}

void PtyServoServer::serve() {
  std::uint8_t buf[512];
  while (!stopping_.load()) {
    pollfd fds[2] = {{master_, POLLIN, 0}, {wake_read_, POLLIN, 0}};
    if (::poll(fds, 2, 1000) <= 0) continue;
    if (fds[1].revents & POLLIN) break;
    if (!(fds[0].revents & POLLIN)) continue;
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) continue;
    const auto reply = chain_.receive(std::span(buf, static_cast<std::size_t>(n)));
    std::size_t done = 0;
    while (done < reply.size()) {
      const ssize_t w = ::write(master_, reply.data() + done, reply.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
  }
}

}  // namespace sabci::robot
