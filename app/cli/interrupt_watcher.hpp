#pragma once
// Ctrl-C on a job (study::Job): the one emergency stop (the arm held at once, from a watcher
// thread: the signal handler itself only writes a byte to a pipe) and the job aborted cleanly
// (a run's files closed).
#include <atomic>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "cli.hpp"
#include "sabci/study/job.hpp"

namespace sabci::cli {

class InterruptWatcher {
 public:
  // `what` names the command in the message ("run", "robot check-geometry").
  InterruptWatcher(study::Job& job, std::string what);
  ~InterruptWatcher();
  InterruptWatcher(const InterruptWatcher&) = delete;
  InterruptWatcher& operator=(const InterruptWatcher&) = delete;
  bool interrupted() const { return interrupted_; }

 private:
  void (*previous_)(int);
  int pipe_[2] = {-1, -1};
  std::atomic<bool> interrupted_{false};
  std::thread thread_;
};

// While it lives, on a terminal (StatusLine::wanted), a long job's progress on one status line of
// stderr, polled from the job (study::Job::jobProgress) four times a second:
// "<what>: <done> of <total> <unit> (<step>)". Nothing without a terminal, with --json or --quiet.
class JobProgressLine {
 public:
  JobProgressLine(const Args& a, const study::Job& job, std::string what, std::string unit);
  ~JobProgressLine();
  JobProgressLine(const JobProgressLine&) = delete;
  JobProgressLine& operator=(const JobProgressLine&) = delete;

 private:
  std::optional<StatusLine> line_;
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace sabci::cli
