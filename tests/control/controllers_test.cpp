// Both BCI controllers on the simulated rig (simulated AX-18A servos over the real Dynamixel
// codec, the simulated world and camera), on a VirtualClock.
#include <gtest/gtest.h>

#include "sabci/common/paths.hpp"
#include "sabci/control/goal_controller.hpp"
#include "sabci/control/process_controller.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/robot/simulated_servo_bus.hpp"
#include "sabci/sim/sim_experimenter.hpp"
#include "sabci/station/station.hpp"

using namespace sabci;
using namespace sabci::control;

namespace {

struct SimRig {
  time::VirtualClock clock;
  std::unique_ptr<station::Station> st;
  std::vector<robot::ArmCommand> commands;
  SimRig() {
    auto s = station::Station::open(rig::loadRig(paths::defaultRig()), clock, {});
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    st = std::move(*s);
    st->arm().addCommandListener([this](const robot::ArmCommand& c) { commands.push_back(c); });
  }
  // A controller's task run to its end on the virtual clock (its `done` is told from a clock event).
  template <class Start>
  protocol::ActionReport until(Start start) {
    std::optional<protocol::ActionReport> out;
    start([&](protocol::ActionReport r) { out = std::move(r); });
    const auto limit = clock.now() + std::chrono::seconds(120);
    while (!out && clock.now() < limit) clock.runUntil(clock.now() + std::chrono::milliseconds(10));
    EXPECT_TRUE(out.has_value()) << "the task did not end";
    return out.value_or(protocol::ActionReport{});
  }
  protocol::ActionReport prepare(protocol::Controller& c) {
    return until([&](protocol::Controller::Done d) { c.prepare(std::move(d)); });
  }
  protocol::ActionReport act(protocol::Controller& c, int trial, Decision decision) {
    return until([&](protocol::Controller::Done d) { c.act(trial, decision, std::move(d)); });
  }
  // Where the servos are once they settle (the wait ends within 4 ticks of the goal; they go on
  // to it). One tick is 0.29°, about 2.4 mm at the arm's 460 mm reach: 5 mm is "there".
  Eigen::Vector3d effector() {
    clock.runUntil(clock.now() + std::chrono::milliseconds(500));
    auto q = st->arm().readJoints();
    EXPECT_TRUE(q.ok());
    return st->model().effector(*q);
  }
};

const Eigen::Vector3d kHome{0, 155.5, 284.3};
const Eigen::Vector3d kTarget{0, 300, -49};

}  // namespace

TEST(ProcessController, StepsTenMillimetresAlongTheAxisAndTwoRestsChangeIt) {
  SimRig rig;
  ProcessController pc(rig.st->arm(), rig.clock, kHome, kTarget);
  ASSERT_TRUE(rig.prepare(pc).ok);
  EXPECT_LT((rig.effector() - kHome).norm(), 5.0);
  auto r = rig.act(pc, 1, MiClass::kRightHand);  // y + 10
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(protocol::text(r.task), "step y+10");
  EXPECT_EQ(r.task.kind, protocol::ActionKind::kStep);  // typed: the axis and the signed step
  EXPECT_EQ(r.task.axis, Axis::kY);
  EXPECT_DOUBLE_EQ(r.task.step_mm, 10.0);
  EXPECT_TRUE(pc.effector().isApprox(kHome + Eigen::Vector3d(0, 10, 0)));
  EXPECT_LT((rig.effector() - pc.effector()).norm(), 5.0);  // the servos got there
  EXPECT_LT(r.distance_after_mm, r.distance_before_mm);    // closer to [0, 300, -49]
  EXPECT_EQ(protocol::text(rig.act(pc, 2, MiClass::kRest).task), "hold");
  EXPECT_EQ(pc.axis(), Axis::kY);
  r = rig.act(pc, 3, MiClass::kRest);
  EXPECT_EQ(protocol::text(r.task), "axis y->z");
  EXPECT_EQ(r.task.kind, protocol::ActionKind::kAxisChange);
  EXPECT_EQ(r.task.to_axis, Axis::kZ);
  EXPECT_EQ(pc.axis(), Axis::kZ);
  r = rig.act(pc, 4, MiClass::kLeftHand);  // z - 10
  EXPECT_TRUE(pc.effector().isApprox(kHome + Eigen::Vector3d(0, 10, -10)));
  // REST, NONE, REST is not two in a row
  rig.act(pc, 5, MiClass::kRest);
  EXPECT_EQ(protocol::text(rig.act(pc, 6, Decision{}).task), "hold (no decision)");
  EXPECT_EQ(protocol::text(rig.act(pc, 7, MiClass::kRest).task), "hold");
  EXPECT_EQ(pc.axis(), Axis::kZ);
  EXPECT_EQ(protocol::text(rig.act(pc, 8, MiClass::kRest).task), "axis z->x");
  rig.act(pc, 9, MiClass::kRest);
  EXPECT_EQ(protocol::text(rig.act(pc, 10, MiClass::kRest).task), "axis x->y");
  EXPECT_EQ(pc.axis(), Axis::kY);
}

