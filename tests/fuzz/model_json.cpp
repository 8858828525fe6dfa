// A model file, parsed and then run: the decoder it describes is fed samples and decides.
#include <nlohmann/json.hpp>
#include <vector>

#include "fuzz_target.hpp"
#include "sabci/decode/online_decoder.hpp"

SABCI_FUZZ_TARGET(model_json) {
  const auto m = nlohmann::json::parse(data, data + size, nullptr, false);
  if (m.is_discarded()) return 0;
  static const std::vector<std::string> channels = {"FC3", "FCz", "FC4", "C3", "C1", "Cz", "C2", "C4", "CP3", "CPz", "CP4"};
  auto d = sabci::decode::OnlineDecoder::fromModel(m, channels, 250, 50);
  if (!d) return 0;
  std::vector<float> x(channels.size() * 50);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>((i * 7919) % 101) - 50.0f;
  d->beginEpoch(10, 300);
  for (int k = 0; k < 8; ++k) d->process(x.data(), 50);
  if (d->decisionReady()) (void)d->takeDecision();
  return 0;
}
