#include "report_study.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <tuple>

#include "sabci/common/load_error.hpp"
#include "sabci/eeg/recording.hpp"

namespace sabci::analysis::report {

namespace fs = std::filesystem;

const char* kindName(RunKind k) {
  switch (k) {
    case RunKind::kTraining: return "training";
    case RunKind::kCued: return "cued";
    case RunKind::kUncued: return "uncued";
  }
  return "?";
}

const SessionModel* Study::model(const std::string& subject, int session) const {
  for (const auto& m : models)
    if (m.subject == subject && m.session == session) return &m;
  return nullptr;
}

bool Use::covers(const StudyRun& r) const {
  return r.subject == subject->id && (r.kind == RunKind::kTraining || r.protocol.bci == bci);
}

std::string Use::label() const { return subject->id + ", " + std::string(text(bci)); }

std::vector<Use> Study::uses() const {
  std::vector<Use> out;
  for (const Subject& s : subjects) {
    std::vector<protocol::Bci> bcis(s.bcis.begin(), s.bcis.end());
    if (bcis.empty()) bcis.push_back(protocol::Bci::kAny);
    for (const auto bci : bcis) {
      Use u;
      u.subject = &s;
      u.bci = bci;
      for (const auto& r : runs)
        if (u.covers(r)) u.sessions.insert(r.session);
      for (const auto& t : s.p300)
        if (t.bci == bci) u.p300.push_back(&t);
      out.push_back(std::move(u));
    }
  }
  return out;
}

double Study::trainingAccuracy(const StudyRun& r) const {
  const std::string name = r.eeg.filename().string();
  for (const auto& m : models)
    for (const auto& t : m.model.training_runs)
      if (m.subject == r.subject && fs::path(t.file).filename() == name) return t.accuracy;
  return NAN;
}

namespace {

Result<std::vector<StudyRun>> findRuns(const fs::path& root) {
  static const std::regex name_re(R"(sub-([A-Za-z0-9]+)_ses-([0-9]+)_task-([A-Za-z0-9]+)_run-([0-9]+)_eeg\.bdf)");
  std::vector<StudyRun> runs;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !std::regex_match(name, m, name_re)) continue;
    StudyRun r;
    r.eeg = e.path();
    r.subject = m[1];
    r.session = std::stoi(m[2]);
    r.task = m[3];
    r.run = std::stoi(m[4]);
    r.layout = session::runLayoutOfEeg(e.path());
    if (!fs::exists(r.layout.protocol_copy)) continue;  // not a sabci run
    try {
      r.protocol = protocol::loadProtocol(r.layout.protocol_copy);
      r.kind = r.protocol.bci == protocol::Bci::kAny ? RunKind::kTraining
               : r.protocol.cued()                   ? RunKind::kCued
                                                     : RunKind::kUncued;
      r.performance = performanceFromFiles(r.protocol, r.layout.events, r.layout.decisions);
    } catch (const LoadError& err) {
      return makeError(ErrorCode::kBadInput, err.what());
    }
    runs.push_back(std::move(r));
  }
  std::sort(runs.begin(), runs.end(), [](const StudyRun& a, const StudyRun& b) {
    return std::tie(a.subject, a.session, a.task, a.run) < std::tie(b.subject, b.session, b.task, b.run);
  });
  return runs;
}

