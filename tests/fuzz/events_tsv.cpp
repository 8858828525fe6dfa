// A BIDS _events.tsv (a recording without events of its own takes them from it): refused with
// file:line: field, or every event accepted has a finite onset >= 0 within the format's bound, a
// non-negative duration, a label, and the sample its onset falls on.
#include <cmath>
#include <string>

#include "fuzz_target.hpp"
#include "sabci/eeg/recording.hpp"

SABCI_FUZZ_TARGET(events_tsv) {
  const double fs = 256;
  const auto events = sabci::eeg::parseBidsEvents(sabci::fuzz::text(data, size), "fuzz_events.tsv", fs);
  if (!events) {
    if (events.error().message.rfind("fuzz_events.tsv:", 0) != 0) __builtin_trap();  // names the file
    return 0;
  }
  if (events->size() > 1'000'000) __builtin_trap();
  for (const auto& e : *events) {
    if (!std::isfinite(e.onset_s) || e.onset_s < 0 || e.onset_s > 1e7) __builtin_trap();
    if (!std::isfinite(e.duration_s) || e.duration_s < 0) __builtin_trap();
    if (e.label.empty() || e.label == "n/a") __builtin_trap();
    if (e.sample != std::llround(e.onset_s * fs)) __builtin_trap();
  }
  return 0;
}
