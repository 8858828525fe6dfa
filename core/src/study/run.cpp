#include "sabci/study/run.hpp"

#include "sabci/common/format.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sabci/common/load_error.hpp"
#include "sabci/common/log.hpp"
#include "sabci/control/goal_controller.hpp"
#include "sabci/control/process_controller.hpp"
#include "sabci/decode/online_decoder.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/decode/replay.hpp"
#include "sabci/session/lsl_streams.hpp"
#include "sabci/robot/pick_place.hpp"
#include "sabci/sim/sim_experimenter.hpp"
#include "sabci/sim/simulated_behaviour.hpp"
#include "sabci/sim/simulated_sensors.hpp"
#include "sabci/analysis/timing.hpp"
#include "sabci/study/timing_check.hpp"
#include "sabci/session/bids_files.hpp"

namespace sabci::study {

namespace {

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
  Bci bci() const override { return Bci::kAny; }
  void prepare(Done done) override { act(0, {}, std::move(done)); }
  void act(int trial, Decision d, Done done) override {
    protocol::ActionReport r;
    r.trial = trial;
    r.decision = d;
    r.task.kind = protocol::ActionKind::kNone;
    r.start_s = r.end_s = clock_.nowSeconds();
    done(std::move(r));
  }
  void cancel() override {}

 private:
  time::Clock& clock_;
};

}  // namespace

// Everything a run owns, in the order it is built (and torn down in reverse).
struct Run::Parts final : protocol::IntentSource {
  RunConfig config;
  protocol::Protocol proto, run_proto;
  rig::Rig rig;
  std::unique_ptr<time::Clock> clock;
  std::unique_ptr<station::Station> station;
  std::optional<decode::OnlineDecoder> decoder;
  std::unique_ptr<session::Recorder> recorder;
  std::unique_ptr<protocol::SessionEngine> engine;
  std::unique_ptr<vision::Sight> sight;  // the run's camera and one locator: the controller's and the monitor's
  std::unique_ptr<protocol::Controller> controller;
  std::unique_ptr<sim::SimExperimenter> experimenter;
  std::unique_ptr<sim::SimulatedBehaviour> behaviour;
  std::unique_ptr<sim::SimulatedSensorsHook> sensors;  // the simulated amplifier's timing sensors (rig sensors:)
  std::unique_ptr<session::LslStreams> streams;
  std::unique_ptr<DeviceMonitor> monitor;
  std::vector<RunObserver*> observers;  // fixed once start() runs
  // The engine's first observer: at the end the monitor stops (its last servo reads for the
  // robot log made and handed to the recorder) before the recorder closes the files.
  struct MonitorEnds final : protocol::SessionObserver {
    Parts& p;
    explicit MonitorEnds(Parts& parts) : p(parts) {}
    void onFinished(double, bool) override {
      if (p.monitor) p.monitor->stop();
    }
  } monitor_ends{*this};

  void askIntent(int trial) override {
    for (auto* o : observers) o->onIntentRequested(trial);
  }
  // On the run's thread, in order with everything else the observers hear.
  void post(std::function<void()> f) { clock->schedule(clock->now(), std::move(f)); }
};

Run::Run(std::unique_ptr<Parts> parts) : p_(std::move(parts)) {}

Run::~Run() = default;

