#pragma once
// LSL network settings, read like liblsl's api_config.cpp from lsl_api.cfg ($LSLAPICFG, then
// ./lsl_api.cfg, ~/lsl_api/lsl_api.cfg, /etc/lsl_api/lsl_api.cfg), with liblsl's keys:
//   [ports]     MulticastPort (16571), BasePort (16572), PortRange (32)
//   [multicast] ResolveScope (machine | link | site | organization | global; default site),
//               ListenAddress (the IPv4 address outlets bind and join multicast groups on;
//               default: every interface, or 127.0.0.1 in machine scope),
//               MachineAddresses, LinkAddresses ({255.255.255.255, 224.0.0.183}),
//               SiteAddresses ({239.255.172.215}), OrganizationAddresses, GlobalAddresses
//               (each scope uses its own and every narrower scope's), AddressesOverride,
//               TTLOverride
//   [lab]       KnownPeers ({host, ...}), SessionID (default)
// sabci speaks IPv4 only: IPv6 entries of those sets are ignored.
// In machine scope discovery never leaves the host: every socket binds 127.0.0.1, no group is
// joined, and queries go to 127.0.0.1 on the multicast port and on every port of the range
// (where each outlet's unicast service socket is), so several outlets on one machine are found.
#include <filesystem>
#include <string>
#include <vector>

namespace sabci::lsl {

struct Config {
  static constexpr int kMaxPortRange = 1024;  // PortRange: ports tried per resolve and per peer
  int multicast_port = 16571, base_port = 16572, port_range = 32;
  std::string scope = "site";
  std::string listen_address;  // empty: every interface (machine scope: 127.0.0.1)
  std::vector<std::string> machine_addresses, link_addresses{"255.255.255.255", "224.0.0.183"},
      site_addresses{"239.255.172.215"}, organization_addresses, global_addresses, addresses_override;
  int ttl_override = -1;  // multicast TTL; -1: by scope (machine 0, link 1, site 24, organization 32, global 255)
  std::vector<std::string> known_peers;
  std::string session_id = "default";
  std::filesystem::path file;  // where it came from (empty: defaults)

  // Destinations of a shortinfo query for this scope: (address, port) pairs.
  std::vector<std::pair<std::string, int>> queryTargets() const;
  // The multicast/broadcast addresses of the scope (AddressesOverride if given), IPv4 only.
  std::vector<std::string> scopeAddresses() const;
  // The address every socket of ours binds: 127.0.0.1 in machine scope, else ListenAddress or 0.0.0.0.
  std::string bindAddress() const;
  int multicastTtl() const;
  bool machineOnly() const { return scope == "machine"; }
};

Config loadConfig();  // the search order above; throws LoadError for a bad file
// Throws LoadError ("lsl_api.cfg:LINE: section.Key: problem") for a bad value.
Config parseConfig(const std::string& ini_text, const std::string& name = "lsl_api.cfg");

// liblsl's clock (lsl_clock): the monotonic clock in seconds.
double lslClock();

}  // namespace sabci::lsl
