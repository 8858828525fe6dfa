#include "sabci/lsl/config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/parse_number.hpp"
#include "sabci/common/load_error.hpp"
#include "text.hpp"

namespace sabci::lsl {

using text::trim;

double lslClock() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

namespace {

bool isIpv4(const std::string& a) {
  in_addr x{};
  return ::inet_pton(AF_INET, a.c_str(), &x) == 1;
}

// A liblsl set: "{a, b, c}" ("{}" is empty).
bool parseSet(const std::string& v, std::vector<std::string>& out) {
  const std::string t = trim(v);
  if (t.size() < 2 || t.front() != '{' || t.back() != '}') return false;
  out.clear();
  std::stringstream ss(t.substr(1, t.size() - 2));
  std::string item;
  while (std::getline(ss, item, ','))
    if (!trim(item).empty()) out.push_back(trim(item));
  return true;
}

std::vector<std::string> ipv4Only(const std::vector<std::string>& v) {
  std::vector<std::string> out;
  for (const auto& a : v)
    if (isIpv4(a)) out.push_back(a);
  return out;
}

// liblsl's set-valued keys and the members they fill
struct SetKey {
  const char* key;
  std::vector<std::string> Config::*member;
};
constexpr SetKey kSetKeys[] = {
    {"multicast.MachineAddresses", &Config::machine_addresses},
    {"multicast.LinkAddresses", &Config::link_addresses},
    {"multicast.SiteAddresses", &Config::site_addresses},
    {"multicast.OrganizationAddresses", &Config::organization_addresses},
    {"multicast.GlobalAddresses", &Config::global_addresses},
    {"multicast.AddressesOverride", &Config::addresses_override},
    {"lab.KnownPeers", &Config::known_peers},
};

}  // namespace

Config parseConfig(const std::string& text, const std::string& name) {
  Config c;
  std::stringstream in(text);
  std::string line, section;
  int line_no = 0, ports_line = 0;  // ports_line: where BasePort or PortRange was set last
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty() || line[0] == ';' || line[0] == '#') continue;
    if (line.front() == '[' && line.back() == ']') {
      section = trim(line.substr(1, line.size() - 2));
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = section + "." + trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    auto fail = [&](const std::string& problem) { throw LoadError(name, line_no, key, problem); };
    auto integer = [&](int& out, long long lo, long long hi) {
      const auto v = parse::integer(value, lo, hi);
      if (!v) fail("'" + value + "' is not a number in " + std::to_string(lo) + ".." + std::to_string(hi));
      out = static_cast<int>(*v);
    };
    const auto set_key = std::find_if(std::begin(kSetKeys), std::end(kSetKeys),
                                      [&](const SetKey& s) { return key == s.key; });
    if (set_key != std::end(kSetKeys)) {
      if (!parseSet(value, c.*(set_key->member))) fail("'" + value + "' is not a set {a, b, ...}");
    } else if (key == "ports.MulticastPort")
      integer(c.multicast_port, 1, 65535);
    else if (key == "ports.BasePort" || key == "ports.PortRange") {
      // A resolve sends one query per port of the range to this machine and to every known
      // peer: a range beyond kMaxPortRange (liblsl's default is 32) would flood them.
      if (key == "ports.BasePort")
        integer(c.base_port, 1, 65535);
      else
        integer(c.port_range, 1, Config::kMaxPortRange);
      ports_line = line_no;
    } else if (key == "multicast.ResolveScope") {
      if (value != "machine" && value != "link" && value != "site" && value != "organization" && value != "global")
        fail("'" + value + "' is not a scope (machine, link, site, organization, global)");
      c.scope = value;
    } else if (key == "multicast.ListenAddress") {
      if (!value.empty() && !isIpv4(value)) fail("'" + value + "' is not an IPv4 address");
      c.listen_address = value;
    } else if (key == "multicast.TTLOverride")
      integer(c.ttl_override, -1, 255);
    else if (key == "lab.SessionID")
      c.session_id = value;
  }
  if (static_cast<long long>(c.base_port) + c.port_range > 65536)
    throw LoadError(name, ports_line, "ports.PortRange",
                    "BasePort " + std::to_string(c.base_port) + " + PortRange " + std::to_string(c.port_range) +
                        " goes past port 65535");
  return c;
}

Config loadConfig() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("LSLAPICFG")) candidates.emplace_back(env);
  candidates.emplace_back("lsl_api.cfg");
  if (const char* home = std::getenv("HOME")) candidates.push_back(std::filesystem::path(home) / "lsl_api/lsl_api.cfg");
  candidates.emplace_back("/etc/lsl_api/lsl_api.cfg");
  for (const auto& p : candidates) {
    std::ifstream in(p);
    if (!in) continue;
    std::stringstream s;
    s << in.rdbuf();
    Config c = parseConfig(s.str(), p.string());
    c.file = p;
    return c;
  }
  return Config{};
}

std::vector<std::string> Config::scopeAddresses() const {
  if (machineOnly()) return {};
  if (!addresses_override.empty()) return ipv4Only(addresses_override);
  std::vector<std::string> out = ipv4Only(machine_addresses);
  auto add = [&](const std::vector<std::string>& v) {
    for (const auto& a : ipv4Only(v)) out.push_back(a);
  };
  add(link_addresses);
  if (scope != "link") add(site_addresses);
  if (scope == "organization" || scope == "global") add(organization_addresses);
  if (scope == "global") add(global_addresses);
  return out;
}

std::string Config::bindAddress() const {
  if (machineOnly()) return "127.0.0.1";
  return listen_address.empty() ? "0.0.0.0" : listen_address;
}

int Config::multicastTtl() const {
  if (ttl_override >= 0) return ttl_override;
  if (scope == "machine") return 0;
  if (scope == "link") return 1;
  if (scope == "site") return 24;
  if (scope == "organization") return 32;
  return 255;
}

std::vector<std::pair<std::string, int>> Config::queryTargets() const {
  std::vector<std::pair<std::string, int>> t;
  // this machine: the multicast port and each outlet's unicast service port
  t.emplace_back("127.0.0.1", multicast_port);
  for (int p = base_port; p < base_port + port_range; ++p) t.emplace_back("127.0.0.1", p);
  for (const auto& a : scopeAddresses()) t.emplace_back(a, multicast_port);
  for (const auto& peer : known_peers)
    for (int p = base_port; p < base_port + port_range; ++p) t.emplace_back(peer, p);
  return t;
}

}  // namespace sabci::lsl