Result<std::unique_ptr<Run>> Run::open(const RunConfig& c) {
  auto p = std::make_unique<Parts>();
  p->config = c;
  p->proto = protocol::loadProtocol(c.protocol_file);
  p->rig = rig::loadRig(c.rig_file);
  if (p->rig.sensors.check.required && !c.timing_check && !passedTimingCheckToday(c.root, p->rig.name))
    return makeError(ErrorCode::kRefused, "rig " + p->rig.name + " requires a passed timing check from today (sensors.check.required): " +
                                              "sabci-cli timing check --rig " + c.rig_file.string() + " --out " + c.root.string() +
                                              ", or the console's Timing check");
  const protocol::Protocol& proto = p->proto;
  std::optional<decode::Model> model;
  if (!c.model_file.empty()) {
    auto m = decode::loadModel(c.model_file);
    if (!m) return m.error();
    model = std::move(*m);
    if (!c.artefact_gate) model->layout.gate.potato.reset();
    if (c.freeze_adaptation) model->adaptation.on = false;
    // the decision is taken on the model's window after the onset (and the margin after it a
    // zero-phase filter reads): it must lie within the stimulus
    const auto& l = model->layout;
    if (l.window_end_s + l.margin_after_s > proto.stimulus_s + 1e-9 || l.window_start_s < -proto.cross_s - proto.beep_s)
      return makeError(ErrorCode::kBadInput,
                       c.model_file.string() + ": the model's window " + decimal(l.window_start_s) + "-" +
                           decimal(l.window_end_s) + " s" +
                           (l.margin_after_s > 0 ? " and " + decimal(l.margin_after_s) + " s after it" : "") +
                           " does not lie within protocol " + proto.name + "'s trial (stimulus " +
                           decimal(proto.stimulus_s) + " s)");
  }
  if (proto.classify && !model)
    return makeError(ErrorCode::kBadInput, "protocol " + proto.name + " classifies every stimulus: give --model");
  const bool classify = proto.classify || model.has_value();
  p->run_proto = proto;
  p->run_proto.classify = classify;

  if (c.speed == Speed::kMax)
    p->clock = std::make_unique<time::VirtualClock>();
  else
    p->clock = std::make_unique<time::SystemClock>(c.rate);
  time::Clock& clock = *p->clock;

  const std::string task = session::bidsLabel(proto.name);
  const int run = c.run > 0 ? c.run : session::nextFreeRun(c.root, c.participant, c.session, task);
  const std::uint64_t seed = runSeed(c.seed, c.participant, c.session, run);

  station::StationOptions so;
  so.seed = seed;
  so.sim_profile = c.sim_profile;
  so.session = c.session;
  so.need_robot = proto.bci != protocol::Bci::kAny;
  so.as_fast_as_possible = c.speed == Speed::kMax;
  // refused before any device is opened
  const bool simulated = station::Station::fullySimulated(p->rig, so.need_robot);
  if (c.speed == Speed::kMax && !simulated)
    return makeError(ErrorCode::kBadInput, "--speed max runs on simulated devices only (rig " + p->rig.name +
                                               " has real ones): use --speed 1");
  if (c.speed == Speed::kRealTime && c.rate != 1.0 && !simulated)
    return makeError(ErrorCode::kBadInput, "a faster-than-real-time rehearsal runs on simulated devices only (rig " +
                                               p->rig.name + " has real ones)");
  auto opened = station::Station::open(p->rig, clock, so);
  if (!opened) return opened.error();
  p->station = std::move(*opened);
  station::Station& st = *p->station;
  const eeg::StreamInfo& info = st.eeg().info();

  if (model) {
    auto d = decode::OnlineDecoder::fromModel(std::move(*model), info.labels, info.sampling_rate_hz);
    if (!d) return makeError(ErrorCode::kBadInput, c.model_file.string() + ": " + d.error().message);
    p->decoder = std::move(*d);
  }

  session::RecordingSetup rs;
  rs.root = c.root;
  rs.participant = c.participant;
  rs.session = c.session;
  rs.run = run;
  rs.task = task;
  rs.task_description = "sabci protocol " + proto.name + " (" + std::string(name(proto.bci)) + ")";
  rs.channels = info.labels;
  rs.rate_hz = info.sampling_rate_hz;
  rs.device = st.eegDescription();
  if (st.simulatedParticipant()) rs.manufacturer = "sabci (simulated participant)";
  rs.protocol_file = c.protocol_file;
  rs.rig_file = c.rig_file;
  rs.model_file = c.model_file;
  // a simulated amplifier with timing sensors and no participant window: the simulated display
  // flips each on-screen event and reports it, as the window does (sim/simulated_sensors.hpp)
  const bool sim_display = st.simulatedParticipant() && p->rig.sensors.any() && !c.expect_displayed;
  rs.expect_displayed = c.expect_displayed || sim_display;
  // The rig's other LSL streams (record:), found before anything is written: one missing refuses the run.
  std::unique_ptr<session::LslRecording> extra;
  if (!p->rig.record.empty()) {
    if (c.speed != Speed::kRealTime || c.rate != 1.0)
      return makeError(ErrorCode::kBadInput, "rig " + p->rig.name + " records other LSL streams: they run in real time (--speed 1)");
    std::vector<std::string> specs;
    for (const auto& d : p->rig.record) specs.push_back(d.arg);
    auto recording = session::LslRecording::open(specs);
    if (!recording) return recording.error();
    extra = std::move(*recording);
  }
  auto recorder = session::Recorder::create(rs);
  if (!recorder) return recorder.error();
  p->recorder = std::move(*recorder);
  session::Recorder& rec = *p->recorder;
  if (extra) rec.recordLsl(std::move(extra));

  p->engine = std::make_unique<protocol::SessionEngine>(p->run_proto, protocol::planRun(proto, seed), clock, st.eeg());
  protocol::SessionEngine& engine = *p->engine;
  engine.addObserver(&p->monitor_ends);
  engine.addObserver(&rec);
  if (p->decoder) engine.setDecoder(&*p->decoder);

  // The controller of the protocol's BCI.
  control::ProcessController* process = nullptr;
  if (st.hasRobot()) {
    rec.recordArmCommands(st.arm());
    p->sight = std::make_unique<vision::Sight>(st.camera(), st.visionSettings());
    if (proto.bci == protocol::Bci::kProcessControl) {
      auto pc = std::make_unique<control::ProcessController>(
          st.arm(), clock, proto.home_mm.value_or(robot::Arm::homeMm()), proto.target_mm);
      process = pc.get();
      p->controller = std::move(pc);
    } else {
      const robot::PickPlaceSettings pps;
      auto gc = std::make_unique<control::GoalController>(st.arm(), *p->sight, clock, pps);
      gc->on_vision = [&rec, &clock](int trial, const vision::Frame& f, const vision::LocateResult& l) {
        rec.logVision(trial, clock.nowSeconds(), f, l);  // session time
      };
      if (sim::SimWorld* world = st.world(); world && p->rig.camera.isSimulated()) {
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
        p->experimenter = std::make_unique<sim::SimExperimenter>(seed, feasible);
        world->setItems(p->experimenter->shuffle(world->items()));
        sim::SimExperimenter* ex = p->experimenter.get();
        gc->on_task_done = [world, ex](int) { world->setItems(ex->shuffle(world->items())); };
      }
      p->controller = std::move(gc);
    }
    Parts* parts = p.get();
    st.arm().addCommandListener([parts](const robot::ArmCommand& cmd) {
      for (auto* o : parts->observers) o->onArmCommand(cmd);
    });
  } else if (classify) {
    p->controller = std::make_unique<NoRobot>(clock);
  }
  if (p->controller) engine.setController(p->controller.get());

  if (eeg::SimulatedParticipant* sp = st.simulatedParticipant()) {
    sp->setRepetition(run);
    sp->setOnline(classify);
    p->behaviour = std::make_unique<sim::SimulatedBehaviour>(*sp, engine, seed, process);
    engine.addObserver(p->behaviour.get());
    if (p->rig.sensors.any()) {
      sp->setSensors(sim::simulatedSensors(p->rig.sensors, info.labels));
      p->sensors = std::make_unique<sim::SimulatedSensorsHook>(*sp, engine, clock, p->rig.sensors, proto.beep_s, seed, sim_display);
      engine.addObserver(p->sensors.get());
    }
    engine.setIntentSource(p->behaviour.get());
  } else if (c.answers_intents) {
    engine.setIntentSource(p.get());
  } else if (proto.ask_intent) {
    return makeError(ErrorCode::kBadInput, "protocol " + proto.name + " asks the participant's intent: no one to ask");
  }
  if (c.lsl_markers || c.lsl_eeg) {
    auto ss = session::LslStreams::open(info, c.lsl_eeg, p->clock.get());
    if (!ss) return ss.error();
    p->streams = std::move(*ss);
    engine.addObserver(p->streams.get());
  }
  MonitorSettings ms = c.monitor;
  ms.reads_off_thread = c.speed == Speed::kRealTime;  // a wall clock: reads that block would delay the timeline
  p->monitor = std::make_unique<DeviceMonitor>(st, clock, p->sight.get(), ms);

  RunInfo ri;
  ri.protocol = proto.name;
  ri.bci = proto.bci;
  ri.run = run;
  ri.trials = engine.trialCount();
  ri.planned_s = engine.plannedTotalS();
  ri.speed = c.speed;
  ri.rate = c.speed == Speed::kMax ? 0.0 : c.rate;
  ri.eeg = info;
  ri.rig = p->rig.name;
  ri.has_robot = st.hasRobot();
  if (st.hasRobot()) ri.model = &st.model();
  ri.target_mm = proto.target_mm;
  if (proto.home_mm) ri.home_mm = *proto.home_mm;
  ri.participant_view = proto.participant_view;
  ri.participant_coordinates = proto.participant_coordinates;
  ri.camera_sees_robot = p->rig.camera_sees_robot;
  if (p->rig.sensors.photodiode) ri.photodiode_patch = p->rig.sensors.patch;
  auto r = std::unique_ptr<Run>(new Run(std::move(p)));
  r->info_ = std::move(ri);
  return r;
}

