// A model file, parsed and then run: the decoder it describes is fed samples and decides, and
// the model written back is read again (an artefact gate's EOG channels are in the stream).
#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <vector>

#include "fuzz_target.hpp"
#include "sabci/decode/online_decoder.hpp"

SABCI_FUZZ_TARGET(model_json) {
  const auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  auto m = sabci::decode::modelFromJson(j);
  if (!m) return 0;
  if (!sabci::decode::modelFromJson(sabci::decode::modelJson(*m))) std::abort();  // what we write, we read
  auto chans = m->layout.channels;  // and the EOG channels an artefact gate's regression reads
  if (m->layout.gate.eog) chans.insert(chans.end(), m->layout.gate.eog->eog.begin(), m->layout.gate.eog->eog.end());
  auto d = sabci::decode::OnlineDecoder::fromModel(*m, chans, m->layout.fs);
  if (!d) return 0;
  std::vector<float> x(chans.size() * 50);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>((i * 7919) % 101) - 50.0f;
  const auto cue = static_cast<std::int64_t>(std::max(0.0, (m->layout.margin_s - m->layout.window_start_s) * m->layout.fs));
  // a bounded amount of work: at most 20000 samples
  for (int k = 0; k < 400 && !d->decisionReady(); ++k) {
    if (d->samplesSeen() == cue - cue % 50) d->beginEpoch(cue, cue + 1);
    d->process(x.data(), 50);
  }
  if (d->decisionReady()) (void)d->takeDecision();
  return 0;
}
