#include "sabci/robot/usb_latency.hpp"

#include <fstream>

namespace sabci::robot {

std::optional<LatencyTimer> usbLatencyTimer(const std::filesystem::path& device, const std::filesystem::path& sysfs) {
  std::error_code ec;
  std::filesystem::path node = device;
  if (std::filesystem::is_symlink(device, ec) || std::filesystem::exists(device, ec)) {
    const auto real = std::filesystem::canonical(device, ec);  // /dev/serial/by-id/... -> /dev/ttyUSB0
    if (!ec) node = real;
  }
  const std::string tty = node.filename().string();
  if (tty.empty() || tty.size() > 64 || tty.find("..") != std::string::npos) return std::nullopt;
  LatencyTimer t;
  t.file = sysfs / "bus" / "usb-serial" / "devices" / tty / "latency_timer";
  std::ifstream in(t.file);
  if (!in) return std::nullopt;
  char text[16] = {};
  in.read(text, sizeof text - 1);
  int ms = 0, digits = 0;
  for (const char* c = text; *c && *c != '\n'; ++c) {
    if (*c < '0' || *c > '9' || ++digits > 3) return std::nullopt;
    ms = ms * 10 + (*c - '0');
  }
  if (digits == 0 || ms > 255) return std::nullopt;
  t.ms = ms;
  return t;
}

std::string latencyTimerAdvice(const LatencyTimer& t) {
  if (t.ms <= 1) return {};
  const std::string tty = t.file.parent_path().filename().string();
  return "the USB-serial adapter's latency timer is " + std::to_string(t.ms) + " ms (" + t.file.string() +
         "): every servo reply waits up to that long (about 0.1 ms at 1 Mbit/s without it). Fix for now: echo 1 | "
         "sudo tee " + t.file.string() + "; for good, a udev rule: ACTION==\"add\", SUBSYSTEM==\"usb-serial\", "
         "DRIVER==\"ftdi_sio\", ATTR{latency_timer}=\"1\" (e.g. /etc/udev/rules.d/99-sabci-ftdi.rules; " + tty +
         " then comes up at 1 ms)";
}

}  // namespace sabci::robot
