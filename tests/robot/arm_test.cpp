// The arm over a real serial transport (a pty) and over the in-process simulated bus.
#include <gtest/gtest.h>

#include "support/sim_rig.hpp"

#include <fcntl.h>
#include <stdlib.h>

#include <mutex>
#include <random>
#include <thread>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/servo_ticks.hpp"
#include "sabci/robot/arm_task.hpp"
#include "sabci/robot/ax18a.hpp"
#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/pick_place.hpp"
#include "sabci/robot/pty_server.hpp"
#include "sabci/robot/serial_port.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/time/clock.hpp"

using namespace sabci;
using namespace sabci::robot;
using namespace std::chrono_literals;
namespace p1 = protocol1;

namespace {
const kinematics::ArmModel& model() { return test::armModel(); }
using test::simRig;
std::vector<std::uint8_t> rigIds() { return test::simServoIds(); }

// The real driver on one end of a pty, the simulated servos on the other.
struct PtyRig {
  time::SystemClock clock;
  SimulatedServoChain chain{clock, rigIds()};
  std::unique_ptr<PtyServoServer> server;
  std::thread thread;
  std::unique_ptr<DynamixelBus> bus;
  PtyRig() {
    auto s = PtyServoServer::open(chain);
    EXPECT_TRUE(s.ok());
    server = std::move(s.value());
    thread = std::thread([this] { server->serve(); });
    auto port = SerialPort::open(server->path(), 1000000);
    EXPECT_TRUE(port.ok()) << (port.ok() ? "" : port.error().message);
    bus = std::make_unique<DynamixelBus>(std::move(port.value()), BusTiming{std::chrono::microseconds(100000), 1});
  }
  ~PtyRig() {
    server->stop();
    thread.join();
  }
};
}  // namespace

TEST(ArmOverPty, ScanMoveAndConverge) {
  PtyRig rig;
  // scan: the five servos answer, an absent ID times out
  for (std::uint8_t id = 1; id <= 5; ++id) {
    const auto r = rig.bus->ping(id);
    ASSERT_TRUE(r.ok()) << "servo " << int(id) << ": " << r.error().message;
  }
  EXPECT_FALSE(rig.bus->ping(6).ok());

  Arm arm(*rig.bus, model(), simRig(), rig.clock, ArmSettings{.speed_dps = 400});
  ASSERT_TRUE(arm.connect().ok());
  std::mutex arrived_mutex;  // the pty server's thread applies the goals
  std::vector<std::pair<int, int>> arrived_on_server;
  rig.chain.onGoal([&](std::uint8_t id, int ticks) {
    std::lock_guard lock(arrived_mutex);
    arrived_on_server.emplace_back(id, ticks);
  });
  const Eigen::Vector3d target(0, 300, -49);
  const auto sol = kinematics::CgaIk(model()).solveAny(target);
  ASSERT_TRUE(sol.ok());
  ASSERT_TRUE(arm.moveTo(target).ok());
  ASSERT_TRUE(rig.bus->ping(1).ok());  // a round trip: the broadcast before it has been applied
  const std::vector<std::pair<int, int>> arrived = [&] {
    std::lock_guard lock(arrived_mutex);
    return arrived_on_server;
  }();
  // one SYNC_WRITE: the goals of J0, J2, J3, J4 arrive as the IK's ticks
  ASSERT_EQ(arrived.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    const rig::Servo* s = simRig().servoForJoint(model().jointName(static_cast<kinematics::JointIndex>(k)));
    EXPECT_EQ(arrived[k].first, s->id);
    EXPECT_EQ(arrived[k].second, *kinematics::angleToTicks(sol->urdf_q[k], *s));
  }
  const Status reached = waitUntilReached(arm, 5s);
  ASSERT_TRUE(reached.ok()) << reached.error().message;
  // "reached" is within 4 ticks; the servos go on to their goals (the simulated ones move with
  // the wall clock, so a loaded machine may read them mid-approach without this settling time)
  std::this_thread::sleep_for(300ms);
  const auto q = arm.readJoints();
  ASSERT_TRUE(q.ok());
  EXPECT_LT((model().effector(*q) - target).norm(), 3.0);  // within servo resolution (0.29°)
  EXPECT_GE(rig.bus->counters().timeouts, 2u);             // the absent ID 6, twice (more only under load)
}

