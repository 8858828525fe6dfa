#include "interrupt_watcher.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>

namespace sabci::cli {
namespace {
int g_pipe = -1;  // the write end, for the handler
extern "C" void onSigint(int) {
  const int saved = errno;
  if (g_pipe >= 0) {
    const char b = 'i';
    (void)!::write(g_pipe, &b, 1);
  }
  errno = saved;
}
}  // namespace

InterruptWatcher::InterruptWatcher(study::Job& job, std::string what) {
  if (::pipe(pipe_) != 0) pipe_[0] = pipe_[1] = -1;
  g_pipe = pipe_[1];
  previous_ = std::signal(SIGINT, onSigint);
  thread_ = std::thread([this, &job, what] {
    for (;;) {
      pollfd p{pipe_[0], POLLIN, 0};
      if (pipe_[0] < 0 || ::poll(&p, 1, -1) < 0) {
        if (errno == EINTR) continue;
        return;
      }
      char b = 0;
      if (::read(pipe_[0], &b, 1) != 1 || b == 'q') return;
      interrupted_ = true;
      std::cerr << what << ": interrupted: " << (job.movesArm() ? "stopping the arm and " : "") << "aborting\n";
      job.emergencyStop();
      job.abort();
    }
  });
}

InterruptWatcher::~InterruptWatcher() {
  std::signal(SIGINT, previous_);
  g_pipe = -1;
  const char q = 'q';
  if (pipe_[1] >= 0) (void)!::write(pipe_[1], &q, 1);
  thread_.join();
  for (int fd : pipe_)
    if (fd >= 0) ::close(fd);
}

JobProgressLine::JobProgressLine(const Args& a, const study::Job& job, std::string what, std::string unit) {
  if (!StatusLine::wanted(a)) return;
  line_.emplace();
  thread_ = std::thread([this, &job, what = std::move(what), unit = std::move(unit)] {
    while (!finished_) {
      const auto p = job.jobProgress();
      line_->show(what + ": " + std::to_string(p.done) + " of " + std::to_string(p.total) + " " + unit + " (" + p.step + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  });
}

JobProgressLine::~JobProgressLine() {
  finished_ = true;
  if (thread_.joinable()) thread_.join();
}

}  // namespace sabci::cli
