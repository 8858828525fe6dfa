// lsl_api.cfg: refused with file:line: key, or accepted with values in range.
#include <string>

#include "fuzz_target.hpp"
#include "sabci/common/load_error.hpp"
#include "sabci/lsl/config.hpp"

SABCI_FUZZ_TARGET(lsl_config) {
  using namespace sabci::lsl;
  try {
    const Config c = parseConfig(std::string(sabci::fuzz::text(data, size)));
    if (c.base_port < 1 || c.port_range < 1 || static_cast<long long>(c.base_port) + c.port_range > 65536)
      __builtin_trap();
    (void)c.queryTargets();
  } catch (const sabci::LoadError&) {
  }
  return 0;
}
