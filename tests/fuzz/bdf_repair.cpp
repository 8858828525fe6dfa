// What recover reads: a BDF/EDF left by a writer that died, or any file named like one.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_target.hpp"
#include "sabci/session/bdf_writer.hpp"

SABCI_FUZZ_TARGET(bdf_repair) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("sabci_fuzz_repair_" + std::to_string(::getpid()) + ".bdf");
  if (std::FILE* f = std::fopen(file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  auto r = sabci::session::repairBdf(file);
  if (r && (r->records < 0 || r->bytes_cut < 0)) __builtin_trap();
  std::filesystem::remove(file);
  return 0;
}
