// Issue 16's acceptance: a hostile peer on loopback against a real-time `sabci-cli run
// --lsl-markers --lsl-eeg`. While the run goes, the peer sends malformed datagrams to every
// outlet, opens and resets thousands of connections, completes a feed handshake asking for an
// absurd buffer and then stops reading, and answers queries with headers full of bad values.
// The run must go on recording everything, exit when its protocol ends, and keep its memory flat.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <poll.h>
#include <thread>

#include "cli_test_util.hpp"
#include "lsl/loopback.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/lsl/inlet.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

long statusKb(pid_t pid, const char* key) {  // VmRSS, VmSize of /proc/PID/status, in kB
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key) + 1);
  return -1;
}

// A connection to 127.0.0.1:port within timeout_ms (an attacker does not wait for a SYN retry).
int tryConnect(int port, int timeout_ms) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
  const sockaddr_in a = loopbackAddress(port);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) return fd;
  pollfd p{fd, POLLOUT, 0};
  int err = 1;
  socklen_t len = sizeof err;
  if (errno == EINPROGRESS && ::poll(&p, 1, timeout_ms) == 1 &&
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err == 0)
    return fd;
  ::close(fd);
  return -1;
}

}  // namespace

TEST(CliLslHostile, ARealTimeRunOutlastsAHostilePeer) {
  const std::string dir = machineLocalLsl("/tmp/sabci_lsl_hostile_" + std::to_string(::getpid()), 27171, 16);
  std::ofstream(dir + "/short.yaml") << "name: short\nbci: any\nbaseline_s: 3\nstimuli:\n  total: 6\n"
                                        "  classes: {LHIM: 3, RHIM: 3}\npre_stimulus: {cross_s: 1}\n"
                                        "stimulus_s: 2\ninter_stimulus_s: [1, 1]\nclassify: false\n";
  const std::string out = dir + "/study";
  int pipe_fd[2];
  ASSERT_EQ(::pipe(pipe_fd), 0);
  const auto started = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(pipe_fd[1], 1);
    ::close(pipe_fd[0]);
    ::freopen("/dev/null", "w", stderr);
    execl(SABCI_CLI, SABCI_CLI, "run", "--protocol", (dir + "/short.yaml").c_str(), "--participant", "01", "--speed",
          "1", "--lsl-markers", "--lsl-eeg", "--json", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(pipe_fd[1]);
  const sabci::lsl::Config config = sabci::lsl::loadConfig();
  std::vector<sabci::lsl::StreamInfo> streams;
  for (int i = 0; i < 40 && streams.size() < 3; ++i) streams = sabci::lsl::resolve("", 0.5, config);
  ASSERT_EQ(streams.size(), 3u);
  std::this_thread::sleep_for(500ms);
  const long vm_before = statusKb(pid, "VmSize:"), rss_before = statusKb(pid, "VmRSS:"),
             threads_before = statusKb(pid, "Threads:");

  // 1. a consumer that handshakes for a 2e9-sample buffer and never reads
  int stalled = -1;
  for (const auto& s : streams)
    if (s.name == "sabci-eeg") {
      stalled = connectLoopback(s.v4data_port);
      int small = 4096;
      ::setsockopt(stalled, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
      const std::string req = "LSL:streamfeed/110 " + s.uid +
                              "\r\nMax-Buffer-Length: 2000000000\r\nValue-Size: 4\r\nData-Protocol-Version: 110\r\n\r\n";
      ::send(stalled, req.data(), req.size(), 0);
    }
  ASSERT_GE(stalled, 0);
  // 2. malformed datagrams and bad headers to every service and multicast port
  const int udp = ::socket(AF_INET, SOCK_DGRAM, 0);
  const std::vector<std::string> junk = {
      "LSL:shortinfo\r\n\r\n99999999999 x\r\n", "LSL:timedata\r\n1 nan\r\n", std::string(60000, 'A'),
      "LSL:shortinfo\r\nname='sabci-eeg'\r\n0 1\r\n", std::string("\0\xff\x01", 3),
      "LSL:shortinfo\r\n" + std::string(5000, '(') + "\r\n1 1\r\n"};
  // 3. thousands of connections opened and reset, some with half a handshake; the process's
  // memory is read between rounds (the run lasts 28 s; the attack stops after 15)
  int connections = 0, attempts = 0;
  long vm_during = 0, rss_during = 0, threads_during = 0;
  const auto attack_end = std::chrono::steady_clock::now() + 15s;
  for (int round = 0; round < 40 && std::chrono::steady_clock::now() < attack_end; ++round) {
    for (const auto& s : streams) {
      for (const auto& j : junk) {
        for (int port : {s.v4service_port, config.multicast_port}) {
          const sockaddr_in to = loopbackAddress(port);
          ::sendto(udp, j.data(), j.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
        }
      }
      for (int k = 0; k < 250; ++k) {
        ++attempts;
        const int fd = tryConnect(s.v4data_port, 100);
        if (fd < 0) continue;  // the listen queue full: refused by the kernel, as it should be
        ++connections;
        if (k % 3 == 0) ::send(fd, "LSL:streamfeed/110 x\r\nValue-Size: 99999999999999", 48, MSG_NOSIGNAL);
        if (k % 3 == 1) ::send(fd, "LSL:fullinfo\r\n", 14, MSG_NOSIGNAL);
        linger l{1, 0};
        ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
        ::close(fd);
      }
    }
    vm_during = std::max(vm_during, statusKb(pid, "VmSize:"));
    rss_during = std::max(rss_during, statusKb(pid, "VmRSS:"));
    threads_during = std::max(threads_during, statusKb(pid, "Threads:"));
    std::this_thread::sleep_for(200ms);
  }
  ::close(udp);
  EXPECT_GE(connections, 1000) << "the peer hardly reached the outlets (" << attempts << " attempts)";
  ASSERT_GT(vm_during, 0) << "the run was over before the attack";

  // the run ends when its protocol does, the stalled consumer still connected
  std::string stdout_text;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(pipe_fd[0], buf, sizeof buf)) > 0) stdout_text.append(buf, static_cast<std::size_t>(n));
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ::close(stalled);
  ASSERT_TRUE(WIFEXITED(status)) << "the run did not exit normally";
  ASSERT_EQ(WEXITSTATUS(status), 0) << stdout_text;
  const json j = json::parse(stdout_text);
  std::printf("hostile peer: %d of %d connections made; threads %ld -> at most %ld; VmRSS %ld -> at most %ld kB "
              "(VmSize %ld -> %ld kB); %.1f s of run in %.1f s wall\n",
              connections, attempts, threads_before, threads_during, rss_before, rss_during, vm_before, vm_during,
              j["virtual_s"].get<double>(), wall);
  EXPECT_FALSE(j["aborted"].get<bool>());
  EXPECT_EQ(j["trials"], 6);
  // not held up by the consumer that stopped reading (it kept a 28 s run alive for 52 s);
  // the bound is generous: the process starts, resolves and closes its files besides
  EXPECT_LT(wall, j["virtual_s"].get<double>() + 8.0) << "wall " << wall << " s for " << j["virtual_s"] << " s of run";
  // memory flat: 816 connections took the address space from 0.7 to 7.7 GB before (a thread
  // each, never joined). Now the threads are bounded (three outlets, at most kMaxConsumers
  // sessions each) and the resident memory stays where it was.
  EXPECT_LE(threads_during, threads_before + 3 * 16) << threads_before << " -> " << threads_during;
  EXPECT_LT(rss_during - rss_before, 100 * 1024) << rss_before << " -> " << rss_during << " kB";
  // everything recorded: every second of EEG, every event
  auto rec = sabci::eeg::loadRecording(j["files"]["eeg"].get<std::string>());
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  EXPECT_EQ(rec->samples, std::llround(j["virtual_s"].get<double>() * 1000));
  std::ifstream ev(j["files"]["events"].get<std::string>());
  int stimuli = 0;
  std::string line;
  while (std::getline(ev, line)) stimuli += line.find("\tstimulus\t") != std::string::npos;
  EXPECT_EQ(stimuli, 6);
  ::unsetenv("LSLAPICFG");
  fs::remove_all(dir);
}
