#include "sabci/rig/rig.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "common/yaml_file.hpp"
#include "sabci/common/paths.hpp"

namespace sabci::rig {

const std::vector<std::string>& paperMontage() {
  static const std::vector<std::string> m{"FP1", "FP2", "F3", "F4", "C3", "C4", "P3", "P4", "O1", "O2",
                                          "F7",  "F8",  "T3", "T4", "T5", "T6", "Cz", "Fz", "Pz"};
  return m;
}

const Servo* Rig::servoForJoint(const std::string& joint) const {
  for (const auto& s : servos)
    if (s.joint == joint) return &s;
  return nullptr;
}

std::string_view name(DeviceKind k) {
  switch (k) {
    case DeviceKind::kSim:
      return "sim";
    case DeviceKind::kFile:
      return "file";
    case DeviceKind::kLsl:
      return "lsl";
    case DeviceKind::kDynamixel:
      return "dynamixel";
    case DeviceKind::kV4l2:
      return "v4l2";
  }
  return "?";
}

std::optional<DeviceKind> parseDeviceKind(std::string_view s) {
  for (DeviceKind k : {DeviceKind::kSim, DeviceKind::kFile, DeviceKind::kLsl, DeviceKind::kDynamixel, DeviceKind::kV4l2})
    if (name(k) == s) return k;
  return std::nullopt;
}

std::string DeviceSpec::path() const {
  switch (kind) {
    case DeviceKind::kFile:
    case DeviceKind::kDynamixel:  // the baud rate after '@' is the rig's robot_baud
      return arg.substr(0, arg.find('@'));
    case DeviceKind::kV4l2:
      return arg.rfind('/', 0) == 0 ? arg : std::string();
    default:
      return {};
  }
}

std::optional<DeviceSpec> parseDeviceSpec(const std::string& text) {
  const auto colon = text.find(':');
  const auto kind = parseDeviceKind(std::string_view(text).substr(0, colon));
  if (!kind) return std::nullopt;
  return DeviceSpec{*kind, colon == std::string::npos ? "" : text.substr(colon + 1), text};
}

namespace {

std::vector<Servo> defaultServos() {
  return {{"J0", 1, 1, 0.0}, {"J2", 2, 1, 0.0}, {"J3", 3, 1, 0.0}, {"J4", 4, 1, 0.0}, {"J5", 5, 1, 0.0}};
}

DeviceSpec device(const YamlFile& f, const YAML::Node& root, const std::string& key,
                  std::initializer_list<DeviceKind> kinds, DeviceSpec fallback) {
  const YAML::Node n = root[key];
  if (!n) return fallback;
  const std::string text = f.as<std::string>(n, key);
  const std::optional<DeviceSpec> d = parseDeviceSpec(text);
  bool known = false;
  std::string list;
  for (auto k : kinds) {
    known = known || (d && d->kind == k);
    list += (list.empty() ? "" : ", ") + std::string(name(k));
  }
  if (!known) f.fail(n, key, "unknown device '" + text + "' (expected one of: " + list + ")");
  if (!d->isSimulated() && d->arg.empty()) f.fail(n, key, "'" + std::string(name(d->kind)) + ":' needs a value after the colon");
  return *d;
}

}  // namespace

Rig parseRig(const std::string& yaml_text, const std::string& name, const std::filesystem::path& base_dir) {
  const YamlFile f = YamlFile::parse(yaml_text, name);
  const YAML::Node& root = f.root();
  f.allowOnly(root,
              {"name", "eeg", "robot", "camera", "montage", "urdf", "servos", "participant_screen", "sim_profile",
               "seed", "vision", "record", "sensors"},
              "");
  Rig r;
  r.file = name;
  r.name = f.get<std::string>(root, "name", "name", "unnamed rig");
  r.eeg = device(f, root, "eeg", {DeviceKind::kSim, DeviceKind::kFile, DeviceKind::kLsl}, r.eeg);
  r.robot = device(f, root, "robot", {DeviceKind::kSim, DeviceKind::kDynamixel}, r.robot);
  r.camera = device(f, root, "camera", {DeviceKind::kSim, DeviceKind::kV4l2, DeviceKind::kFile}, r.camera);
  if (r.robot.kind == DeviceKind::kDynamixel) {
    const auto at = r.robot.arg.find('@');
    if (at != std::string::npos) {
      try {
        r.robot_baud = std::stoi(r.robot.arg.substr(at + 1));
      } catch (const std::exception&) {
        f.fail(root["robot"], "robot", "baud rate after '@' is not a number");
      }
      if (r.robot_baud <= 0) f.fail(root["robot"], "robot", "baud rate must be positive");
      r.robot.arg = r.robot.arg.substr(0, at);
    }
  }
  if (const YAML::Node rec = root["record"]) {
    if (!rec.IsSequence()) f.fail(rec, "record", "expected a list of LSL streams, e.g. [lsl:type=Markers]");
    for (std::size_t i = 0; i < rec.size(); ++i) {
      const std::string field = "record[" + std::to_string(i) + "]";
      const std::string text = f.as<std::string>(rec[i], field);
      const std::optional<DeviceSpec> d = parseDeviceSpec(text);
      if (!d || d->kind != DeviceKind::kLsl || d->arg.empty())
        f.fail(rec[i], field, "'" + text + "' is not an LSL stream (lsl:NAME or lsl:type=TYPE)");
      r.record.push_back(*d);
    }
    if (r.record.size() > 16) f.fail(rec, "record", "at most 16 streams");
  }
  if (r.eeg.kind == DeviceKind::kFile) r.eeg.arg = paths::resolve(r.eeg.arg, base_dir).string();
  if (r.camera.kind == DeviceKind::kFile) r.camera.arg = paths::resolve(r.camera.arg, base_dir).string();

  if (const YAML::Node m = root["montage"]) {
    if (!m.IsSequence() || m.size() == 0) f.fail(m, "montage", "expected a list of channel labels");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const std::string field = "montage[" + std::to_string(i) + "]";
      const auto label = f.as<std::string>(m[i], field);
      if (!seen.insert(label).second) f.fail(m[i], field, "channel '" + label + "' listed twice");
      r.montage.push_back(label);
    }
  } else {
    r.montage = paperMontage();
  }