TEST(ArmOverPty, FaultsAreClearErrorsNamingTheServo) {
  PtyRig rig;
  Arm arm(*rig.bus, model(), simRig(), rig.clock, ArmSettings{.speed_dps = 200});
  ASSERT_TRUE(arm.connect().ok());

  rig.chain.setFault(3, ServoFault::kSilent);
  auto t0 = std::chrono::steady_clock::now();
  Status s = arm.moveTo({0, 250, 0});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kTimeout);
  EXPECT_NE(s.error().message.find("servo 3: no reply"), std::string::npos) << s.error().message;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);  // bounded: 2 attempts x 100 ms, and the reads before

  rig.chain.setFault(3, ServoFault::kCorruptChecksum);
  s = arm.moveTo({0, 250, 0});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("servo 3: corrupt reply"), std::string::npos) << s.error().message;

  rig.chain.setFault(3, ServoFault::kNone);
  ASSERT_TRUE(arm.moveTo({0, 250, 0}).ok());
  rig.chain.setFault(3, ServoFault::kOverload);
  s = waitUntilReached(arm, 3s);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kDevice);
  EXPECT_EQ(s.error().message, "servo 3 (J3): overload; arm held");  // failed safe
  arm.emergencyStop();  // the arm stops: every servo holds where it is
  EXPECT_FALSE(arm.moveTo({0, 250, 0}).ok());
  std::this_thread::sleep_for(100ms);
  for (std::uint8_t id : {1, 2, 4}) {
    const auto a = rig.bus->read(id, ax18a::kPresentPosition, 2), b = rig.bus->read(id, ax18a::kGoalPosition, 2);
    EXPECT_NEAR(p1::word(a->params), p1::word(b->params), 1) << int(id);
  }
  // recovery after the shutdown: torque limit rewritten
  arm.releaseStop();
  ASSERT_TRUE(arm.recover().ok());
  EXPECT_EQ(rig.bus->ping(3)->error, 0);
}

TEST(Arm, NoCommandEverLeavesForAGoalOutsideLimitsOrWorkspace) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock);
  ASSERT_TRUE(arm.connect().ok());
  std::vector<std::pair<int, int>> sent;
  bus.servos().onGoal([&](std::uint8_t id, int ticks) { sent.emplace_back(id, ticks); });
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-700, 700);
  int refused = 0, moved = 0;
  for (int i = 0; i < 3000; ++i) {
    const double z = u(rng) * 0.6, y = u(rng), x = u(rng);  // one by one (argument order is unspecified)
    const Eigen::Vector3d t(x, y, z);
    const std::size_t before = sent.size();
    const Status s = arm.moveTo(t);
    if (!s.ok()) {
      ++refused;
      EXPECT_EQ(sent.size(), before) << "a refused target sent bytes: " << t.transpose();
      continue;
    }
    ++moved;
    // every goal that reached the servos: within joint limits and above the table
    kinematics::ArmAngles q{};
    for (std::size_t k = before; k < sent.size(); ++k)
      for (int j = 0; j < 3; ++j) {
        const rig::Servo* sv = simRig().servoForJoint(model().jointName(static_cast<kinematics::JointIndex>(j)));
        if (sv->id == sent[k].first) q[j] = kinematics::ticksToAngle(sent[k].second, *sv);
      }
    EXPECT_TRUE(model().withinLimits(q));
    EXPECT_GE(model().effector(q).z(), -49.0 - 3.0);  // tick rounding only
  }
  EXPECT_GT(refused, 500);
  EXPECT_GT(moved, 100);
  // joint goals directly: out of limits or into the table are refused before any byte
  const std::size_t before = sent.size();
  EXPECT_EQ(arm.moveJoints({0, 2.5, 0}).error().code, ErrorCode::kRefused);   // J2 beyond 115°
  EXPECT_EQ(arm.moveJoints({0, 1.9, 1.0}).error().code, ErrorCode::kRefused);  // effector through the table
  EXPECT_EQ(sent.size(), before);
}

TEST(Arm, EmergencyStopFromAnotherThreadHaltsAMoveAtOnce) {
  time::SystemClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock, ArmSettings{.speed_dps = 30});
  ASSERT_TRUE(arm.connect().ok());
  ASSERT_TRUE(arm.moveTo({0, 300, -49}).ok());  // a few seconds at 30°/s
  std::thread stopper([&] {
    std::this_thread::sleep_for(300ms);
    arm.emergencyStop();
  });
  const Status s = waitUntilReached(arm, 10s);
  stopper.join();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kAborted);
  const auto state1 = arm.readState();
  std::this_thread::sleep_for(200ms);
  const auto state2 = arm.readState();
  ASSERT_TRUE(state1.ok() && state2.ok());
  for (std::size_t i = 0; i < state1->size(); ++i) {
    EXPECT_EQ((*state1)[i].position, (*state2)[i].position) << (*state1)[i].joint;  // not moving any more
    EXPECT_NEAR((*state2)[i].goal, (*state2)[i].position, 1);
  }
  EXPECT_EQ(arm.moveTo({0, 250, 0}).error().code, ErrorCode::kRefused);
}

