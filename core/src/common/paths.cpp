#include "sabci/common/paths.hpp"

#include <unistd.h>

#include <cstdlib>
#include <system_error>

namespace sabci::paths {
namespace fs = std::filesystem;
namespace {

bool looksLikeDataDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p / "resources", ec) && fs::is_directory(p / "protocols", ec);
}

fs::path executableDir() { return executable().parent_path(); }

fs::path findDataDir() {
  if (const char* env = std::getenv("SABCI_DATA_DIR"); env && *env && looksLikeDataDir(env)) return env;
  const fs::path exe = executableDir();
  if (!exe.empty()) {
    const fs::path installed = exe.parent_path() / SABCI_INSTALL_DATADIR;
    if (looksLikeDataDir(installed)) return fs::weakly_canonical(installed);
  }
  return SABCI_SOURCE_DIR;
}

}  // namespace

fs::path executable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = '\0';
  return fs::path(buf);
}

fs::path dataDir() {
  static const fs::path dir = findDataDir();
  return dir;
}
fs::path resourcesDir() { return dataDir() / "resources"; }
fs::path protocolsDir() { return dataDir() / "protocols"; }
fs::path defaultRig() { return resourcesDir() / "rigs" / "sim.yaml"; }

fs::path resolve(const std::string& path, const fs::path& base) {
  std::error_code ec;
  const fs::path p(path);
  if (p.is_absolute() || fs::exists(p, ec)) return p;
  if (!base.empty() && fs::exists(base / p, ec)) return base / p;
  if (fs::exists(resourcesDir() / p, ec)) return resourcesDir() / p;
  return p;
}

std::string version() { return SABCI_VERSION; }

}  // namespace sabci::paths
