#include "sabci/robot/arm.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "sabci/common/format.hpp"
#include "sabci/common/log.hpp"
#include "sabci/kinematics/servo_ticks.hpp"
#include "sabci/robot/ax18a.hpp"

namespace sabci::robot {

namespace p1 = protocol1;
using kinematics::ArmAngles;
using kinematics::JointIndex;

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
std::uint8_t u8(int id) { return static_cast<std::uint8_t>(id); }
}  // namespace

Arm::Arm(ServoBus& bus, const kinematics::ArmModel& model, const rig::Rig& rig, time::Clock& clock, ArmSettings s)
    : bus_(bus), model_(model), ik_(model), clock_(clock), settings_(s), move_timeout_(s.move_timeout) {
  std::vector<std::string> joints{model.jointName(kinematics::kJ0), model.jointName(kinematics::kJ2),
                                  model.jointName(kinematics::kJ3)};
  if (!model.wristJoint().empty()) joints.push_back(model.wristJoint());
  if (!model.gripperJoint().empty()) joints.push_back(model.gripperJoint());
  for (const auto& j : joints)
    if (const rig::Servo* sv = rig.servoForJoint(j)) servos_.push_back(*sv);
}

const rig::Servo* Arm::servo(const std::string& joint) const {
  for (const auto& s : servos_)
    if (s.joint == joint) return &s;
  return nullptr;
}

Status Arm::deviceError(const rig::Servo& s, std::uint8_t error) const {
  return makeError(ErrorCode::kDevice, "servo " + std::to_string(s.id) + " (" + s.joint + "): " + p1::describeErrors(error));
}

void Arm::post(ArmCommand c) {
  std::lock_guard lock(queue_mutex_);
  c.seq = next_seq_++;
  // bounded: commands leave a few times a second and are told at once; a listener stuck for good
  // must not make the arm grow without end (the oldest untold are dropped, with a warning)
  constexpr std::size_t kMaxUntold = 4096;
  if (queue_.size() >= kMaxUntold) {
    log::warn("robot", "arm listeners are ", queue_.size(), " commands behind: dropping the oldest");
    queue_.erase(queue_.begin());
  }
  queue_.push_back(std::move(c));
}

void Arm::tell(ArmCommand c) {
  {
    std::lock_guard send(send_mutex_);  // in order with the commands sent
    post(std::move(c));
  }
  deliver();
}

void Arm::deliver() {
  // Whoever holds deliver_mutex_ tells everything queued, in order, and looks again after letting
  // go: a command queued meanwhile is told by it or by the thread that queued it, never lost.
  std::vector<ArmCommand> batch;
  for (;;) {
    std::unique_lock tell(deliver_mutex_, std::try_to_lock);
    if (!tell) return;
    for (;;) {
      {
        std::lock_guard lock(queue_mutex_);
        batch.swap(queue_);
        queue_.clear();
      }
      if (batch.empty()) break;
      for (const auto& c : batch)
        for (const auto& f : listeners_) f(c);
      batch.clear();
    }
    tell.unlock();
    std::lock_guard lock(queue_mutex_);
    if (queue_.empty()) return;
  }
}

Status Arm::connect() {
  for (const auto& s : servos_) {
    auto pong = bus_.ping(u8(s.id));
    if (!pong) return makeError(pong.error().code, pong.error().message + " (" + s.joint + ")");
    auto model = bus_.read(u8(s.id), ax18a::kModelNumberAddr, 2);
    if (!model) return model.error();
    const int number = p1::word(model->params);
    if (number != ax18a::kModelNumber)
      return makeError(ErrorCode::kDevice, "servo " + std::to_string(s.id) + " (" + s.joint + ") is model " +
                                               std::to_string(number) + ", not an AX-18A (" +
                                               std::to_string(ax18a::kModelNumber) + ")");
    if (pong->error & p1::kShutdownErrors) {
      log::warn("robot", "servo ", s.id, " (", s.joint, ") in alarm shutdown (", p1::describeErrors(pong->error),
                "): recovering");
      if (Status r = recover(); !r) return r;
    }
  }
  log::info("robot", "arm connected on ", bus_.describe(), ": ", servos_.size(), " servos");
  return {};
}