  const auto urdf_text = f.get<std::string>(root, "urdf", "urdf", "robot/ax18a_arm.urdf");
  r.urdf = paths::resolve(urdf_text, base_dir);
  {
    std::error_code ec;
    if (!std::filesystem::exists(r.urdf, ec))
      f.fail(root["urdf"] ? root["urdf"] : root, "urdf", "file not found: " + urdf_text);
  }

  if (const YAML::Node s = root["servos"]) {
    f.requireMap(s, "servos");
    std::set<int> ids;
    for (const auto& kv : s) {
      const std::string joint = kv.first.Scalar();
      const std::string field = "servos." + joint;
      f.allowOnly(kv.second, {"id", "direction", "offset_deg"}, field);
      Servo sv;
      sv.joint = joint;
      sv.id = f.get<int>(kv.second, "id", field + ".id");
      sv.direction = f.get<int>(kv.second, "direction", field + ".direction", 1);
      sv.offset_deg = f.get<double>(kv.second, "offset_deg", field + ".offset_deg", 0.0);
      if (sv.id < 0 || sv.id > 252) f.fail(kv.second["id"], field + ".id", "Dynamixel IDs are 0..252");
      if (sv.direction != 1 && sv.direction != -1)
        f.fail(kv.second["direction"], field + ".direction", "must be 1 or -1");
      if (!ids.insert(sv.id).second)
        f.fail(kv.second["id"], field + ".id", "ID " + std::to_string(sv.id) + " used twice");
      r.servos.push_back(sv);
    }
  } else {
    r.servos = defaultServos();
  }

