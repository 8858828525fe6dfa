#include "sabci/study/run.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sabci/common/load_error.hpp"
#include "sabci/common/log.hpp"
#include "sabci/control/goal_controller.hpp"
#include "sabci/control/process_controller.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/lsl/session_streams.hpp"
#include "sabci/robot/pick_place.hpp"
#include "sabci/sim/sim_experimenter.hpp"
#include "sabci/sim/simulated_behaviour.hpp"

namespace sabci::study {

const char* bciName(protocol::Bci b) {
  switch (b) {
    case protocol::Bci::kProcessControl:
      return "process-control";
    case protocol::Bci::kGoalSelection:
      return "goal-selection";
    case protocol::Bci::kAny:
      return "any";
  }
  return "any";
}

namespace {

nlohmann::json loadModel(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw LoadError(file.string(), 0, "model", "cannot open the file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const auto upto = std::min<std::size_t>(e.byte, text.size());
    const int line =
        1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    throw LoadError(file.string(), line, "model", "not valid JSON");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double (1e520)
    throw LoadError(file.string(), 0, "model", std::string("not readable JSON: ") + e.what());
  }
}

// Per run its own stimulus order and EEG noise, reproducible from (seed, participant, session,
// run): a repeated session of the same participant is a new recording, not a copy.
std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
std::uint64_t runSeed(std::uint64_t seed, const std::string& participant, int session, int run) {
  std::uint64_t h = mix(seed);
  for (char c : participant) h = mix(h ^ static_cast<unsigned char>(c));
  h = mix(h ^ static_cast<std::uint64_t>(session));
  return mix(h ^ (static_cast<std::uint64_t>(run) << 32));
}

// A run classified without a robot (a training run given a model): decisions only.
class NoRobot final : public protocol::Controller {
 public:
  explicit NoRobot(time::Clock& c) : clock_(c) {}
  std::string bciName() const override { return "any"; }
  protocol::ActionReport prepare() override { return act(0, ""); }
  protocol::ActionReport act(int trial, const std::string& d) override {
    protocol::ActionReport r;
    r.trial = trial;
    r.decision = d;
    r.task = "none";
    r.start_s = r.end_s = clock_.nowSeconds();
    return r;
  }

