#include "sabci/study/job.hpp"

namespace sabci::study {

const char* jobKindName(JobKind k) {
  switch (k) {
    case JobKind::kRun:
      return "run";
    case JobKind::kGeometryCheck:
      return "geometry check";
    case JobKind::kTraining:
      return "training";
    case JobKind::kMontageCheck:
      return "montage check";
    case JobKind::kTimingCheck:
      return "timing check";
    case JobKind::kSimulatedDataset:
      return "simulated dataset";
    case JobKind::kDatasetEvaluation:
      return "dataset evaluation";
  }
  return "job";
}

bool JobSlot::take(std::shared_ptr<Job> job) {
  std::lock_guard lock(mutex_);
  if (job_ || !job) return false;
  job_ = std::move(job);
  return true;
}

void JobSlot::release(const Job* job) {
  std::lock_guard lock(mutex_);
  if (job_.get() == job) job_.reset();
}

std::shared_ptr<Job> JobSlot::current() const {
  std::lock_guard lock(mutex_);
  return job_;
}

bool JobSlot::emergencyStop() {
  // outside the lock: the stop holds the arm, which takes a few bus transactions
  const std::shared_ptr<Job> job = current();
  if (!job) return false;
  job->emergencyStop();
  return true;
}

}  // namespace sabci::study