  r.participant_screen = f.get<int>(root, "participant_screen", "participant_screen", 0);
  if (r.participant_screen < 0) f.fail(root["participant_screen"], "participant_screen", "must be 0 or more");
  r.sim_profile = f.get<std::string>(root, "sim_profile", "sim_profile", "default");
  r.seed = f.get<std::uint64_t>(root, "seed", "seed", 1);
  if (const YAML::Node v = root["vision"]) {
    f.allowOnly(v, {"calibration", "sim_camera", "thresholds", "sees_robot"}, "vision");
    r.camera_sees_robot = f.get<bool>(v, "sees_robot", "vision.sees_robot", false);
    if (v["calibration"]) {
      const auto cal = f.get<std::string>(v, "calibration", "vision.calibration");
      r.camera_calibration = paths::resolve(cal, base_dir);
      std::error_code ec;
      if (!std::filesystem::exists(r.camera_calibration, ec))
        f.fail(v["calibration"], "vision.calibration", "file not found: " + cal);
    }
    r.sim_camera = f.get<std::string>(v, "sim_camera", "vision.sim_camera", r.sim_camera);
    if (r.sim_camera != "overhead" && r.sim_camera != "paper" && r.sim_camera != "tilt45" && r.sim_camera != "side")
      f.fail(v["sim_camera"], "vision.sim_camera", "unknown preset (overhead, paper, tilt45, side)");
    if (const YAML::Node t = v["thresholds"]) {
      f.requireMap(t, "vision.thresholds");
      for (const auto& kv : t) {
        const std::string colour = kv.first.Scalar();
        const std::string field = "vision.thresholds." + colour;
        static const std::set<std::string> known{"cyan", "orange", "magenta", "yellow", "disk", "red", "green"};
        if (!known.count(colour))
          f.fail(kv.first, field, "unknown colour (cyan, orange, magenta, yellow, disk, red, green)");
        f.allowOnly(kv.second, {"h", "s_min", "v_min"}, field);
        const YAML::Node h = f.require(kv.second, "h", field + ".h");
        if (!h.IsSequence() || h.size() != 2) f.fail(h, field + ".h", "expected [low, high] hue (0..179)");
        HsvThreshold th;
        th.h_lo = f.as<int>(h[0], field + ".h");
        th.h_hi = f.as<int>(h[1], field + ".h");
        th.s_min = f.get<int>(kv.second, "s_min", field + ".s_min", 0);
        th.v_min = f.get<int>(kv.second, "v_min", field + ".v_min", 0);
        for (int x : {th.h_lo, th.h_hi})
          if (x < 0 || x > 179) f.fail(h, field + ".h", "hue must be 0..179");
        if (th.s_min < 0 || th.s_min > 255) f.fail(kv.second["s_min"], field + ".s_min", "must be 0..255");
        if (th.v_min < 0 || th.v_min > 255) f.fail(kv.second["v_min"], field + ".v_min", "must be 0..255");
        r.colour_thresholds[colour] = th;
      }
    }
  }
  if (const YAML::Node s = root["sensors"]) {
    f.allowOnly(s, {"photodiode", "audio", "patch", "simulated", "check"}, "sensors");
    std::set<std::string> montage(r.montage.begin(), r.montage.end()), used;
    const auto sensor = [&](const char* key) -> std::optional<Sensor> {
      const YAML::Node n = s[key];
      if (!n) return std::nullopt;
      const std::string field = std::string("sensors.") + key;
      f.allowOnly(n, {"channel", "polarity"}, field);
      Sensor out;
      out.channel = f.get<std::string>(n, "channel", field + ".channel");
      if (!montage.count(out.channel))
        f.fail(n["channel"], field + ".channel", "'" + out.channel + "' is not a montage channel");
      if (!used.insert(out.channel).second) f.fail(n["channel"], field + ".channel", "'" + out.channel + "' is the other sensor's");
      const std::string pol = f.get<std::string>(n, "polarity", field + ".polarity", "positive");
      if (pol != "positive" && pol != "negative") f.fail(n["polarity"], field + ".polarity", "positive or negative");
      out.polarity = pol == "positive" ? 1 : -1;
      return out;
    };
    r.sensors.photodiode = sensor("photodiode");
    r.sensors.audio = sensor("audio");
    if (const YAML::Node p = s["patch"]) {
      f.allowOnly(p, {"size_px", "corner", "frames"}, "sensors.patch");
      PhotodiodePatch& pp = r.sensors.patch;
      pp.size_px = f.get<int>(p, "size_px", "sensors.patch.size_px", pp.size_px);
      if (pp.size_px < 8 || pp.size_px > 400) f.fail(p["size_px"], "sensors.patch.size_px", "8..400 pixels");
      pp.frames = f.get<int>(p, "frames", "sensors.patch.frames", pp.frames);
      if (pp.frames < 1 || pp.frames > 60) f.fail(p["frames"], "sensors.patch.frames", "1..60 frames");
      const std::string corner = f.get<std::string>(p, "corner", "sensors.patch.corner", "bottom-left");
      bool known = false;
      for (Corner k : {Corner::kTopLeft, Corner::kTopRight, Corner::kBottomLeft, Corner::kBottomRight})
        if (corner == rig::name(k)) pp.corner = k, known = true;
      if (!known) f.fail(p["corner"], "sensors.patch.corner", "top-left, top-right, bottom-left or bottom-right");
    }
    if (const YAML::Node m = s["simulated"]) {
      f.allowOnly(m, {"display_lag_ms", "display_jitter_ms", "audio_lag_ms", "amplifier_delay_ms", "refresh_hz"},
                  "sensors.simulated");
      SimulatedTiming& st = r.sensors.simulated;
      const auto ms = [&](const char* key, double& v, double hi) {
        const std::string field = std::string("sensors.simulated.") + key;
        v = f.get<double>(m, key, field, v);
        if (!(v >= 0 && v <= hi)) f.fail(m[key], field, "0.." + std::to_string(static_cast<int>(hi)));
      };
      ms("display_lag_ms", st.display_lag_ms, 500);
      ms("display_jitter_ms", st.display_jitter_ms, 50);
      ms("audio_lag_ms", st.audio_lag_ms, 500);
      ms("amplifier_delay_ms", st.amplifier_delay_ms, 500);
      st.refresh_hz = f.get<double>(m, "refresh_hz", "sensors.simulated.refresh_hz", st.refresh_hz);
      if (!(st.refresh_hz >= 20 && st.refresh_hz <= 500)) f.fail(m["refresh_hz"], "sensors.simulated.refresh_hz", "20..500 Hz");
    }
    if (const YAML::Node c = s["check"]) {
      f.allowOnly(c, {"display_jitter_ms", "audio_jitter_ms", "flashes", "required"}, "sensors.check");
      TimingCheckLimits& l = r.sensors.check;
      if (c["display_jitter_ms"]) {
        l.display_jitter_ms = f.get<double>(c, "display_jitter_ms", "sensors.check.display_jitter_ms");
        if (!(*l.display_jitter_ms > 0 && *l.display_jitter_ms <= 100))
          f.fail(c["display_jitter_ms"], "sensors.check.display_jitter_ms", "0..100 ms");
      }
      l.audio_jitter_ms = f.get<double>(c, "audio_jitter_ms", "sensors.check.audio_jitter_ms", l.audio_jitter_ms);
      if (!(l.audio_jitter_ms > 0 && l.audio_jitter_ms <= 100)) f.fail(c["audio_jitter_ms"], "sensors.check.audio_jitter_ms", "0..100 ms");
      l.flashes = f.get<int>(c, "flashes", "sensors.check.flashes", l.flashes);
      if (l.flashes < 4 || l.flashes > 200) f.fail(c["flashes"], "sensors.check.flashes", "4..200");
      l.required = f.get<bool>(c, "required", "sensors.check.required", false);
    }
    if (!r.sensors.any()) f.fail(s, "sensors", "names neither a photodiode nor an audio channel");
  }
  return r;
}

