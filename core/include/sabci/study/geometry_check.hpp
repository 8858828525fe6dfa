#pragma once
// The arm's geometry check as a Job (study/job.hpp; robot/geometry_check for what it measures):
// `sabci-cli robot check-geometry` and the console's dialog are fronts over it.
//
// open() loads the rig's arm model and plans every pose (a pose the arm cannot reach refuses the
// whole check) without touching a device; start() opens the rig's servo bus (no EEG, no camera),
// visits the poses on the calling thread and returns the readings. emergencyStop() (and abort(),
// which is the same for a job that moves the arm) engages the arm's latch and holds every servo
// where it is from the calling thread, before it returns, whether the arm is moving, waiting at a
// pose, or still being opened (then it is held as soon as it is open and nothing moves).
#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/robot/geometry_check.hpp"
#include "sabci/station/station.hpp"
#include "sabci/study/job.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::study {

struct GeometryCheckConfig {
  rig::Rig rig;                                // its robot (sim | dynamixel:DEV@BAUD), servos and URDF
  std::chrono::microseconds reply_timeout{0};  // per bus attempt; 0: the bus's default (20 ms)
  double speed_dps = 0;                        // joint speed; 0: the arm's default (60 °/s)
  double clearance_mm = 20;                    // height of the table poses above the table
  // Wait at each pose until next() (the experimenter measures the tool point there).
  bool step = false;
  // A clock the caller owns and the simulated servos share (tests on a VirtualClock); else the
  // job's own SystemClock.
  time::Clock* clock = nullptr;
};

class GeometryObserver {
 public:
  virtual ~GeometryObserver() = default;
  // The devices are open / about to close (on the job's thread; tests tap and inspect the
  // simulated servos here). Both are told whenever the bus opened, also after a stop.
  virtual void onOpened(station::Station&) {}
  virtual void onClosing(station::Station&) {}
  // The arm is at pose `index` of `total` and was read back (in step mode: waiting for next()).
  virtual void onPose(const robot::GeometryReading&, std::size_t /*index*/, std::size_t /*total*/) {}
};

class GeometryCheck final : public Job {
 public:
  // Throws LoadError for a bad URDF; an unreachable pose is an error.
  static Result<std::unique_ptr<GeometryCheck>> open(const GeometryCheckConfig& config);
  ~GeometryCheck() override;

  const std::vector<robot::GeometryPose>& poses() const { return plan_.poses; }
  void addObserver(GeometryObserver* o);  // before start()
  // Runs the whole check on the calling thread. Once.
  Result<std::vector<robot::GeometryReading>> start();
  // Step mode: leave the pose the arm waits at for the next one.
  void next();
  bool waitingAtPose() const;

  JobKind kind() const override { return JobKind::kGeometryCheck; }
  bool movesArm() const override { return true; }
  void abort() override { emergencyStop(); }
  void emergencyStop() override;
  void releaseStop() override;
  bool stopEngaged() const override;
  JobProgress jobProgress() const override;

 private:
  explicit GeometryCheck(const GeometryCheckConfig& c);
  Status atPose(const robot::GeometryReading& r, std::size_t index);
  GeometryCheckConfig config_;
  std::unique_ptr<kinematics::ArmModel> model_;
  robot::GeometryPlan plan_;
  std::unique_ptr<time::Clock> own_clock_;
  time::Clock* clock_ = nullptr;
  std::vector<GeometryObserver*> observers_;
  bool started_ = false;

  mutable std::mutex mutex_;  // guards what follows
  std::condition_variable wake_;
  robot::Arm* arm_ = nullptr;  // while the station is open
  bool stop_ = false, waiting_ = false, go_on_ = false;
  int done_ = 0;
  std::string step_;
};

}  // namespace sabci::study