void Run::addObserver(RunObserver* o) {
  if (started_.load() || !o) return;
  p_->observers.push_back(o);
  p_->engine->addObserver(o);
}

Result<RunOutcome> Run::start() {
  if (started_.exchange(true)) return makeError(ErrorCode::kRefused, "the run has already been started");
  protocol::SessionEngine& engine = *p_->engine;
  // The run's own watch: the device monitor's life, and the failure policy's escalation of an
  // arm that failed safe during an action (held; the session pauses until the experimenter resumes).
  struct RunHook final : protocol::SessionObserver {
    Parts& p;
    std::int64_t arm_faults = 0;
    explicit RunHook(Parts& parts) : p(parts) {}
    void onStarted() override {
      p.monitor->start([this](const DeviceSnapshot& s) {
        for (auto* o : p.observers) o->onDevices(s);
      });
    }
    void onAction(const protocol::ActionReport& r) override {
      session::Recorder* rec = p.recorder.get();  // the recorder never reads a device: the monitor does
      p.monitor->afterAction([rec, r](const DeviceMonitor::ServoStates& state) { rec->logArmState(r, state); });
      if (!p.station->hasRobot()) return;
      const std::int64_t now = p.station->arm().faults();
      if (now > arm_faults) p.engine->reportFault("robot", r.error.empty() ? "a servo failed" : r.error);
      arm_faults = now;
    }
    void onEeg(const eeg::EegChunk& c) override { p.monitor->onEeg(c); }
  } hook(*p_);
  if (p_->station->hasRobot()) {
    robot::Arm* arm = &p_->station->arm();
    engine.setResumeGuard([arm] { return !arm->stopEngaged(); });
  }
  engine.addObserver(&hook);
  log::info("session", "run ", info_.run, " of ", info_.protocol, " (", info_.trials, " stimuli, about ",
            info_.planned_s, " s) on rig ", info_.rig);
  running_ = true;
  const auto wall0 = std::chrono::steady_clock::now();
  const Status ran = engine.run();
  running_ = false;
  if (!ran) return ran.error();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (p_->decoder)
    if (auto adapted = p_->decoder->adaptedModel()) {  // the run's co-adaptation, as a model of its own
      const auto& files = p_->recorder->files();
      nlohmann::json& prov = adapted->provenance;
      if (!prov.is_object()) prov = nlohmann::json::object();
      prov["adapted"] = {{"from", p_->config.model_file.filename().string()},
                         {"run", files.eeg.filename().string()},
                         {"trials_adapted", p_->decoder->adaptationTrials()},
                         {"log", files.decisions.filename().string() + " (column adapted)"}};
      if (auto saved = p_->recorder->saveAdaptedModel(decode::modelJson(*adapted)); !saved)
        log::warn("session", saved.error().message);
    }

  RunOutcome out;
  out.protocol = info_.protocol;
  out.bci = info_.bci;
  out.run = info_.run;
  out.trials = engine.trialCount();
  out.aborted = engine.aborted();
  out.decisions = engine.decisions();
  out.actions = engine.actions();
  out.performance = analysis::runPerformance(p_->proto, out.decisions, out.actions);
  out.files = p_->recorder->files();
  if (p_->rig.sensors.any() && !engine.aborted()) {  // the run times itself: its sensors, into its recording
    auto t = analysis::measureRecording(out.files.eeg);
    if (!t) {
      out.timing_error = t.error();
      log::warn("session", "timing: ", t.error().message);
    } else if (auto w = analysis::writeTimingSidecars(*t); !w) {
      log::warn("session", "timing: ", w.error().message);
    } else {
      out.files.timing = session::runLayoutOfEeg(out.files.eeg).timing;
      log::info("session", analysis::timingNotes(*t));
    }
    if (t) out.timing = std::move(*t);
  }
  out.virtual_s = engine.endS();
  out.wall_s = wall;
  return out;
}