std::string_view name(Corner c) {
  switch (c) {
    case Corner::kTopLeft: return "top-left";
    case Corner::kTopRight: return "top-right";
    case Corner::kBottomLeft: return "bottom-left";
    case Corner::kBottomRight: return "bottom-right";
  }
  return "bottom-left";
}

Rig loadRig(const std::filesystem::path& file) {
  return parseRig(YamlFile::readText(file), file.string(), file.parent_path());
}

std::string thresholdsYaml(const std::map<std::string, HsvThreshold>& thresholds) {
  std::string out = "{";
  for (const auto& [colour, t] : thresholds) {
    if (out.size() > 1) out += ", ";
    out += colour + ": {h: [" + std::to_string(t.h_lo) + ", " + std::to_string(t.h_hi) +
           "], s_min: " + std::to_string(t.s_min) + ", v_min: " + std::to_string(t.v_min) + "}";
  }
  return out + "}";
}

void saveColourThresholds(const std::filesystem::path& file, const std::map<std::string, HsvThreshold>& thresholds) {
  const std::string text = YamlFile::readText(file);
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  auto indent = [](const std::string& l) { return l.find_first_not_of(' '); };  // npos: blank
  auto isBlankOrComment = [&](const std::string& l) {
    const auto i = indent(l);
    return i == std::string::npos || l[i] == '#';
  };
  const std::string entry = "thresholds: " + thresholdsYaml(thresholds);
  std::size_t vision = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind("vision:", 0) == 0) vision = i;
  if (vision == lines.size()) {
    lines.push_back("vision:");
    lines.push_back("  " + entry);
  } else {
    // the block: the indented lines after `vision:`; its entries' indentation from the first one
    std::size_t end = vision + 1, child_indent = 2;
    bool have_indent = false;
    while (end < lines.size() && (isBlankOrComment(lines[end]) || indent(lines[end]) > 0)) {
      if (!isBlankOrComment(lines[end]) && !have_indent) {
        child_indent = indent(lines[end]);
        have_indent = true;
      }
      ++end;
    }
    std::vector<std::string> block;
    for (std::size_t i = vision + 1; i < end; ++i) {
      const std::string& l = lines[i];
      if (!isBlankOrComment(l) && indent(l) == child_indent && l.compare(child_indent, 11, "thresholds:") == 0) {
        // drop the old entry and its deeper-indented continuation lines
        while (i + 1 < end && !isBlankOrComment(lines[i + 1]) && indent(lines[i + 1]) > child_indent) ++i;
        continue;
      }
      block.push_back(l);
    }
    while (!block.empty() && indent(block.back()) == std::string::npos) block.pop_back();  // trailing blank lines
    block.push_back(std::string(child_indent, ' ') + entry);
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(vision + 1),
                lines.begin() + static_cast<std::ptrdiff_t>(end));
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(vision + 1), block.begin(), block.end());
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  const Rig checked = parseRig(out, file.string(), file.parent_path());  // throws: file untouched
  for (const auto& [colour, t] : thresholds) {
    const auto it = checked.colour_thresholds.find(colour);
    if (it == checked.colour_thresholds.end() || it->second.h_lo != t.h_lo || it->second.h_hi != t.h_hi ||
        it->second.s_min != t.s_min || it->second.v_min != t.v_min)
      throw LoadError(file.string(), 0, "vision.thresholds." + colour, "did not survive the rewrite");
  }
  std::error_code ec;
  std::filesystem::copy_file(file, file.string() + ".bak", std::filesystem::copy_options::overwrite_existing, ec);
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o << out;
    if (!o) throw LoadError(file.string(), 0, "vision.thresholds", "cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw LoadError(file.string(), 0, "vision.thresholds", "cannot replace the file: " + ec.message());
}

}  // namespace sabci::rig