TEST(PickPlace, WholePlanIsCheckedAndExecuted) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock, ArmSettings{.speed_dps = 90});
  ASSERT_TRUE(arm.connect().ok());
  const kinematics::CgaIk ik(model());
  ASSERT_TRUE(arm.home().ok());
  ASSERT_TRUE(waitUntilReached(arm).ok());
  const auto plan = planPickPlace(ik, arm, Arm::homeMm(), {-80, 250}, {120, 300});
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  EXPECT_GT(plan->moves(), 30u);
  int grips = 0;
  for (const auto& s : plan->steps) grips += s.kind != PlanStep::Kind::kMove;
  EXPECT_EQ(grips, 3);  // open, close, open
  // every planned waypoint is on the straight lines at the planned heights
  for (const auto& s : plan->steps)
    if (s.kind == PlanStep::Kind::kMove) EXPECT_LT((model().effector(s.urdf_q) - s.target_mm).norm(), 1e-6);
  int gripper_goals = 0;
  bus.servos().onGoal([&](std::uint8_t id, int) { gripper_goals += id == 5; });
  const Status run = executePlan(arm, *plan);
  ASSERT_TRUE(run.ok()) << run.error().message;
  EXPECT_EQ(gripper_goals, 3);
  const auto q = arm.readJoints();
  EXPECT_LT((model().effector(*q) - Arm::homeMm()).norm(), 3.0);

  // a target the arm cannot reach: refused before anything moves, naming the step
  const auto bad = planPickPlace(ik, arm, Arm::homeMm(), {-80, 250}, {0, -350});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("move above target"), std::string::npos) << bad.error().message;
}

// Issue 16: a bus error in the middle of a pick-and-place used to return with the arm still
// driving to its last goal, torque on. Now every servo that answers is held where it is, and
// the one that does not is sent torque off.
TEST(ArmOverPty, ABusErrorMidPickAndPlaceHoldsTheArmWhereItIs) {
  PtyRig rig;
  Arm arm(*rig.bus, model(), simRig(), rig.clock, ArmSettings{.speed_dps = 60});
  ASSERT_TRUE(arm.connect().ok());
  ASSERT_TRUE(arm.home(400).ok());
  ASSERT_TRUE(waitUntilReached(arm, 5s).ok());
  kinematics::CgaIk ik(model());
  auto plan = planPickPlace(ik, arm, Arm::homeMm(), {-80, 250}, {80, 250}, {});
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  std::thread fault([&] {  // the shoulder's cable comes loose during the approach
    std::this_thread::sleep_for(700ms);
    rig.chain.setFault(2, ServoFault::kSilent);
  });
  const Status s = executePlan(arm, *plan, 60);
  fault.join();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("servo 2: no reply"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("arm held (4 of 5 servos holding, the rest torque off)"), std::string::npos)
      << s.error().message;
  EXPECT_EQ(arm.faults(), 1);
  // held: the others stand still at their present positions
  std::vector<int> before;
  for (std::uint8_t id : {1, 3, 4, 5}) {
    const auto a = rig.bus->read(id, ax18a::kPresentPosition, 2), g = rig.bus->read(id, ax18a::kGoalPosition, 2);
    ASSERT_TRUE(a.ok() && g.ok());
    EXPECT_NEAR(p1::word(a->params), p1::word(g->params), 2) << "servo " << int(id) << " still driving";
    before.push_back(p1::word(a->params));
  }
  std::this_thread::sleep_for(300ms);
  int k = 0;
  for (std::uint8_t id : {1, 3, 4, 5})
    EXPECT_NEAR(p1::word(rig.bus->read(id, ax18a::kPresentPosition, 2)->params), before[k++], 2) << int(id);
  // the silent servo was told torque off (it took the command once it answered again)
  rig.chain.setFault(2, ServoFault::kNone);
  const auto torque = rig.bus->read(2, ax18a::kTorqueEnable, 1);
  ASSERT_TRUE(torque.ok());
  EXPECT_EQ(torque->params[0], 0) << "torque still on for the servo that stopped answering";
}

