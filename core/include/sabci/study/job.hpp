#pragma once
// The contract of every job that runs long or touches a device (docs/architecture.md, "Jobs"):
// a protocol run (study::Run), the arm's geometry check (study::GeometryCheck), training
// (study::Training), the montage's go/no-go (study::MontageCheck). The CLI and the console are
// thin fronts over the same jobs.
//
//   open(config) -> Result<unique_ptr<Job>>   loads the files, opens the devices (refusals and
//                                             bad files are errors; nothing has moved yet)
//   start()      -> Result<Outcome>           runs the job on the calling thread; once
//   abort(), emergencyStop(), releaseStop(), stopEngaged(), progress()
//                                             thread-safe, from any thread, before, during or
//                                             after start()
//   observers                                 told on the job's thread (the one in start())
//
// The emergency stop of a job that moves the arm engages the arm's latch and holds every servo
// where it is *from the calling thread* before it returns (robot::Arm::emergencyStop): it never
// waits for the job's thread. A job that touches no actuator ends as if aborted.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>

namespace sabci::study {

enum class JobKind { kRun, kGeometryCheck, kTraining, kMontageCheck, kTimingCheck, kSimulatedDataset, kDatasetEvaluation };
const char* jobKindName(JobKind k);

// A snapshot for a progress bar: `done` of `total` steps (total 0: not known yet).
struct JobProgress {
  int done = 0, total = 0;
  std::string step;  // what is being done now, as people say it
  bool stop_engaged = false;
};

class Job {
 public:
  virtual ~Job() = default;
  virtual JobKind kind() const = 0;
  virtual bool movesArm() const = 0;  // whether its stop holds an arm
  virtual void abort() = 0;
  virtual void emergencyStop() = 0;
  virtual void releaseStop() = 0;
  virtual bool stopEngaged() const = 0;
  virtual JobProgress jobProgress() const = 0;
};

// The one current job of a front end (the console has at most one at a time, whatever window
// started it): every Stop, Esc and Space reaches it. Thread-safe.
class JobSlot {
 public:
  // Takes the slot for `job`; false (and nothing changes) while another job holds it.
  bool take(std::shared_ptr<Job> job);
  // Gives the slot back if `job` holds it.
  void release(const Job* job);
  std::shared_ptr<Job> current() const;
  bool busy() const { return current() != nullptr; }
  // The current job's emergency stop; false when no job is going.
  bool emergencyStop();

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<Job> job_;
};

}  // namespace sabci::study