TEST(ProcessController, AnUnreachableStepIsRefusedAndNothingIsSent) {
  SimRig rig;
  ProcessController pc(rig.st->arm(), rig.clock, kHome, kTarget);
  ASSERT_TRUE(rig.prepare(pc).ok);
  // Up the z axis until the arm cannot follow: every refused step leaves the effector in place.
  rig.act(pc, 1, MiClass::kRest);
  rig.act(pc, 2, MiClass::kRest);
  ASSERT_EQ(pc.axis(), Axis::kZ);
  int refused = 0;
  for (int k = 0; k < 40 && refused == 0; ++k) {
    const Eigen::Vector3d before = pc.effector();
    const std::size_t sent = rig.commands.size();
    auto r = rig.act(pc, 3 + k, MiClass::kRightHand);
    if (!r.ok) {
      ++refused;
      EXPECT_TRUE(pc.effector().isApprox(before));
      EXPECT_EQ(rig.commands.size(), sent) << "a refused step must not reach the servos";
      EXPECT_FALSE(r.error.empty());
      EXPECT_FALSE(r.moved);
    }
  }
  EXPECT_EQ(refused, 1) << "the arm's reach (460 mm of links) ends within 40 steps up";
}

TEST(GoalController, RhimPlacesTheDiskOnTheTargetWithTheGreaterX) {
  for (const MiClass decision : {MiClass::kRightHand, MiClass::kLeftHand}) {
    SimRig rig;
    vision::TableItems items;
    items.disk = {200, 250};
    items.red = {110, 140};    // robot x = -90
    items.green = {300, 150};  // robot x = +100
    rig.st->world()->setItems(items);
    vision::Sight sight(rig.st->camera(), rig.st->visionSettings());
    GoalController gc(rig.st->arm(), sight, rig.clock);
    ASSERT_TRUE(rig.prepare(gc).ok);
    int located = 0;
    gc.on_vision = [&](int, const vision::Frame&, const vision::LocateResult& l) { located += l.ok; };
    auto r = rig.act(gc, 1, decision);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(located, 1);
    const Eigen::Vector2d expected = decision == MiClass::kRightHand ? items.green : items.red;
    EXPECT_EQ(protocol::text(r.task), decision == MiClass::kRightHand ? "pick-place right (green)" : "pick-place left (red)");
    const auto after = rig.st->world()->items();
    EXPECT_TRUE(after.disk_present);
    EXPECT_LT((after.disk - expected).norm(), 5.0) << decision << ": disk at " << after.disk.transpose();
    EXPECT_EQ(rig.st->world()->placements(), 1);
    EXPECT_LT((rig.effector() - kHome).norm(), 5.0);  // and back home
  }
}