Result<std::vector<ServoState>> Arm::readState() {
  std::vector<ServoState> out;
  for (const auto& s : servos_) {
    // One READ of addresses 24..47: torque enable through moving.
    auto r = bus_.read(u8(s.id), ax18a::kTorqueEnable, 24);
    if (!r) return r.error();
    const auto& b = r->params;
    auto at = [&](int address) { return b[address - ax18a::kTorqueEnable]; };
    auto word = [&](int address) { return p1::word(b, address - ax18a::kTorqueEnable); };
    ServoState st;
    st.id = s.id;
    st.joint = s.joint;
    st.torque = at(ax18a::kTorqueEnable) != 0;
    st.goal = word(ax18a::kGoalPosition);
    st.position = word(ax18a::kPresentPosition);
    const int speed = word(ax18a::kPresentSpeed), load = word(ax18a::kPresentLoad);
    st.speed = (speed & ax18a::kLoadDirectionBit) ? -(speed & 0x3FF) : (speed & 0x3FF);
    st.load = (load & ax18a::kLoadDirectionBit) ? -(load & 0x3FF) : (load & 0x3FF);
    st.voltage_dv = at(ax18a::kPresentVoltage);
    st.temperature_c = at(ax18a::kPresentTemperature);
    st.moving = at(ax18a::kMoving) != 0;
    st.error = r->error;
    remember(s.id, st.position, r->error);
    out.push_back(st);
  }
  return out;
}

Result<ArmAngles> Arm::readJoints() {
  ArmAngles q{};
  for (int k = 0; k < 3; ++k) {
    const rig::Servo* s = servo(model_.jointName(static_cast<JointIndex>(k)));
    if (!s) return makeError(ErrorCode::kBadInput, "no servo for joint " + model_.jointName(static_cast<JointIndex>(k)));
    auto r = readPosition(bus_, s->id);
    if (!r) return r.error();
    q[k] = kinematics::ticksToAngle(p1::word(r->params), *s);
  }
  return q;
}

Status Arm::refreshPositions() {
  for (const auto& s : servos_) {
    auto r = readPosition(bus_, s.id);
    if (!r) return r.error();
  }
  return {};
}

time::Nanos Arm::stateAge() const {
  std::lock_guard lock(latest_mutex_);
  const time::Nanos now = clock_.now();
  time::Nanos oldest = now;
  for (const auto& s : servos_) {
    const auto it = latest_.find(s.id);
    if (it == latest_.end() || it->second.at > now) return time::Nanos::max();  // none, or from before session zero
    oldest = std::min(oldest, it->second.at);
  }
  return now - oldest;
}

Status Arm::setTorque(bool on) {
  if (on && bus_.engaged()) return makeError(ErrorCode::kRefused, "emergency stop engaged");
  const std::uint8_t v = on ? 1 : 0;
  for (const auto& s : servos_) {
    auto r = bus_.write(u8(s.id), ax18a::kTorqueEnable, std::span(&v, 1));
    if (!r) return r.error();
    if (r->error) return deviceError(s, r->error);
  }
  tell({clock_.nowSeconds(), on ? ArmCommandKind::kTorqueOn : ArmCommandKind::kTorqueOff, {}, {}});
  return {};
}

