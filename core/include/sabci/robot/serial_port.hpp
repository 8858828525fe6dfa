#pragma once
// A serial port on POSIX termios: raw 8N1, any standard baud rate up to 4 Mbps (1 Mbps is the
// AX-18A default), low-latency mode where the driver offers it (FTDI USB adapters otherwise
// hold bytes for 16 ms, longer than a whole servo transaction).
#include <memory>
#include <string>

#include "sabci/robot/byte_transport.hpp"

namespace sabci::robot {

class SerialPort final : public ByteTransport {
 public:
  static Result<std::unique_ptr<SerialPort>> open(const std::string& path, int baud);
  ~SerialPort() override;
  Status write(std::span<const std::uint8_t> bytes) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;
  void discardInput() override;
  std::string describe() const override { return path_; }

 private:
  SerialPort(int fd, std::string path, int baud) : fd_(fd), path_(std::move(path)), baud_(baud) {}
  int fd_;
  std::string path_;
  int baud_;
};

}  // namespace sabci::robot