TEST(GoalController, RestStaysHomeAndAHiddenMarkerIsRefusedWithTheReason) {
  SimRig rig;
  vision::Sight sight(rig.st->camera(), rig.st->visionSettings());
  GoalController gc(rig.st->arm(), sight, rig.clock);
  ASSERT_TRUE(rig.prepare(gc).ok);
  const std::size_t sent = rig.commands.size();
  auto r = rig.act(gc, 1, MiClass::kRest);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(protocol::text(r.task), "stay home");
  EXPECT_EQ(rig.commands.size(), sent);
  // The disk off the table (e.g. knocked over): located, refused, nothing moves.
  vision::TableItems items;
  items.disk_present = false;
  rig.st->world()->setItems(items);
  r = rig.act(gc, 2, MiClass::kRightHand);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("disk"), std::string::npos) << r.error;
  EXPECT_EQ(rig.commands.size(), sent);
}

TEST(SimExperimenter, LayoutsAreSeparatedAndReachableForBothTargets) {
  SimRig rig;
  const kinematics::CgaIk ik(rig.st->model());
  int checked = 0;
  auto feasible = [&](const vision::TableItems& t) {
    ++checked;
    for (const auto& target : {t.red, t.green})
      if (!robot::planPickPlace(ik, rig.st->arm(), kHome, vision::tableToRobot(t.disk), vision::tableToRobot(target)))
        return false;
    return true;
  };
  sim::SimExperimenter ex(5, feasible);
  vision::TableItems previous;
  for (int i = 0; i < 20; ++i) {
    const auto t = ex.shuffle(previous);
    EXPECT_TRUE(sim::SimExperimenter::wellSeparated(t));
    EXPECT_TRUE(feasible(t));
    EXPECT_FALSE(t.disk.isApprox(previous.disk));
    for (const auto& p : {t.disk, t.red, t.green}) {
      EXPECT_GE(p.minCoeff(), 30.0);
      EXPECT_LE(p.maxCoeff(), 370.0);
    }
    previous = t;
  }
  EXPECT_GT(checked, 20);
}

// Issue 16: when the joints could not be read, the goal controller planned from home and its
// first move was an unchecked jump from wherever the arm really was. Now nothing is planned or
// sent; and a process-control step after a fault starts from the pose read back.
TEST(GoalController, UnreadableJointsRefuseThePlanAndSendNothing) {
  SimRig rig;
  vision::Sight sight(rig.st->camera(), rig.st->visionSettings());
  GoalController gc(rig.st->arm(), sight, rig.clock);
  ASSERT_TRUE(rig.prepare(gc).ok);
  auto* sim = dynamic_cast<robot::SimulatedServoBus*>(&rig.st->bus());
  ASSERT_NE(sim, nullptr);
  sim->servos().setFault(2, robot::ServoFault::kSilent);
  const std::size_t sent = rig.commands.size();
  auto r = rig.act(gc, 1, MiClass::kRightHand);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("refused: the arm's joints cannot be read"), std::string::npos) << r.error;
  EXPECT_FALSE(r.moved);
  EXPECT_EQ(rig.commands.size(), sent);
}

TEST(ProcessController, AfterAFaultTheNextStepStartsFromThePoseReadBack) {
  SimRig rig;
  ProcessController pc(rig.st->arm(), rig.clock, kHome, kTarget);
  ASSERT_TRUE(rig.prepare(pc).ok);
  auto* sim = dynamic_cast<robot::SimulatedServoBus*>(&rig.st->bus());
  ASSERT_NE(sim, nullptr);
  sim->servos().setFault(3, robot::ServoFault::kSilent);
  auto r = rig.act(pc, 1, MiClass::kRightHand);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("arm held"), std::string::npos) << r.error;
  // the servo answers again: the next step is from where the arm is, not from an assumed y+10
  sim->servos().setFault(3, robot::ServoFault::kNone);
  const Eigen::Vector3d there = rig.effector();
  r = rig.act(pc, 2, MiClass::kRightHand);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT((pc.effector() - (there + Eigen::Vector3d(0, 10, 0))).norm(), 1e-6);
}