Status Arm::checkGoal(const ArmAngles& q, double wrist) const {
  for (int k = 0; k < 3; ++k) {
    const auto& j = model_.solvedJoint(static_cast<JointIndex>(k));
    if (!(q[k] >= j.lower_rad - 1e-9 && q[k] <= j.upper_rad + 1e-9)) {
      char b[160];
      std::snprintf(b, sizeof b, "%s = %.1f° is outside its limits [%.1f, %.1f]°", j.name.c_str(), q[k] * kDeg,
                    j.lower_rad * kDeg, j.upper_rad * kDeg);
      return makeError(ErrorCode::kRefused, b);
    }
    const rig::Servo* s = servo(j.name);
    if (!s) return makeError(ErrorCode::kBadInput, "the rig has no servo for joint " + j.name);
    if (!kinematics::angleToTicks(q[k], *s))
      return makeError(ErrorCode::kRefused, j.name + " goal is outside servo " + std::to_string(s->id) + "'s range");
  }
  if (!std::isfinite(wrist)) return makeError(ErrorCode::kRefused, "wrist angle is not finite");
  const kinematics::ArmPoints p = model_.points(q, wrist);
  if (p.e.z() < settings_.table_z_mm - 1e-6 || p.j3.z() < settings_.table_z_mm - 1e-6) {
    char b[160];
    std::snprintf(b, sizeof b, "goal puts the %s at z = %.1f mm, below the table (z = %.1f mm)",
                  p.e.z() < settings_.table_z_mm ? "effector" : "elbow", std::min(p.e.z(), p.j3.z()),
                  settings_.table_z_mm);
    return makeError(ErrorCode::kRefused, b);
  }
  return {};
}

namespace {
bool isFault(ErrorCode c) {
  return c == ErrorCode::kIo || c == ErrorCode::kTimeout || c == ErrorCode::kProtocol || c == ErrorCode::kDevice;
}
}  // namespace

Status Arm::failSafe(Status s) {
  if (s || !isFault(s.error().code) || bus_.engaged()) return s;  // refusals sent nothing; a stop holds already
  ++faults_;
  const int held = holdWhereItIs(), all = static_cast<int>(servos_.size());
  const std::string message = s.error().message + "; arm held" +
                              (held == all ? std::string()
                                           : " (" + std::to_string(held) + " of " + std::to_string(all) +
                                                 " servos holding, the rest torque off)");
  log::error("robot", message);
  tell({clock_.nowSeconds(), ArmCommandKind::kHold, {}, {}});
  return makeError(s.error().code, message);
}

Status Arm::moveJoints(const ArmAngles& q, double wrist, double speed_dps) {
  return failSafe(moveJointsOnce(q, wrist, speed_dps));
}

Status Arm::gripper(bool close) { return failSafe(gripperOnce(close)); }


