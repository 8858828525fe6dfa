#pragma once
// The arm on a servo bus: joint goals -> ticks within limits, one SYNC_WRITE of goal position
// and moving speed for all joints, waits for a goal by polling present positions, gripper,
// torque, and an emergency stop that halts motion at once from any thread. Nothing leaves for
// a goal outside the joint limits, the servo range, or the workspace (effector and elbow above
// the table).
#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/common/vocabulary.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/robot/servo_bus.hpp"
#include "sabci/robot/stop_latch.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::robot {

struct ArmSettings {
  double table_z_mm = -49.0;     // workspace floor: the table surface, in the robot frame
  double speed_dps = 60.0;       // joint speed of the joint that moves furthest
  int tolerance_ticks = 4;       // "reached"
  time::Nanos poll_period = std::chrono::milliseconds(20);
  time::Nanos move_timeout = std::chrono::seconds(10);  // at least; a slow move's wait allows 3 x its time + 1 s
  // A wait gives up (and fails safe) after this many polls in a row without a valid reply
  // (each poll already retried by the bus); one lost reply does not end a move.
  int poll_failures = 3;
  // A move starts from the servos' latest position read if it is at most this old (the device
  // monitor reads them every 50 ms during a run; a wait's last poll ends each move), else from a
  // read made for it: a decision then reaches the wire without four reads first.
  time::Nanos state_fresh = std::chrono::milliseconds(100);
  // A hold (the stop, the fail-safe) first gives every servo its latest fresh position as its goal,
  // before any read: a servo that does not answer cannot delay it (bench_stop_latency). false: the
  // hold reads every servo first (the peer in the bench).
  bool hold_from_latest = true;
};

struct ServoState {
  int id = 0;
  std::string joint;
  int position = 0;  // ticks
  int goal = 0;
  int speed = 0;
  int load = 0;  // signed, 0.1 % of max torque
  int voltage_dv = 0;
  int temperature_c = 0;
  bool torque = false;
  bool moving = false;
  std::uint8_t error = 0;
};

// The arm's first movement after a command (docs/timing.md, the loop to the arm): the first poll
// of a wait whose read-back position of some servo has left where the move started from by
// kMotionTicks or more, stamped when that read returned.
struct ArmMotion {
  double time_s = 0;                             // the arm's clock, as ArmCommand::time_s
  std::vector<std::pair<int, int>> from_ticks;   // (id, ticks) where the servos were
  std::vector<std::pair<int, int>> at_ticks;     // (id, ticks) as read then
};
inline constexpr int kMotionTicks = 2;  // 0.6°: more than a still servo's read-back wanders

// One command sent (for the robot log).
struct ArmCommand {
  double time_s;  // the arm's clock: during a run, session time (time/clock.hpp)
  ArmCommandKind kind;
  kinematics::ArmAngles urdf_q{};
  std::vector<std::pair<int, int>> goal_ticks;  // (id, ticks)
  std::uint64_t seq = 0;                         // the order the commands left in (0, 1, ...)
  // A move's goal as the arm publishes it (its model's, so that no listener solves kinematics):
  // the paper's Table II joint angles (radians) and where it puts the effector (mm, robot frame).
  kinematics::ArmAngles table2_rad{};
  Eigen::Vector3d effector_mm = Eigen::Vector3d::Zero();
};

class Arm {
 public:
  Arm(ServoBus& bus, const kinematics::ArmModel& model, const rig::Rig& rig, time::Clock& clock, ArmSettings s = {});

  // Ping every servo and check it is an AX-18A; servos in alarm shutdown are recovered.
  Status connect();
  Result<std::vector<ServoState>> readState();
  Result<kinematics::ArmAngles> readJoints();  // present positions as URDF angles of J0, J2, J3
  // Every servo's present position read now (kept for the next move: ArmSettings::state_fresh).
  Status refreshPositions();
  // How old the oldest servo's latest position read is (a large value before the first).
  time::Nanos stateAge() const;

  Status setTorque(bool on);
  // Refused (kRefused) before any byte is sent if a joint is out of its limits, a tick value out
  // of range, or the effector/elbow below the table.
  //
  // Fails safe: any bus or servo error (kIo, kTimeout, kProtocol, kDevice) during a move, a
  // gripper command or a wait holds every servo where it is (goal = position read back), or turns
  // a servo's torque off where it no longer answers; the error returned says so ("...; arm held").
  // A move always starts from positions read back, never from an assumed pose.
  Status moveJoints(const kinematics::ArmAngles& urdf_q, double wrist_rad = 0.0, double speed_dps = 0.0);
  Status moveTo(const Eigen::Vector3d& target_mm, double speed_dps = 0.0);
  Status home(double speed_dps = 0.0);  // the paper's home [0, 155.5, 284.3] mm
  Status gripper(bool close);
  // A wait for the goal as polls: begin, then one poll per poll period until it answers true
  // (every servo within tolerance of its goal) or an error (the emergency stop, the move
  // timeout, `poll_failures` polls in a row without a valid reply, a servo error), after which
  // the arm has failed safe. Tasks run as clock events poll (robot/arm_task); a caller that owns
  // the timeline blocks in robot::waitUntilReached. The arm never runs the clock.
  struct Wait {
    time::Nanos deadline{}, timeout{};
    int tolerance = 0, failed_polls = 0;
    std::string lagging;
    std::map<int, int> start;  // where the servos were when the wait began (their latest reads)
    bool moved = false;        // the first movement was told (addMotionListener)
  };
  Wait beginWait(time::Nanos timeout = time::Nanos::zero(), int tolerance_ticks = 0) const;
  Result<bool> pollWait(Wait& w);
  // Rewrite the torque limit of servos in alarm shutdown (overload, overheating).
  Status recover();
  // Hold every servo where it is now (torque off for one that cannot be read); the count held.
  // What the fail-safe and the emergency stop both do.
  int holdWhereItIs();
  std::int64_t faults() const { return faults_.load(); }  // fail-safe holds so far

