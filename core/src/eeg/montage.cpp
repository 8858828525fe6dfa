#include "sabci/eeg/montage.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>

namespace sabci::eeg::montage {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d sph(double polar_deg, double azimuth_deg) {  // polar from the vertex, azimuth from the nose to the right
  const double t = polar_deg * kDeg, p = azimuth_deg * kDeg;
  return {std::sin(t) * std::sin(p), std::sin(t) * std::cos(p), std::cos(t)};
}

Eigen::Vector3d slerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double f) {
  const double w = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  if (w < 1e-12) return a;
  return (std::sin((1 - f) * w) * a + std::sin(f * w) * b) / std::sin(w);
}

// The 10-10 system: the circumference ring (Fpz, Fp2, AF8, F8, FT8, T8, ... 18° apart, 72°
// from the vertex), the two midlines in 18° (10 %) steps, and each coronal row spaced evenly
// along the arc from its ring electrode to its midline electrode.
std::map<std::string, Eigen::Vector3d> buildPositions() {
  std::map<std::string, Eigen::Vector3d> m;
  const char* ring[] = {"Fpz", "Fp2", "AF8", "F8", "FT8", "T8", "TP8", "P8", "PO8", "O2",
                        "Oz",  "O1",  "PO7", "P7", "TP7", "T7", "FT7", "F7", "AF7", "Fp1"};
  for (int i = 0; i < 20; ++i) m[ring[i]] = sph(72.0, 18.0 * i);
  m["Cz"] = sph(0, 0);
  const char* front[] = {"FCz", "Fz", "AFz"};
  const char* back[] = {"CPz", "Pz", "POz"};
  for (int i = 0; i < 3; ++i) {
    m[front[i]] = sph(18.0 * (i + 1), 0);
    m[back[i]] = sph(18.0 * (i + 1), 180);
  }
  m["Iz"] = sph(90, 180);
  m["Nz"] = sph(90, 0);
  m["T9"] = sph(90, -90);
  m["T10"] = sph(90, 90);
  // Rows: left ring electrode, numbered sites towards the midline, midline electrode.
  struct Row {
    const char* prefix;
    const char* left_ring;
    const char* right_ring;
    const char* mid;
    int steps;  // ring -> midline steps
  };
  const Row rows[] = {{"AF", "AF7", "AF8", "AFz", 4}, {"F", "F7", "F8", "Fz", 4},   {"FC", "FT7", "FT8", "FCz", 4},
                      {"C", "T7", "T8", "Cz", 4},     {"CP", "TP7", "TP8", "CPz", 4}, {"P", "P7", "P8", "Pz", 4},
                      {"PO", "PO7", "PO8", "POz", 4}};
  for (const Row& r : rows) {
    // left: odd numbers 7 (ring) ... 1; right: even 8 ... 2
    for (int k = 1; k < r.steps; ++k) {
      const double f = static_cast<double>(k) / r.steps;
      const int left_number = 7 - 2 * k, right_number = 8 - 2 * k;
      m[std::string(r.prefix) + std::to_string(left_number)] = slerp(m[r.left_ring], m[r.mid], f).normalized();
      m[std::string(r.prefix) + std::to_string(right_number)] = slerp(m[r.right_ring], m[r.mid], f).normalized();
    }
  }
  return m;
}

const std::map<std::string, Eigen::Vector3d>& positions() {
  static const auto m = buildPositions();
  return m;
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string normalise(const std::string& raw) {
  std::string s = raw;
  // strip reference suffixes and common prefixes: "EEG C3-REF", "C3-A1"
  if (upper(s).rfind("EEG ", 0) == 0) s = s.substr(4);
  if (const auto dash = s.find('-'); dash != std::string::npos && dash > 0) s = s.substr(0, dash);
  std::string core;
  for (char c : s)
    if (c != '.' && c != ' ' && c != '_') core += c;
  // Canonical capitalisation: compare case-insensitively with the known sites (and old names).
  const std::string u = upper(core);
  for (const auto& [name, pos] : positions())
    if (upper(name) == u) return name;
  for (const char* old : {"T3", "T4", "T5", "T6"})
    if (u == old) return old;
  // trimmed, as given
  const auto b = raw.find_first_not_of(' '), e = raw.find_last_not_of(' ');
  return b == std::string::npos ? std::string() : raw.substr(b, e - b + 1);
}

std::string modernName(const std::string& label) {
  const std::string n = normalise(label);
  if (n == "T3") return "T7";
  if (n == "T4") return "T8";
  if (n == "T5") return "P7";
  if (n == "T6") return "P8";
  return n;
}

bool sameSite(const std::string& a, const std::string& b) { return modernName(a) == modernName(b); }

std::optional<Eigen::Vector3d> position(const std::string& label) {
  const auto it = positions().find(modernName(label));
  if (it == positions().end()) return std::nullopt;
  return it->second;
}

double angleDeg(const std::string& a, const std::string& b) {
  const auto pa = position(a), pb = position(b);
  if (!pa || !pb) return NAN;
  return std::acos(std::clamp(pa->dot(*pb), -1.0, 1.0)) / kDeg;
}

std::vector<std::size_t> neighbours(const std::vector<std::string>& labels, std::size_t channel, Laplacian kind) {
  // One 10-10 step is 18° of arc; rows are not exactly on a grid, so allow 1.5 steps.
  const double lo = kind == Laplacian::kSmall ? 1.0 : 27.0, hi = kind == Laplacian::kSmall ? 27.0 : 54.0;
  std::vector<std::pair<double, std::size_t>> c;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (i == channel) continue;
    const double a = angleDeg(labels[channel], labels[i]);
    if (std::isfinite(a) && a > lo && a <= hi) c.emplace_back(a, i);
  }
  std::sort(c.begin(), c.end());
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < c.size() && k < 4; ++k) out.push_back(c[k].second);
  return out;
}

ChannelKind kindOf(const std::string& label) {
  const std::string u = upper(label);
  auto has = [&u](const char* w) { return u.find(w) != std::string::npos; };
  if (position(label)) return ChannelKind::kEeg;
  if (has("EOG")) return ChannelKind::kEog;
  if (has("EMG")) return ChannelKind::kEmg;
  if (has("ECG") || has("EKG")) return ChannelKind::kEcg;
  if (has("STATUS") || has("TRIG") || u.rfind("STI", 0) == 0) return ChannelKind::kMisc;
  // an amplifier's auxiliary inputs: timing sensors (a photodiode, the sound card), never EEG
  if (u.rfind("AUX", 0) == 0 || has("PHOTO") || has("AUDIO") || has("SOUND") || has("MIC")) return ChannelKind::kMisc;
  return ChannelKind::kEeg;
}

const char* kindName(ChannelKind k) {
  switch (k) {
    case ChannelKind::kEeg: return "EEG";
    case ChannelKind::kEog: return "EOG";
    case ChannelKind::kEmg: return "EMG";
    case ChannelKind::kEcg: return "ECG";
    case ChannelKind::kMisc: return "MISC";
  }
  return "EEG";
}

const std::vector<std::string>& knownSites() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> s;
    for (const auto& [name, pos] : positions()) s.push_back(name);
    return s;
  }();
  return v;
}

}  // namespace sabci::eeg::montage