 private:
  time::Clock& clock_;
};

}  // namespace

Result<RunOutcome> runProtocol(const RunConfig& c) {
  const protocol::Protocol proto = protocol::loadProtocol(c.protocol_file);
  const rig::Rig rig = rig::loadRig(c.rig_file);
  std::optional<nlohmann::json> model;
  if (!c.model_file.empty()) model = loadModel(c.model_file);
  if (proto.classify && !model)
    return makeError(ErrorCode::kBadInput, "protocol " + proto.name + " classifies every stimulus: give --model");
  const bool classify = proto.classify || model.has_value();
  protocol::Protocol run_proto = proto;
  run_proto.classify = classify;

  std::unique_ptr<time::Clock> clock;
  if (c.speed == Speed::kMax)
    clock = std::make_unique<time::VirtualClock>();
  else
    clock = std::make_unique<time::SystemClock>(c.rate);

  const std::string task = session::bidsLabel(proto.name);
  const int run = c.run > 0 ? c.run : session::nextFreeRun(c.root, c.participant, c.session, task);
  const std::uint64_t seed = runSeed(c.seed, c.participant, c.session, run);

  station::StationOptions so;
  so.seed = seed;
  so.sim_profile = c.sim_profile;
  so.need_robot = proto.bci != protocol::Bci::kAny;
  so.as_fast_as_possible = c.speed == Speed::kMax;
  // refused before any device is opened
  const bool simulated = station::Station::fullySimulated(rig, so.need_robot);
  if (c.speed == Speed::kMax && !simulated)
    return makeError(ErrorCode::kBadInput,
                     "--speed max runs on simulated devices only (rig " + rig.name + " has real ones): use --speed 1");
  if (c.speed == Speed::kRealTime && c.rate != 1.0 && !simulated)
    return makeError(ErrorCode::kBadInput, "a faster-than-real-time rehearsal runs on simulated devices only (rig " +
                                               rig.name + " has real ones)");
  auto opened = station::Station::open(rig, *clock, so);
  if (!opened) return opened.error();
  station::Station& st = **opened;
  const eeg::StreamInfo& info = st.eeg().info();

  std::optional<decode::OnlineDecoder> decoder;
  if (model) {
    auto d = decode::OnlineDecoder::fromModel(*model, info.labels, info.sampling_rate_hz);
    if (!d) return makeError(ErrorCode::kBadInput, c.model_file.string() + ": " + d.error().message);
    decoder = std::move(*d);
  }

  session::RecordingSetup rs;
  rs.root = c.root;
  rs.participant = c.participant;
  rs.session = c.session;
  rs.run = run;
  rs.task = task;
  rs.task_description = "sabci protocol " + proto.name + " (" + bciName(proto.bci) + ")";
  rs.channels = info.labels;
  rs.rate_hz = info.sampling_rate_hz;
  rs.device = st.eegDescription();
  rs.protocol_file = c.protocol_file;
  rs.rig_file = c.rig_file;
  rs.model_file = c.model_file;
  rs.expect_displayed = c.expect_displayed;
  auto recorder = session::Recorder::create(rs);
  if (!recorder) return recorder.error();
  session::Recorder& rec = **recorder;

  protocol::SessionEngine engine(run_proto, protocol::planRun(proto, seed), *clock, st.eeg());
  engine.addObserver(&rec);
  if (decoder) engine.setDecoder(&*decoder);

  // The controller of the protocol's BCI.
  std::unique_ptr<protocol::Controller> controller;
  control::ProcessController* process = nullptr;
  std::unique_ptr<sim::SimExperimenter> experimenter;
  if (st.hasRobot()) {
    rec.watchArm(st.arm());
    if (proto.bci == protocol::Bci::kProcessControl) {
      auto pc = std::make_unique<control::ProcessController>(
          st.arm(), *clock, proto.home_mm.value_or(robot::Arm::homeMm()), proto.target_mm);
      process = pc.get();
      controller = std::move(pc);
    } else {
      const robot::PickPlaceSettings pps;
      auto gc = std::make_unique<control::GoalController>(st.arm(), st.camera(), st.visionSettings(), *clock, pps);
      time::Clock* clk = clock.get();
      gc->on_vision = [&rec, clk, &engine](int trial, const vision::Frame& f, const vision::LocateResult& l) {
        rec.logVision(trial, clk->nowSeconds() - engine.startClockS(), f, l);
      };
      if (sim::SimWorld* world = st.world(); world && rig.camera.isSimulated()) {
        // The simulated experimenter: a fresh reachable layout before the run and after each task.
        const kinematics::CgaIk ik(st.model());
        robot::Arm* arm = &st.arm();
        auto feasible = [ik, arm, pps](const vision::TableItems& t) {
          for (const auto& target : {t.red, t.green})
            if (!robot::planPickPlace(ik, *arm, pps.home_mm, vision::tableToRobot(t.disk), vision::tableToRobot(target),
                                      pps))
              return false;
          return true;
        };
        experimenter = std::make_unique<sim::SimExperimenter>(seed, feasible);
        world->setItems(experimenter->shuffle(world->items()));
        sim::SimExperimenter* ex = experimenter.get();
        gc->on_task_done = [world, ex](int) { world->setItems(ex->shuffle(world->items())); };
      }
      controller = std::move(gc);
    }
  } else if (classify) {
    controller = std::make_unique<NoRobot>(*clock);
  }
  if (controller) engine.setController(controller.get());

  std::unique_ptr<sim::SimulatedBehaviour> behaviour;
  if (eeg::SimulatedParticipant* p = st.simulatedParticipant()) {
    p->setRepetition(run);
    behaviour = std::make_unique<sim::SimulatedBehaviour>(*p, engine, seed, process);
    engine.addObserver(behaviour.get());
    engine.setIntentSource(behaviour.get());
  }
  if (c.intents && !behaviour) engine.setIntentSource(c.intents);
  if (proto.ask_intent && !behaviour && !c.intents)
    return makeError(ErrorCode::kBadInput, "protocol " + proto.name + " asks the participant's intent: no one to ask");
  std::unique_ptr<lsl::SessionStreams> streams;
  if (c.lsl_markers || c.lsl_eeg) {
    auto ss = lsl::SessionStreams::open(info, c.lsl_eeg);
    if (!ss) return ss.error();
    streams = std::move(*ss);
    engine.addObserver(streams.get());
  }
  for (auto* o : c.observers) engine.addObserver(o);
  if (c.on_ready) c.on_ready(engine, st);

  log::info("session", "run ", run, " of ", proto.name, " (", engine.trialCount(), " stimuli, about ",
            engine.plannedTotalS(), " s) on rig ", rig.name);
  const auto wall0 = std::chrono::steady_clock::now();
  const Status ran = engine.run();
  if (c.on_done) c.on_done();
  if (!ran) return ran.error();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  RunOutcome out;
  out.protocol = proto.name;
  out.bci = bciName(proto.bci);
  out.run = run;
  out.trials = engine.trialCount();
  out.aborted = engine.aborted();
  out.decisions = engine.decisions();
  out.actions = engine.actions();
  out.performance = analysis::runPerformance(proto, out.decisions, out.actions);
  out.files = rec.files();
  out.virtual_s = engine.endS();
  out.wall_s = wall;
  return out;
}

}  // namespace sabci::study