Status Arm::moveJointsOnce(const ArmAngles& q, double wrist, double speed_dps) {
  if (bus_.engaged()) return makeError(ErrorCode::kRefused, "emergency stop engaged");
  if (Status ok = checkGoal(q, wrist); !ok) return ok;
  if (!(speed_dps >= 0) || speed_dps > ax18a::kMaxSpeedDps)  // NaN included
    return makeError(ErrorCode::kRefused, "speed " + decimal(speed_dps) + " °/s: the AX-18A's joint speed is 0 < speed <= " +
                                              decimal(ax18a::kMaxSpeedDps) + " °/s (97 rpm with no load)");
  if (speed_dps == 0) speed_dps = settings_.speed_dps;
  struct Goal {
    const rig::Servo* servo;
    int ticks;
    int from;
  };
  std::vector<Goal> goals;
  for (int k = 0; k < 4; ++k) {
    const std::string& name = k < 3 ? model_.jointName(static_cast<JointIndex>(k)) : model_.wristJoint();
    const rig::Servo* s = name.empty() ? nullptr : servo(name);
    if (!s) continue;
    const auto t = kinematics::angleToTicks(k < 3 ? q[k] : wrist, *s);
    if (!t) return makeError(ErrorCode::kRefused, name + " goal is outside servo " + std::to_string(s->id) + "'s range");
    // Never command before a valid state was read: the latest read if it is fresh (the device
    // monitor keeps it so between tasks, a wait's last poll at the end of one), else read now.
    std::optional<Latest> from = latest(s->id);
    if (!from) {
      auto now = readPosition(bus_, s->id);
      if (!now) return now.error();
      from = Latest{p1::word(now->params), now->error, clock_.now()};
    }
    if (from->error & p1::kShutdownErrors) return deviceError(*s, from->error);
    goals.push_back({s, *t, from->ticks});
  }
  // Coordinated motion: every joint arrives at once; the one moving furthest at speed_dps.
  int longest = 1;
  for (const auto& g : goals) longest = std::max(longest, std::abs(g.ticks - g.from));
  const double units_max = speed_dps / 6.0 / ax18a::kRpmPerSpeedUnit;
  // How long the move takes at that speed: a wait for it allows three times as long and a second
  // (a slow move is not cut off by the default timeout; the 10 s floor stays for short ones).
  const double expected_s = longest * kinematics::kDegPerTick / speed_dps;
  std::vector<p1::SyncEntry> entries;
  for (const auto& g : goals) {
    const int units = std::clamp(static_cast<int>(std::lround(units_max * std::abs(g.ticks - g.from) / longest)), 1,
                                 ax18a::kMaxWord);
    p1::Bytes data;
    p1::putWord(data, g.ticks);
    p1::putWord(data, units);
    entries.push_back({u8(g.servo->id), data});
  }
  // The latch refuses this if a stop was engaged since the check above (from another thread).
  // Sent and queued under one lock with the stop: the listeners (the robot log) hear the commands
  // in the order they left, so a move sent before the hold is never logged after the stop; they
  // are told outside the lock (deliver), so that none of them delays a stop.
  {
    std::lock_guard send(send_mutex_);
    if (Status s = bus_.syncWrite(ax18a::kGoalPosition, 4, entries); !s) return s;
    std::vector<std::pair<int, int>> sent;
    for (const auto& g : goals) sent.emplace_back(g.servo->id, g.ticks);
    {
      std::lock_guard lock(goals_mutex_);
      goals_ = sent;
      move_timeout_ = std::max(settings_.move_timeout, time::fromSeconds(3.0 * expected_s + 1.0));
    }
    ArmCommand c{clock_.nowSeconds(), ArmCommandKind::kMove, q, sent};
    c.table2_rad = model_.toTable2(q);
    c.effector_mm = model_.effector(q, wrist);
    post(std::move(c));
  }
  deliver();
  return {};
}

Status Arm::moveTo(const Eigen::Vector3d& target, double speed_dps) {
  const auto sol = ik_.solveAny(target);
  if (!sol) return sol.error();
  return moveJoints(sol->urdf_q, 0.0, speed_dps);
}

Status Arm::home(double speed_dps) { return moveTo(homeMm(), speed_dps); }

Status Arm::gripperOnce(bool close) {
  if (bus_.engaged()) return makeError(ErrorCode::kRefused, "emergency stop engaged");
  const rig::Servo* s = model_.gripperJoint().empty() ? nullptr : servo(model_.gripperJoint());
  if (!s) return makeError(ErrorCode::kBadInput, "the arm has no gripper servo");
  const double angle = close ? model_.gripperUpper() : model_.gripperLower();
  const auto ticks = kinematics::angleToTicks(angle, *s);
  if (!ticks) return makeError(ErrorCode::kRefused, "gripper goal outside the servo's range");
  p1::Bytes data;
  p1::putWord(data, *ticks);
  {
    std::lock_guard send(send_mutex_);  // in order with a stop (moveJointsOnce)
    auto r = bus_.write(u8(s->id), ax18a::kGoalPosition, data);
    if (!r) return r.error();
    if (r->error) return deviceError(*s, r->error);
    const std::vector<std::pair<int, int>> sent{{s->id, *ticks}};
    {
      std::lock_guard lock(goals_mutex_);
      goals_ = sent;
      move_timeout_ = settings_.move_timeout;
    }
    post({clock_.nowSeconds(), close ? ArmCommandKind::kGripperClose : ArmCommandKind::kGripperOpen, {}, sent});
  }
  deliver();
  return {};
}

