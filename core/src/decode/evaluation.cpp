#include "sabci/decode/evaluation.hpp"

namespace sabci::decode {

std::vector<PipelineEvaluation> evaluateWithinSession(const std::vector<EvaluationSession>& sessions,
                                                      const std::vector<std::string>& pipelines, int folds, int repeats,
                                                      std::uint64_t seed, const std::function<void(int, int)>& progress,
                                                      const PipelineOptions& options) {
  std::vector<PipelineEvaluation> out;
  const int total = static_cast<int>(pipelines.size() * sessions.size()) * folds * repeats;
  int done = 0;
  for (const auto& p : pipelines) {
    PipelineEvaluation ev;
    ev.pipeline = p;
    for (const auto& s : sessions) {
      const int before = done;
      CvResult r = crossValidate(s.epochs, p, folds, repeats, seed, options, [&](int d, int) {
        done = before + d;
        if (progress) progress(done, total);
      });
      ev.accuracy.insert(ev.accuracy.end(), r.fold_accuracy.begin(), r.fold_accuracy.end());
      ev.auc.insert(ev.auc.end(), r.fold_auc.begin(), r.fold_auc.end());
      ev.sessions.push_back(std::move(r));
    }
    std::tie(ev.mean_accuracy, ev.sd_accuracy) = meanSd(ev.accuracy);
    std::tie(ev.mean_auc, ev.sd_auc) = meanSd(ev.auc);
    out.push_back(std::move(ev));
  }
  return out;
}

}  // namespace sabci::decode
