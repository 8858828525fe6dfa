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
  ASSERT_TRUE(pc.prepare().ok);
  EXPECT_LT((rig.effector() - kHome).norm(), 5.0);
  auto r = pc.act(1, "RHIM");  // y + 10
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.task, "step y+10");
  EXPECT_TRUE(pc.effector().isApprox(kHome + Eigen::Vector3d(0, 10, 0)));
  EXPECT_LT((rig.effector() - pc.effector()).norm(), 5.0);  // the servos got there
  EXPECT_LT(r.distance_after_mm, r.distance_before_mm);    // closer to [0, 300, -49]
  EXPECT_EQ(pc.act(2, "REST").task, "hold");
  EXPECT_EQ(pc.axis(), Axis::kY);
  r = pc.act(3, "REST");
  EXPECT_EQ(r.task, "axis y->z");
  EXPECT_EQ(pc.axis(), Axis::kZ);
  r = pc.act(4, "LHIM");  // z - 10
  EXPECT_TRUE(pc.effector().isApprox(kHome + Eigen::Vector3d(0, 10, -10)));
  // REST, NONE, REST is not two in a row
  pc.act(5, "REST");
  EXPECT_EQ(pc.act(6, "NONE").task, "hold (no decision)");
  EXPECT_EQ(pc.act(7, "REST").task, "hold");
  EXPECT_EQ(pc.axis(), Axis::kZ);
  EXPECT_EQ(pc.act(8, "REST").task, "axis z->x");
  pc.act(9, "REST");
  EXPECT_EQ(pc.act(10, "REST").task, "axis x->y");
  EXPECT_EQ(pc.axis(), Axis::kY);
}

TEST(ProcessController, AnUnreachableStepIsRefusedAndNothingIsSent) {
  SimRig rig;
  ProcessController pc(rig.st->arm(), rig.clock, kHome, kTarget);
  ASSERT_TRUE(pc.prepare().ok);
  // Up the z axis until the arm cannot follow: every refused step leaves the effector in place.
  pc.act(1, "REST");
  pc.act(2, "REST");
  ASSERT_EQ(pc.axis(), Axis::kZ);
  int refused = 0;
  for (int k = 0; k < 40 && refused == 0; ++k) {
    const Eigen::Vector3d before = pc.effector();
    const std::size_t sent = rig.commands.size();
    auto r = pc.act(3 + k, "RHIM");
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
  for (const std::string decision : {"RHIM", "LHIM"}) {
    SimRig rig;
    vision::TableItems items;
    items.disk = {200, 250};
    items.red = {110, 140};    // robot x = -90
    items.green = {300, 150};  // robot x = +100
    rig.st->world()->setItems(items);
    vision::TrackedLocator locator(rig.st->visionSettings());
    GoalController gc(rig.st->arm(), rig.st->camera(), locator, rig.clock);
    ASSERT_TRUE(gc.prepare().ok);
    int located = 0;
    gc.on_vision = [&](int, const vision::Frame&, const vision::LocateResult& l) { located += l.ok; };
    auto r = gc.act(1, decision);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(located, 1);
    const Eigen::Vector2d expected = decision == "RHIM" ? items.green : items.red;
    EXPECT_EQ(r.task, decision == "RHIM" ? "pick-place right (green)" : "pick-place left (red)");
    const auto after = rig.st->world()->items();
    EXPECT_TRUE(after.disk_present);
    EXPECT_LT((after.disk - expected).norm(), 5.0) << decision << ": disk at " << after.disk.transpose();
    EXPECT_EQ(rig.st->world()->placements(), 1);
    EXPECT_LT((rig.effector() - kHome).norm(), 5.0);  // and back home
  }
}

TEST(GoalController, RestStaysHomeAndAHiddenMarkerIsRefusedWithTheReason) {
  SimRig rig;
  vision::TrackedLocator locator(rig.st->visionSettings());
  GoalController gc(rig.st->arm(), rig.st->camera(), locator, rig.clock);
  ASSERT_TRUE(gc.prepare().ok);
  const std::size_t sent = rig.commands.size();
  auto r = gc.act(1, "REST");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.task, "stay home");
  EXPECT_EQ(rig.commands.size(), sent);
  // The disk off the table (e.g. knocked over): located, refused, nothing moves.
  vision::TableItems items;
  items.disk_present = false;
  rig.st->world()->setItems(items);
  r = gc.act(2, "RHIM");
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
  vision::TrackedLocator locator(rig.st->visionSettings());
  GoalController gc(rig.st->arm(), rig.st->camera(), locator, rig.clock);
  ASSERT_TRUE(gc.prepare().ok);
  auto* sim = dynamic_cast<robot::SimulatedServoBus*>(&rig.st->bus());
  ASSERT_NE(sim, nullptr);
  sim->servos().setFault(2, robot::ServoFault::kSilent);
  const std::size_t sent = rig.commands.size();
  auto r = gc.act(1, "RHIM");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("refused: the arm's joints cannot be read"), std::string::npos) << r.error;
  EXPECT_FALSE(r.moved);
  EXPECT_EQ(rig.commands.size(), sent);
}

TEST(ProcessController, AfterAFaultTheNextStepStartsFromThePoseReadBack) {
  SimRig rig;
  ProcessController pc(rig.st->arm(), rig.clock, kHome, kTarget);
  ASSERT_TRUE(pc.prepare().ok);
  auto* sim = dynamic_cast<robot::SimulatedServoBus*>(&rig.st->bus());
  ASSERT_NE(sim, nullptr);
  sim->servos().setFault(3, robot::ServoFault::kSilent);
  auto r = pc.act(1, "RHIM");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("arm held"), std::string::npos) << r.error;
  // the servo answers again: the next step is from where the arm is, not from an assumed y+10
  sim->servos().setFault(3, robot::ServoFault::kNone);
  const Eigen::Vector3d there = rig.effector();
  r = pc.act(2, "RHIM");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT((pc.effector() - (there + Eigen::Vector3d(0, 10, 0))).norm(), 1e-6);
}
