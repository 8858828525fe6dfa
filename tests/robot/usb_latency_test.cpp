// Issue 32: the USB-serial latency timer, checked against a fake sysfs tree.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "sabci/robot/usb_latency.hpp"

namespace fs = std::filesystem;
using namespace sabci::robot;

namespace {
struct FakeSysfs {
  fs::path root = fs::temp_directory_path() / ("sabci_sysfs_" + std::to_string(::getpid()));
  FakeSysfs() { fs::remove_all(root); }
  ~FakeSysfs() { fs::remove_all(root); }
  void timer(const std::string& tty, const std::string& text) {
    const fs::path d = root / "sys" / "bus" / "usb-serial" / "devices" / tty;
    fs::create_directories(d);
    std::ofstream(d / "latency_timer") << text;
  }
  fs::path sys() const { return root / "sys"; }
};
}  // namespace

TEST(UsbLatencyTimer, FtdisDefaultIsFoundAndTheFixSaid) {
  FakeSysfs f;
  f.timer("ttyUSB0", "16\n");
  const auto t = usbLatencyTimer("/dev/ttyUSB0", f.sys());
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->ms, 16);
  const std::string advice = latencyTimerAdvice(*t);
  EXPECT_NE(advice.find("latency timer is 16 ms"), std::string::npos) << advice;
  EXPECT_NE(advice.find("echo 1 | sudo tee " + (f.sys() / "bus/usb-serial/devices/ttyUSB0/latency_timer").string()),
            std::string::npos)
      << advice;
  EXPECT_NE(advice.find("ATTR{latency_timer}=\"1\""), std::string::npos) << advice;
  // at 1 ms (what the low-latency request sets on ftdi_sio) nothing to say
  f.timer("ttyUSB0", "1\n");
  ASSERT_TRUE(usbLatencyTimer("/dev/ttyUSB0", f.sys()).has_value());
  EXPECT_EQ(latencyTimerAdvice(*usbLatencyTimer("/dev/ttyUSB0", f.sys())), "");
}

TEST(UsbLatencyTimer, ALinkIsFollowedToItsTty) {
  FakeSysfs f;
  f.timer("ttyUSB3", "8");
  const fs::path dev = f.root / "dev", by_id = dev / "serial" / "by-id";
  fs::create_directories(by_id);
  std::ofstream(dev / "ttyUSB3") << "";
  fs::create_symlink(dev / "ttyUSB3", by_id / "usb-FTDI_FT232R_USB_UART_A600-if00-port0");
  const auto t = usbLatencyTimer(by_id / "usb-FTDI_FT232R_USB_UART_A600-if00-port0", f.sys());
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->ms, 8);
  EXPECT_EQ(t->file.parent_path().filename(), "ttyUSB3");
}

TEST(UsbLatencyTimer, NoTimerOrAHostileFileIsNotATimer) {
  FakeSysfs f;
  EXPECT_FALSE(usbLatencyTimer("/dev/pts/3", f.sys()).has_value()) << "a pty: no adapter";
  EXPECT_FALSE(usbLatencyTimer("/dev/ttyACM0", f.sys()).has_value()) << "no file: not checked";
  for (const char* bad : {"", "abc", "-1", "99999999999999999999", "256", "16 ms"}) {
    f.timer("ttyUSB1", bad);
    EXPECT_FALSE(usbLatencyTimer("/dev/ttyUSB1", f.sys()).has_value()) << "'" << bad << "'";
  }
  EXPECT_FALSE(usbLatencyTimer("/dev/..", f.sys()).has_value());
}
