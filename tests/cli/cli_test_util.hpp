#pragma once
// Run the real sabci-cli binary and capture its exit status and output.
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

struct CliRun {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// A whole file's bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& path) {
  std::string s;
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    std::array<char, 4096> buf;
    size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) s.append(buf.data(), n);
    std::fclose(f);
  }
  return s;
}

// Any shell command (another project's tool, e.g. the BIDS validator), output captured.
inline CliRun runShell(const std::string& command, const std::string& stdin_text = "") {
  static std::atomic<int> counter{0};  // tests call it from several threads
  const std::string base = "/tmp/sabci_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  std::string cmd = "(" + command + ") >" + base + ".out 2>" + base + ".err";
  if (!stdin_text.empty()) {
    FILE* in = std::fopen((base + ".in").c_str(), "w");
    std::fputs(stdin_text.c_str(), in);
    std::fclose(in);
    cmd += " <" + base + ".in";
  } else {
    cmd += " </dev/null";
  }
  CliRun r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  std::remove((base + ".in").c_str());
  return r;
}

inline CliRun runCli(const std::string& args, const std::string& stdin_text = "") {
  return runShell(std::string(SABCI_CLI) + " " + args, stdin_text);
}

// A fresh scratch folder holding an lsl_api.cfg for machine-local discovery on a port range of
// the test's own (MulticastPort = base, BasePort = base + 1), named by LSLAPICFG for every
// sabci-cli the test starts and for its own resolver.
inline std::string machineLocalLsl(const std::string& dir, int base, int range) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/lsl_api.cfg") << "[ports]\nMulticastPort = " << base << "\nBasePort = " << base + 1
                                      << "\nPortRange = " << range << "\n[multicast]\nResolveScope = machine\n";
  ::setenv("LSLAPICFG", (dir + "/lsl_api.cfg").c_str(), 1);
  return dir;
}