// The models the runs used and those kept with the study (ROOT/derivatives/sabci-models/, a
// session's classifier that no run used when one classifier was chosen per participant), each
// placed at its training session (Table III).
std::vector<SessionModel> sessionModels(const fs::path& root, const std::vector<StudyRun>& runs) {
  static const std::regex ses_re(R"(sub-([A-Za-z0-9]+)_ses-([0-9]+)_)");
  // (file, the participant and session it is placed at when it names no training run of theirs)
  std::vector<std::tuple<fs::path, std::string, int>> files;
  for (const auto& r : runs)
    if (fs::exists(r.layout.model_copy)) files.emplace_back(r.layout.model_copy, r.subject, r.session);
  std::error_code ec;
  const fs::path kept = root / "derivatives" / "sabci-models";
  if (fs::is_directory(kept, ec)) {
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(kept, ec))
      if (e.is_regular_file() && e.path().extension() == ".json") found.push_back(e.path());
    std::sort(found.begin(), found.end());
    for (const auto& f : found) files.emplace_back(f, "", 0);
  }
  std::vector<SessionModel> out;
  for (const auto& [file, used_by, used_in] : files) {
    auto m = decode::loadModel(file);
    if (!m) continue;
    SessionModel s;
    s.subject = used_by;
    s.session = used_in;
    int trained_in = 0;
    for (const auto& t : m->training_runs) {
      std::smatch g;
      const std::string f = fs::path(t.file).filename().string();
      if (!std::regex_search(f, g, ses_re)) continue;
      if (s.subject.empty()) s.subject = g[1];  // a kept model: its training runs name the participant
      if (g[1] == s.subject) trained_in = std::max(trained_in, std::stoi(g[2]));
    }
    if (s.subject.empty()) continue;  // a kept model that names no run of this study
    if (trained_in > 0) {
      s.session = trained_in;
      s.from_training_runs = true;
      std::tie(s.train_mean, s.train_sd) = decode::meanSdOfRuns(m->training_runs);
      s.train_runs = static_cast<int>(m->training_runs.size());
    }
    if (m->cv) {
      s.cv_mean = m->cv->mean_accuracy;
      s.cv_sd = m->cv->sd_accuracy;
    }
    const bool known = std::any_of(out.begin(), out.end(), [&](const SessionModel& o) {
      return o.subject == s.subject && o.session == s.session && (o.from_training_runs || !s.from_training_runs);
    });
    if (known) continue;
    // one model per session: one from training runs replaces a placed-where-used one
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](const SessionModel& o) { return o.subject == s.subject && o.session == s.session; }),
              out.end());
    s.model = std::move(*m);
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(),
            [](const SessionModel& a, const SessionModel& b) { return std::tie(a.subject, a.session) < std::tie(b.subject, b.session); });
  return out;
}

Result<TaskP300> taskP300(const std::vector<StudyRun>& runs, const std::string& subject, const std::string& task) {
  TaskP300 t;
  t.task = task;
  for (const auto& r : runs)
    if (r.subject == subject && r.task == task) t.bci = r.protocol.bci;
  P300Settings ps;
  std::map<std::string, int> n;
  for (const auto& r : runs) {
    if (r.subject != subject || r.task != task) continue;
    auto rec = eeg::loadRecording(r.eeg);
    if (!rec) return rec.error();
    auto avg = p300Averages(*rec, {{"IMAGINE", "IMAGINE"}}, ps);
    if (!avg) continue;
    for (const auto& a : *avg) {
      auto& g = t.grand[a.channel];
      if (g.empty()) g.assign(a.uv.size(), 0.0);
      for (std::size_t i = 0; i < a.uv.size() && i < g.size(); ++i) g[i] += a.uv[i];
      ++n[a.channel];
      if (t.t_ms.empty())
        for (std::size_t i = 0; i < a.uv.size(); ++i) t.t_ms.push_back(1000.0 * a.timeS(i));
      t.rows.push_back(p300Row(r.eeg.filename().string(), 0, a, ps));
    }
  }
  for (auto& [ch, g] : t.grand)
    for (double& v : g) v /= n[ch];
  auto st = fatigueStats(t.rows, subject, "IMAGINE", task);
  if (st) {
    t.stats = *st;
    double best = 2;
    for (const auto& [ch, c] : st->one_way)
      if (c.latency_p < best) best = c.latency_p, t.best_channel = ch;
  } else {
    t.stats_error = st.error().message;
  }
  if (t.best_channel.empty() && !t.grand.empty()) t.best_channel = t.grand.begin()->first;
  return t;
}

}  // namespace

Result<Study> collectStudy(const fs::path& root) {
  if (!fs::is_directory(root)) return makeError(ErrorCode::kBadInput, root.string() + ": not a folder");
  auto runs = findRuns(root);
  if (!runs) return runs.error();
  if (runs->empty()) return makeError(ErrorCode::kNotFound, root.string() + ": no sabci run recordings in it");
  Study st;
  st.runs = std::move(*runs);
  st.models = sessionModels(root, st.runs);
  std::set<std::string> ids;
  for (const auto& r : st.runs) ids.insert(r.subject);
  for (const auto& id : ids) {
    Subject s;
    s.id = id;
    std::set<std::string> uncued;
    for (const auto& r : st.runs) {
      if (r.subject != id) continue;
      s.sessions.insert(r.session);
      if (r.protocol.bci != protocol::Bci::kAny) s.bcis.insert(r.protocol.bci);
      if (r.kind == RunKind::kUncued) uncued.insert(r.task);
    }
    for (const auto& task : uncued) {
      auto t = taskP300(st.runs, id, task);
      if (!t) return t.error();
      s.p300.push_back(std::move(*t));
    }
    st.subjects.push_back(std::move(s));
  }
  return st;
}

}  // namespace sabci::analysis::report