  // The one emergency stop (CLI Ctrl-C, the console's button and keys, `sabci-cli robot`).
  // Thread-safe. Engages the latch on the bus (StopLatch: from then on no goal, speed or
  // torque-on write reaches a servo, whatever thread sends it, until releaseStop()), ends a wait
  // at once, and holds every servo where it is (goal = present position), or turns its torque off
  // if it cannot be read.
  void emergencyStop();
  // Async-signal-safe (a SIGINT handler may call it): only engages the latch, so every later
  // command is refused and a wait ends within one poll period; the caller then holds the arm
  // with emergencyStop() from normal code.
  void requestStop() noexcept { bus_.request(); }
  void releaseStop() { bus_.release(); }
  bool stopEngaged() const noexcept { return bus_.engaged(); }
  // The bus as the arm sends on it: behind the stop latch. Nothing else in sabci writes to servos.
  StopLatch& bus() { return bus_; }

  const std::vector<rig::Servo>& servos() const { return servos_; }
  const kinematics::ArmModel& model() const { return model_; }
  const ArmSettings& settings() const { return settings_; }
  time::Clock& clock() const { return clock_; }
  // Told of every command sent (robot log, the simulated world, the GUI), in the order the
  // commands left (ArmCommand::seq), from a queue outside the lock that sends bytes: a listener
  // that writes to disk never delays a stop. Called on a thread that sent a command (usually the
  // one that sent this one; a command sent while another thread is telling is told by that one).
  // A listener must not call the arm. Add before the session starts.
  void addCommandListener(std::function<void(const ArmCommand&)> f) { listeners_.push_back(std::move(f)); }
  // Told of each wait's first movement (ArmMotion), on the thread that polls. Add before the
  // session starts; a listener must not call the arm.
  void addMotionListener(std::function<void(const ArmMotion&)> f) { motion_listeners_.push_back(std::move(f)); }

  // Checks a goal without sending it (the planner uses this for every waypoint).
  Status checkGoal(const kinematics::ArmAngles& urdf_q, double wrist_rad) const;
  static Eigen::Vector3d homeMm() { return {0.0, 155.5, 284.3}; }

 private:
  void post(ArmCommand c);  // under send_mutex_: queued with its sequence number
  void deliver();           // outside it: the queue to the listeners, in order
  void tell(ArmCommand c);  // a command that sent no bytes of its own: post, then deliver
  Status moveJointsOnce(const kinematics::ArmAngles& urdf_q, double wrist_rad, double speed_dps);
  Status gripperOnce(bool close);
  Result<bool> pollOnce(Wait& w);
  // Present positions as read, kept for the next move's start (ArmSettings::state_fresh).
  struct Latest {
    int ticks = 0;
    std::uint8_t error = 0;
    time::Nanos at{};
  };
  Result<ServoReply> readPosition(ServoBus& bus, int id);
  void remember(int id, int ticks, std::uint8_t error);
  std::optional<Latest> latest(int id) const;  // only if fresh
  Status failSafe(Status s);  // holds the arm on a bus/servo error and says so
  int holdOn(ServoBus& bus);  // holdWhereItIs on `bus` (the latch's inner bus during a stop)
  std::vector<std::pair<int, int>> goals() const;
  Status deviceError(const rig::Servo& s, std::uint8_t error) const;
  const rig::Servo* servo(const std::string& joint) const;
  StopLatch bus_;
  const kinematics::ArmModel& model_;
  kinematics::CgaIk ik_;
  time::Clock& clock_;
  ArmSettings settings_;
  std::vector<rig::Servo> servos_;
  std::mutex send_mutex_;                    // a goal sent and told, or the stop: one at a time
  mutable std::mutex goals_mutex_;           // a stop's hold may come from another thread
  std::vector<std::pair<int, int>> goals_;  // last commanded (id, ticks)
  time::Nanos move_timeout_ = std::chrono::seconds(10);  // the last move's: its time at its speed, x3 + 1 s
  std::atomic<std::int64_t> faults_{0};
  mutable std::mutex latest_mutex_;  // a stop's hold reads positions from another thread
  std::map<int, Latest> latest_;
  std::vector<std::function<void(const ArmCommand&)>> listeners_;
  std::vector<std::function<void(const ArmMotion&)>> motion_listeners_;
  std::mutex queue_mutex_;   // the commands told next
  std::vector<ArmCommand> queue_;
  std::uint64_t next_seq_ = 0;
  std::mutex deliver_mutex_;  // one thread tells at a time, so in order
};

// Blocks until the arm reaches its goal (Arm::beginWait/pollWait), running the arm's clock
// between polls on the calling thread (sleeping on a SystemClock, jumping on a VirtualClock): for
// a caller that owns that clock's timeline (CLI commands, the geometry check's job). Refused
// (kRefused, nothing sent) inside one of the clock's own events, whose run it would stall.
Status waitUntilReached(Arm& arm, time::Nanos timeout = time::Nanos::zero(), int tolerance_ticks = 0);

}  // namespace sabci::robot
