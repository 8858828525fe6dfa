#include "sabci/robot/serial_port.hpp"

#include "sabci/common/log.hpp"
#include "sabci/robot/usb_latency.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace sabci::robot {
namespace {

speed_t baudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 200000:  // AX rates without a POSIX constant fall back to the nearest below
    case 230400: return B230400;
    case 250000:
    case 460800: return B460800;
    case 500000: return B500000;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    case 4000000: return B4000000;
    default: return 0;
  }
}

std::string sysError(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

Result<std::unique_ptr<SerialPort>> SerialPort::open(const std::string& path, int baud) {
  const speed_t speed = baudConstant(baud);
  if (speed == 0) return makeError(ErrorCode::kBadInput, "unsupported baud rate " + std::to_string(baud));
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return makeError(ErrorCode::kIo, sysError("cannot open " + path));
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    const Error e{ErrorCode::kIo, sysError(path + " is not a serial port")};
    ::close(fd);
    return e;
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    const Error e{ErrorCode::kIo, sysError("cannot configure " + path)};
    ::close(fd);
    return e;
  }
  serial_struct ss{};
  if (ioctl(fd, TIOCGSERIAL, &ss) == 0) {  // not every driver (nor a pty) has it
    ss.flags |= ASYNC_LOW_LATENCY;
    ioctl(fd, TIOCSSERIAL, &ss);
  }
  tcflush(fd, TCIOFLUSH);
  if (const auto timer = usbLatencyTimer(path))  // FTDI: what the low-latency request left it at
    if (const std::string advice = latencyTimerAdvice(*timer); !advice.empty()) log::warn("robot", path, ": ", advice);
  return std::unique_ptr<SerialPort>(new SerialPort(fd, path, baud));
}

SerialPort::~SerialPort() { ::close(fd_); }

Status SerialPort::write(std::span<const std::uint8_t> bytes) {
  // A deadline: 100 ms plus twice the bytes' time on the wire (10 bits a byte), so a wedged
  // adapter or a full pty ends in an error instead of a hang.
  const auto wire_us = static_cast<long long>(bytes.size()) * 20'000'000LL / baud_;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(100) + std::chrono::microseconds(wire_us);
  std::size_t done = 0;
  while (done < bytes.size()) {
    if (std::chrono::steady_clock::now() > deadline)
      return makeError(ErrorCode::kTimeout, "write to " + path_ + ": " + std::to_string(bytes.size() - done) +
                                                " bytes not taken within the deadline");
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 100);
    } else {
      return makeError(ErrorCode::kIo, sysError("write to " + path_));
    }
  }
  return {};
}

Result<std::size_t> SerialPort::read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  // microseconds, not poll()'s milliseconds: the bus reads its reply window in short slices
  const long us = std::max<long>(0, static_cast<long>(timeout.count()));
  const timespec ts{us / 1000000, (us % 1000000) * 1000};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r < 0 && errno != EINTR) return makeError(ErrorCode::kIo, sysError("poll " + path_));
  if (r <= 0) return std::size_t{0};
  if (p.revents & (POLLERR | POLLNVAL)) return makeError(ErrorCode::kIo, path_ + ": device error");
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::size_t{0};
    return makeError(ErrorCode::kIo, sysError("read from " + path_));
  }
  if (n == 0 && (p.revents & POLLHUP)) return makeError(ErrorCode::kIo, path_ + ": the other end hung up");
  return static_cast<std::size_t>(n);
}

void SerialPort::discardInput() { tcflush(fd_, TCIFLUSH); }

}  // namespace sabci::robot