Arm::Wait Arm::beginWait(time::Nanos timeout, int tolerance) const {
  Wait w;
  {
    std::lock_guard lock(goals_mutex_);
    w.timeout = timeout > time::Nanos::zero() ? timeout : move_timeout_;
  }
  w.tolerance = tolerance > 0 ? tolerance : settings_.tolerance_ticks;
  w.deadline = clock_.now() + w.timeout;
  {
    std::lock_guard lock(latest_mutex_);
    for (const auto& [id, l] : latest_) w.start[id] = l.ticks;
  }
  return w;
}

Result<bool> Arm::pollWait(Wait& w) {
  auto r = pollOnce(w);
  if (!r) return failSafe(Status(r.error())).error();
  return r;
}

Result<bool> Arm::pollOnce(Wait& w) {
  if (bus_.engaged()) return makeError(ErrorCode::kAborted, "emergency stop");
  bool all = true;
  std::optional<ArmMotion> motion;
  for (const auto& [id, goal] : goals()) {
    auto r = readPosition(bus_, id);
    if (!r) {
      if (++w.failed_polls >= settings_.poll_failures)
        return makeError(r.error().code, r.error().message + " (" + std::to_string(w.failed_polls) + " polls in a row)");
      return false;  // one lost reply does not end a move
    }
    for (const auto& s : servos_)
      if (s.id == id && (r->error & p1::kShutdownErrors)) return deviceError(s, r->error).error();
    const int at = p1::word(r->params);
    if (const auto s = w.start.find(id); !w.moved && s != w.start.end() && std::abs(at - s->second) >= kMotionTicks) {
      if (!motion) motion.emplace();
      motion->time_s = clock_.nowSeconds();  // when this read returned
      motion->from_ticks.emplace_back(id, s->second);
      motion->at_ticks.emplace_back(id, at);
    }
    if (std::abs(at - goal) > w.tolerance) {
      all = false;
      w.lagging = "servo " + std::to_string(id) + " at " + std::to_string(at) + " ticks, goal " + std::to_string(goal);
    }
  }
  w.failed_polls = 0;
  if (motion) {
    w.moved = true;
    for (const auto& f : motion_listeners_) f(*motion);
  }
  if (all) return true;
  if (clock_.now() >= w.deadline)
    return makeError(ErrorCode::kTimeout,
                     "goal not reached in " + decimal(time::toSeconds(w.timeout), 1) + " s: " + w.lagging);
  return false;
}

Status waitUntilReached(Arm& arm, time::Nanos timeout, int tolerance) {
  time::Clock& clock = arm.clock();
  if (clock.runningHere())
    return makeError(ErrorCode::kRefused, "a blocking wait inside one of the clock's own events would stall it "
                                          "(poll with Arm::pollWait from events)");
  Arm::Wait w = arm.beginWait(timeout, tolerance);
  for (;;) {
    auto r = arm.pollWait(w);  // fails safe on an error
    if (!r) return r.error();
    if (*r) return {};
    clock.runUntil(clock.now() + arm.settings().poll_period);  // sleeps (SystemClock) or advances (VirtualClock)
  }
}

Result<ServoReply> Arm::readPosition(ServoBus& bus, int id) {
  auto r = bus.read(u8(id), ax18a::kPresentPosition, 2);
  if (r && r->params.size() >= 2) remember(id, p1::word(r->params), r->error);
  return r;
}

void Arm::remember(int id, int ticks, std::uint8_t error) {
  std::lock_guard lock(latest_mutex_);
  latest_[id] = Latest{ticks, error, clock_.now()};
}