// Before: a 2-byte READ's echo (FF FF id 04 02 addr len) parsed as a status with error bit 2
// and two parameters, and was taken as the reply. Now the echo is recognised and skipped.
TEST(DynamixelBus, AnEchoingAdapterIsRecognisedAndItsEchoesSkipped) {
  time::VirtualClock clock;
  auto chain = std::make_shared<SimulatedServoChain>(clock, rigIds(), 700);
  DynamixelBus bus(std::make_unique<ChainTransport>(chain, /*echo=*/true), BusTiming{std::chrono::microseconds(1000), 1});
  const auto pong = bus.ping(1);
  ASSERT_TRUE(pong.ok()) << pong.error().message;
  EXPECT_EQ(pong->error, 0);  // not the echo's instruction byte 0x01 read as "input voltage error"
  const auto pos = bus.read(3, ax18a::kPresentPosition, 2);
  ASSERT_TRUE(pos.ok()) << pos.error().message;
  EXPECT_EQ(pos->error, 0);
  EXPECT_EQ(p1::word(pos->params), 700);
  EXPECT_EQ(bus.counters().echoes, 2u);
  EXPECT_FALSE(bus.ping(9).ok());  // a silent ID: its echo is not an answer
}

// A servo's real status that equals the request byte for byte (PING answered with the
// input-voltage error bit, 0x01) is still a reply on an adapter that does not echo.
TEST(DynamixelBus, AReplyEqualToTheRequestIsNotMistakenForAnEcho) {
  class Voltage final : public ByteTransport {
   public:
    Status write(std::span<const std::uint8_t> bytes) override {
      rx_ = p1::status(bytes[2], 0x01);
      return {};
    }
    Result<std::size_t> read(std::span<std::uint8_t> b, std::chrono::microseconds) override {
      const std::size_t n = std::min(b.size(), rx_.size());
      std::copy_n(rx_.begin(), n, b.begin());
      rx_.clear();
      return n;
    }
    void discardInput() override {}
    std::string describe() const override { return "low voltage"; }
    p1::Bytes rx_;
  };
  DynamixelBus bus(std::make_unique<Voltage>(), BusTiming{std::chrono::microseconds(1000), 0});
  const auto pong = bus.ping(4);
  ASSERT_TRUE(pong.ok()) << pong.error().message;
  EXPECT_EQ(pong->error, 0x01);
}

// Every serial operation has a deadline: a port whose other end takes nothing (a wedged
// adapter, a pty nobody reads) ends a write in kTimeout instead of a hang.
TEST(SerialPort, AWriteNobodyTakesEndsAtItsDeadline) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  auto port = SerialPort::open(::ptsname(master), 1000000);
  ASSERT_TRUE(port.ok()) << port.error().message;
  std::vector<std::uint8_t> lots(64 * 1024, 0x55);  // more than a pty buffers
  const Status s = (*port)->write(lots);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kTimeout) << s.error().message;
  ::close(master);
}

// Issue 17: a decision reached the wire only after four position reads. A move now starts from
// the latest reads while they are fresh (ArmSettings::state_fresh), and reads when they are not.
TEST(Arm, AMoveStartsFromFreshPositionsWithoutReadingAndReadsWhenStale) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock);
  ASSERT_TRUE(arm.connect().ok());
  ASSERT_TRUE(arm.setTorque(true).ok());
  ASSERT_TRUE(arm.refreshPositions().ok());
  EXPECT_LT(arm.stateAge(), std::chrono::milliseconds(1));
  auto requests = [&] { return bus.counters().requests; };
  const auto before = requests();
  ASSERT_TRUE(arm.home().ok());
  EXPECT_EQ(requests() - before, 1u) << "fresh positions: the SYNC_WRITE only";
  ASSERT_TRUE(waitUntilReached(arm, 5s).ok());  // its polls keep the state fresh
  clock.runUntil(clock.now() + 150ms);          // older than state_fresh (100 ms)
  EXPECT_GE(arm.stateAge(), 150ms);
  const auto stale = requests();
  ASSERT_TRUE(arm.moveTo(Arm::homeMm() + Eigen::Vector3d(0, 10, 0)).ok());
  EXPECT_EQ(requests() - stale, 5u) << "stale: four position reads, then the SYNC_WRITE";
}

