#pragma once
// The USB-serial adapter's latency timer (docs/timing.md, "The loop to the arm"). An FTDI chip (the
// USB2Dynamixel's, the U2D2's) holds received bytes until its buffer fills or the timer runs out:
// 16 ms by default, so every status packet of a read (present position, the stop's confirmation)
// arrives up to 16 ms late, where the bytes take 0.1 ms at 1 Mbit/s. Linux's ftdi_sio exposes it as
// /sys/bus/usb-serial/devices/<ttyUSBn>/latency_timer (ms); SerialPort::open asks for the low-latency
// mode (ASYNC_LOW_LATENCY: ftdi_sio then sets 1 ms) and checks it here, warning with the fix when
// it is above 1 ms. Adapters without the file (CP210x, CH340, a pty) are not checked.
#include <filesystem>
#include <optional>
#include <string>

namespace sabci::robot {

struct LatencyTimer {
  std::filesystem::path file;  // the sysfs attribute read
  int ms = 0;
};

// `device`: /dev/ttyUSB0 or a link to it (/dev/serial/by-id/...); `sysfs`: where sysfs is mounted
// (a fake tree in tests). None when the adapter exposes no timer or the file does not hold a
// number of 0..255 ms.
std::optional<LatencyTimer> usbLatencyTimer(const std::filesystem::path& device,
                                            const std::filesystem::path& sysfs = "/sys");
// Empty at 1 ms or less; else what it costs and the fix (for now, and for good with a udev rule).
std::string latencyTimerAdvice(const LatencyTimer& t);

}  // namespace sabci::robot