std::optional<Arm::Latest> Arm::latest(int id) const {
  std::lock_guard lock(latest_mutex_);
  const auto it = latest_.find(id);
  if (it == latest_.end()) return std::nullopt;
  const time::Nanos age = clock_.now() - it->second.at;
  if (age < time::Nanos::zero() || age > settings_.state_fresh) return std::nullopt;  // < 0: stamped before session zero
  return it->second;
}

Status Arm::recover() {
  for (const auto& s : servos_) {
    auto state = bus_.read(u8(s.id), ax18a::kMaxTorque, 2);
    if (!state) return state.error();
    if (!(state->error & p1::kShutdownErrors)) continue;
    // The shutdown set the torque limit to 0; writing it back re-arms the servo.
    auto w = bus_.write(u8(s.id), ax18a::kTorqueLimit, state->params);
    if (!w) return w.error();
    auto check = bus_.ping(u8(s.id));
    if (!check) return check.error();
    if (check->error & p1::kShutdownErrors) return deviceError(s, check->error);
    log::info("robot", "servo ", s.id, " (", s.joint, ") recovered: torque limit rewritten");
  }
  return {};
}

std::vector<std::pair<int, int>> Arm::goals() const {
  std::lock_guard lock(goals_mutex_);
  return goals_;
}

int Arm::holdWhereItIs() {
  if (!bus_.engaged()) return holdOn(bus_);
  // A stop is engaged (requestStop, or a stop from another thread): the latch would refuse the
  // hold's SYNC_WRITE, and a move in flight would run to its goal. Hold behind it, as the stop does.
  int held = 0;
  bus_.engage([&](ServoBus& behind) { held = holdOn(behind); });
  return held;
}

int Arm::holdOn(ServoBus& bus) {
  // 1. At once, before any read: every servo whose position was read lately (a wait polls every
  //    20 ms; the device monitor every 50 ms between tasks) is given it as its goal. A servo that
  //    does not answer would otherwise delay the hold by its read's retries (3 x the timeout).
  std::vector<p1::SyncEntry> first;
  for (const auto& s : servos_)
    if (const std::optional<Latest> l = settings_.hold_from_latest ? latest(s.id) : std::nullopt) {
      p1::Bytes goal;
      p1::putWord(goal, l->ticks);
      first.push_back({u8(s.id), goal});
    }
  // Goal only (length 2): the speed each servo was given stays; the goal is where it is.
  if (!first.empty()) (void)bus.syncWrite(ax18a::kGoalPosition, 2, first);
  // 2. Then exactly where each servo is now (it moved on a little since its last read), or its
  //    torque off when it cannot be read.
  std::vector<p1::SyncEntry> hold;
  for (const auto& s : servos_) {
    auto r = readPosition(bus, s.id);
    if (r) {
      hold.push_back({u8(s.id), r->params});
    } else {
      const std::uint8_t off = 0;
      (void)bus.write(u8(s.id), ax18a::kTorqueEnable, std::span(&off, 1));
    }
  }
  if (!hold.empty()) (void)bus.syncWrite(ax18a::kGoalPosition, 2, hold);
  std::lock_guard lock(goals_mutex_);
  goals_.clear();
  for (const auto& h : hold) goals_.emplace_back(h.id, p1::word(h.data));
  return static_cast<int>(hold.size());
}

void Arm::emergencyStop() {
  bus_.request();      // refused from now on, before the hold's bytes
  clock_.interrupt();  // end a wait at once
  int held = 0;
  {
    std::lock_guard send(send_mutex_);  // a move on the wire is queued before the stop
    bus_.engage([&](ServoBus& behind) { held = holdOn(behind); });
    post({clock_.nowSeconds(), ArmCommandKind::kEmergencyStop, {}, {}});
  }
  deliver();
  log::warn("robot", "EMERGENCY STOP: ", held, " servos held in place");
}

}  // namespace sabci::robot
