// Stop latency that nothing can delay (issue 28, item 2; docs/architecture.md "Time and threads"):
// from Arm::emergencyStop() to the hold's first bytes taken by the servos, while another thread
// moves the arm between two poses and
//   - the arm's listener (a recorder whose disk write takes 100 ms) is busy with each command:
//     listeners are told from a queue outside the lock that sends bytes, so the stop never waits
//     for them;
//   - a servo on the bus is dead (the gripper: silent, so each read of it costs its retries,
//     3 x 20 ms): the hold first gives every servo its latest fresh position, before any read.
// On the in-process simulated bus and on a serial line (a pty with the simulated servos behind
// it). Goal: <= 2 ms. Side by side in the same run with the peer: the hold that reads every servo
// first (ArmSettings::hold_from_latest = false), what sabci did before. The third argument adds a
// device monitor reading every servo in a loop on its own thread (the dead one included): the bus
// serialises transactions, so the stop may wait for a read in flight (its retries included).
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>

#include "sabci/common/log.hpp"
#include "sabci/robot/ax18a.hpp"
#include "servo_line.hpp"

using namespace sabci;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

namespace {

using bench::Line;

// The arm on its line (the simulated bus with the real bus's timing: 20 ms a reply, 2 retries),
// the gripper's servo dead, a recorder spending 100 ms of disk on every command told, and a tap
// on when the servos took the first hold packet.
struct Rig : bench::ServoLine {
  std::atomic<std::int64_t> hold_at_ns{0};
  Rig(Line line, bool hold_from_latest) : ServoLine(line, settings(hold_from_latest), robot::BusTiming{20ms, 2}) {
    servos->onInstruction([this](const robot::protocol1::Packet& p) {
      if (p.code == robot::protocol1::kSyncWrite && p.params.size() >= 2 && p.params[0] == robot::ax18a::kGoalPosition &&
          p.params[1] == 2 && hold_at_ns.load() == 0)
        hold_at_ns = Steady::now().time_since_epoch().count();
    });
    servos->setFault(static_cast<std::uint8_t>(rig.servos.back().id), robot::ServoFault::kSilent);  // the gripper
    arm->addCommandListener([](const robot::ArmCommand&) { std::this_thread::sleep_for(100ms); });
  }
  ~Rig() { servos->onInstruction({}); }  // before hold_at_ns goes
  static robot::ArmSettings settings(bool hold_from_latest) {
    robot::ArmSettings s;
    s.hold_from_latest = hold_from_latest;
    return s;
  }
};

void BM_StopLatency(benchmark::State& state) {
  const auto line = static_cast<Line>(state.range(0));
  const bool from_latest = state.range(1) != 0;
  const bool monitor = state.range(2) != 0;
  const log::Level level = log::stderrLevel();
  log::setStderrLevel(log::Level::kError);
  Rig r(line, from_latest);
  std::mt19937 rng(28);
  std::uniform_int_distribution<int> delay_us(20000, 150000);
  double worst_ms = 0, sum_ms = 0;
  for (auto _ : state) {
    r.arm->releaseStop();
    r.hold_at_ns = 0;
    std::atomic<bool> stopping{false};
    std::thread reader([&] {
      while (monitor && !stopping.load()) {
        (void)r.arm->readState();
        std::this_thread::sleep_for(5ms);
      }
    });
    std::thread mover([&] {
      const Eigen::Vector3d poses[] = {{0, 250, 0}, {60, 230, 40}};
      for (int k = 0;; ++k) {
        if (!r.arm->moveTo(poses[k % 2])) break;  // refused once the stop is engaged
        std::this_thread::sleep_for(5ms);
      }
    });
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    const auto t0 = Steady::now();
    r.arm->emergencyStop();
    const auto returned = Steady::now();
    mover.join();
    stopping = true;
    reader.join();
    (void)r.arm->readJoints();  // a reply: the servos have taken everything sent before it
    const std::int64_t at = r.hold_at_ns.load();
    if (at == 0) {
      state.SkipWithError("no hold reached the servos");
      break;
    }
    const double ms = static_cast<double>(at - t0.time_since_epoch().count()) / 1e6;
    state.SetIterationTime(ms / 1000.0);
    worst_ms = std::max(worst_ms, ms);
    sum_ms += ms;
    // how long emergencyStop() itself took (the second, exact hold included)
    state.counters["call_ms"] = std::chrono::duration<double, std::milli>(returned - t0).count();
  }
  state.counters["mean_ms"] = sum_ms / static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
  state.counters["worst_ms"] = worst_ms;
  state.SetLabel(std::string(line == Line::kSimulated ? "simulated bus" : "pty") +
                 (from_latest ? ", hold from the latest positions" : ", peer: reads first") +
                 (monitor ? ", a monitor reading every servo" : ""));
  log::setStderrLevel(level);
}

}  // namespace

BENCHMARK(BM_StopLatency)
    ->ArgsProduct({{static_cast<int>(Line::kSimulated), static_cast<int>(Line::kPty)}, {1, 0}, {0, 1}})
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