// Issue 17: a robot task is clock events (no nested runUntil): it returns at once, polls on the
// clock while other events run, tells its end once, and a cancelled task sends nothing more.
TEST(ArmTask, StepsRunAsClockEventsAndACancelledTaskSendsNothingMore) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock);
  ASSERT_TRUE(arm.connect().ok());
  ASSERT_TRUE(arm.setTorque(true).ok());
  std::vector<ArmCommandKind> sent;
  arm.addCommandListener([&](const ArmCommand& c) { sent.push_back(c.kind); });
  const Eigen::Vector3d home = Arm::homeMm(), up = home + Eigen::Vector3d(0, 0, 20);
  std::vector<TaskStep> steps{{"up", [&](Arm& a) { return a.moveTo(up); }},
                              {"gripper", [](Arm& a) { return a.gripper(true); }},
                              {"home", [&](Arm& a) { return a.moveTo(home); }}};
  ArmTask task(arm, clock);
  int done = 0;
  Status outcome = makeError(ErrorCode::kIo, "not told");
  task.start(steps, [&](Status s) {
    ++done;
    outcome = s;
  });
  EXPECT_TRUE(task.running());
  EXPECT_EQ(sent.size(), 1u) << "the first command leaves at once, the rest after it is reached";
  int ticks = 0;  // another event on the same clock keeps running during the task
  std::function<void()> tick = [&] {
    ++ticks;
    if (task.running()) clock.scheduleIn(10ms, tick);
  };
  clock.scheduleIn(10ms, tick);
  clock.runUntil(clock.now() + 20s);
  EXPECT_EQ(done, 1);
  EXPECT_TRUE(outcome.ok()) << outcome.error().message;
  EXPECT_EQ(sent, (std::vector<ArmCommandKind>{ArmCommandKind::kMove, ArmCommandKind::kGripperClose,
                                               ArmCommandKind::kMove}));
  EXPECT_GT(ticks, 10);

  sent.clear();
  done = 0;
  task.start(steps, [&](Status) { ++done; });
  task.cancel();
  clock.runUntil(clock.now() + 20s);
  EXPECT_EQ(sent.size(), 1u) << "after cancel() nothing more of the task is sent";
  EXPECT_EQ(done, 0) << "a cancelled task's end is never told";

  // a refused step ends the task with its label and sends nothing
  sent.clear();
  task.start({{"below the table", [&](Arm& a) { return a.moveTo(Eigen::Vector3d(0, 200, -200)); }}},
             [&](Status s) { outcome = s; });
  EXPECT_FALSE(task.running());
  ASSERT_FALSE(outcome.ok());
  EXPECT_EQ(outcome.error().message.rfind("below the table: ", 0), 0u) << outcome.error().message;
  EXPECT_TRUE(sent.empty());
}

TEST(ArmWait, ABlockingWaitInsideOneOfTheClocksEventsIsRefusedAndStaleStampsAreNotFresh) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock, ArmSettings{.speed_dps = 90});
  ASSERT_TRUE(arm.connect().ok());
  ASSERT_TRUE(arm.home().ok());
  Status inside;
  clock.scheduleIn(1ms, [&] { inside = waitUntilReached(arm); });  // would stall the clock it runs in
  clock.runUntil(clock.now() + 2ms);
  ASSERT_FALSE(inside.ok());
  EXPECT_EQ(inside.error().code, ErrorCode::kRefused);
  EXPECT_FALSE(arm.stopEngaged());
  ASSERT_TRUE(waitUntilReached(arm).ok());  // from the timeline's owner it waits
  // A session zero after the last read: the arm's latest positions are from before it, not fresh.
  ASSERT_TRUE(arm.refreshPositions().ok());
  EXPECT_LT(arm.stateAge(), 1ms);
  clock.runUntil(clock.now() + 5s);
  clock.startSession();
  EXPECT_EQ(arm.stateAge(), time::Nanos::max());
}

TEST(ArmSpeed, BeyondTheAx18asRangeIsRefusedAndASlowMovesWaitFollowsItsSpeed) {
  time::VirtualClock clock;
  SimulatedServoBus bus(clock, rigIds());
  Arm arm(bus, model(), simRig(), clock);
  ASSERT_TRUE(arm.connect().ok());
  ASSERT_TRUE(arm.setTorque(true).ok());
  for (double bad : {-5.0, 583.0, 1000.0, std::nan("")}) {
    const Status s = arm.home(bad);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_EQ(s.error().code, ErrorCode::kRefused);
    EXPECT_NE(s.error().message.find("0 < speed <= 582 °/s"), std::string::npos) << s.error().message;
  }
  // 5 °/s over a long way (J2 from its start to home's): far more than the default 10 s
  const time::Nanos t0 = clock.now();
  ASSERT_TRUE(arm.moveTo({0, 300, -49}, 5.0).ok());
  const Status reached = waitUntilReached(arm);
  ASSERT_TRUE(reached.ok()) << reached.error().message;
  EXPECT_GT(clock.now() - t0, 10s) << "a move this slow outlasts the default timeout";
}
