#pragma once
// Where sabci finds its data (resources/ and protocols/), wherever it runs from:
// $SABCI_DATA_DIR, then <executable>/../share/sabci (an installed .deb), then the source tree.
#include <filesystem>
#include <string>

namespace sabci::paths {

std::filesystem::path dataDir();
std::filesystem::path resourcesDir();   // dataDir()/resources
std::filesystem::path protocolsDir();   // dataDir()/protocols
std::filesystem::path defaultRig();     // resourcesDir()/rigs/sim.yaml
// A path as given if it exists (absolute, or relative to the working directory), else
// relative to base (e.g. the rig file's folder), else relative to resourcesDir().
std::filesystem::path resolve(const std::string& path, const std::filesystem::path& base = {});
std::string version();
std::filesystem::path executable();  // the running program (/proc/self/exe)

}  // namespace sabci::paths
