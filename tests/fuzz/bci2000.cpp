// A BCI2000 .dat file: its header, then every state read from the records.
#include <string_view>

#include "fuzz_target.hpp"
#include "sabci/eeg/recording.hpp"

SABCI_FUZZ_TARGET(bci2000) {
  const std::string_view bytes = sabci::fuzz::text(data, size);
  auto h = sabci::eeg::parseBci2000Header(bytes, "fuzz.dat");
  if (!h) return 0;
  for (const auto& s : h->states) (void)sabci::eeg::bci2000State(bytes, *h, s.name);
  return 0;
}