void Run::pause() { p_->engine->pause(); }

Status Run::resume() {
  if (stopEngaged()) return makeError(ErrorCode::kRefused, "the emergency stop is engaged: release it first");
  p_->engine->resume();
  return {};
}

void Run::abort() { p_->engine->abort(); }

void Run::emergencyStop() {
  if (p_->station->hasRobot()) p_->station->arm().emergencyStop();  // the latch, then the hold, on this thread
  p_->engine->pause();
  log::warn("session", "EMERGENCY STOP: arm held, session pauses at the trial boundary");
  Parts* p = p_.get();
  p->post([p] {
    for (auto* o : p->observers) o->onStopChanged(true);
  });
}

void Run::releaseStop() {
  if (!stopEngaged()) return;
  p_->station->arm().releaseStop();
  log::info("session", "emergency stop released");
  Parts* p = p_.get();
  p->post([p] {
    for (auto* o : p->observers) o->onStopChanged(false);
  });
}

bool Run::stopEngaged() const { return p_->station->hasRobot() && p_->station->arm().stopEngaged(); }

void Run::answerIntent(int trial, std::optional<MiClass> cls) { p_->engine->answerIntent(trial, cls); }

void Run::reportDisplayed(std::int64_t event_id) {
  if (!running_.load()) return;
  p_->engine->reportDisplayed(event_id, sessionNow());
}

double Run::sessionNow() const {
  if (!running_.load() || !p_->clock->sessionStarted()) return -1.0;
  return p_->clock->nowSeconds();  // the run's clock is on session time
}

std::int64_t Run::faults() const { return p_->engine->faults(); }

station::Station& Run::devicesForTesting() { return *p_->station; }

JobProgress Run::jobProgress() const {
  const Progress p = progress();
  JobProgress j;
  j.done = std::max(0, p.trial - 1);
  j.total = p.trials;
  j.step = "trial " + std::to_string(p.trial) + " of " + std::to_string(p.trials);
  j.stop_engaged = p.stop_engaged;
  return j;
}

Progress Run::progress() const {
  const protocol::SessionEngine& e = *p_->engine;
  Progress pr;
  pr.trial = e.currentTrial();
  pr.trials = e.trialCount();
  pr.remaining_s = e.plannedRemainingS();
  pr.total_s = e.plannedTotalS();
  pr.session_s = std::max(0.0, sessionNow());
  pr.phase = e.phase();
  pr.stop_engaged = stopEngaged();
  pr.intent_question = e.openIntentQuestion();
  return pr;
}

}  // namespace sabci::study
