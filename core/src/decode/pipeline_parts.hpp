#pragma once
// What the pipelines (pipelines.cpp, riemann_pipelines.cpp) share: epochs band-passed from the
// margin's start, covariances, the Riemannian geometry of SPD matrices, model-file fields, and
// the pipelines' factories.
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sabci/decode/lda.hpp"
#include "sabci/decode/pipeline.hpp"
#include "sabci/dsp/iir.hpp"

namespace sabci::decode::parts {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<int> pairLabels(const EpochSet& e, const std::vector<std::size_t>& t, int b);
// The trials of `train` whose class is a or b.
std::vector<std::size_t> pairTrials(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b);
// How a pipeline band-passes an epoch. kCausal: forward from the epoch's first sample (the
// margin before the window lets the filter settle). kZeroPhase: forward and backward over the
// whole epoch, margins before and after the window included, with odd padding at both ends
// (scipy.signal.sosfiltfilt; what MNE's IIR filter does to a whole recording): no phase shift,
// and the window's end sees the signal after it. Both run online, on the epoch the decoder cuts.
enum class Phase { kCausal, kZeroPhase };
// The band-pass of a whole trial (margins included), then the window only.
MatrixXd bandWindow(const EpochSet& e, std::size_t trial, const dsp::Sos& sos, Phase phase);
// The same for any signals (rows) of a trial's samples: samples [off, off + len) after filtering.
MatrixXd bandWindow(const MatrixXd& x, std::size_t off, std::size_t len, const dsp::Sos& sos, Phase phase);
// Each row through its own band-pass (a filter bank: per_row[r] for row r), in one pass.
MatrixXd bandWindow(const MatrixXd& x, std::size_t off, std::size_t len, const std::vector<dsp::Sos>& per_row, Phase phase);
// The model file's "filter" of a pair ("causal" | "zero-phase"; absent: causal, as models before
// issue 18 were), checked against the layout: a zero-phase epoch must be longer than the padding.
nlohmann::json phaseJson(Phase p);
Phase phaseFromJson(const nlohmann::json& pair, const std::string& field, const EpochSet& layout, const dsp::Sos& sos);
MatrixXd covariance(const MatrixXd& x);  // sample covariance of channels x samples, 1/n
// Oracle approximating shrinkage (Chen et al. 2010) as scikit-learn's oas(): the sample
// covariance shrunk towards mu I by min(1, (alpha + mu²) / ((n + 1)(alpha - mu²/p))), alpha the
// mean squared entry, mu = trace/p.
MatrixXd oasCovariance(const MatrixXd& x);
// f applied to the eigenvalues of an SPD matrix (floored at 1e-12: for log, sqrt, 1/sqrt).
MatrixXd spdFunction(const MatrixXd& m, double (*f)(double));
// The exponential of a symmetric matrix (any eigenvalues: a tangent vector's).
MatrixXd symmetricExp(const MatrixXd& m);
// The affine-invariant (Riemannian) mean of SPD matrices, as pyriemann's mean_riemann: from the
// arithmetic mean, M <- M^½ exp(mean log(M^-½ C M^-½)) M^½ until the mean log's norm < 1e-9.
MatrixXd riemannianMean(const std::vector<MatrixXd>& c, int max_iterations = 50);
// The same from `start` (a warm start: the mean before a few matrices changed), until the mean
// log's norm is below `tolerance`.
MatrixXd riemannianMean(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance, int max_iterations = 50);
// The same mean and each C's log map at it, in one pass: from `start` (the log-Euclidean mean is a
// close one), the logs log(M^-½ C M^-½) of the iteration whose mean log J has ‖J‖ < tolerance are
// the tangent vectors at that M, which is returned (one update before riemannianMean's, by less
// than the tolerance): the training trials' tangent vectors cost no decomposition of their own.
// Rounds near the last that decomposed every C linearise the logs from it (error below a tenth of
// the tolerance; see the .cpp).
struct MeanAndLogs {
  MatrixXd mean, whiten;  // M, M^-½
  std::vector<MatrixXd> logs;
  int iterations = 0;  // its rounds
  int decomposed = 0;  // the rounds that decomposed every C (the others' logs linearised, within the tolerance)
};
MeanAndLogs riemannianMeanAndLogs(const std::vector<MatrixXd>& c, const MatrixXd& start, double tolerance = 1e-9,
                                  int max_iterations = 50, const std::vector<MatrixXd>* logs_at_start = nullptr);
// exp(mean of log C) from the logs of the C (the log-Euclidean mean; Arsigny et al. 2007)
MatrixXd logEuclideanMean(const std::vector<MatrixXd>& logs);
// The log map at the reference whose M^-½ is `whiten`, as a vector: upper triangle of
// log(W C W), off-diagonal entries times √2 (pyriemann's TangentSpace).
VectorXd tangentVector(const MatrixXd& whiten, const MatrixXd& c);
// A symmetric matrix's upper triangle, off-diagonal entries times √2 (an isometry of the Frobenius norm)
VectorXd upperVector(const MatrixXd& s);
Eigen::Index tangentSize(Eigen::Index channels);
// The squared affine-invariant distance between SPD matrices whose first's M^-½ is `whiten`.
double riemannDistance2(const MatrixXd& whiten, const MatrixXd& c);

nlohmann::json matrixJson(const MatrixXd& m);
nlohmann::json ldaJson(const Lda& l);
// An "lda" entry of n weights (every field checked; fields::ModelError).
Lda ldaFromJson(const nlohmann::json& pair, const std::string& field, std::size_t n);
// A band [low, high] Hz a 4th-order Butterworth band-pass can be designed for at fs.
std::pair<double, double> bandFromJson(const nlohmann::json& j, const std::string& field, double fs);
dsp::Sos bandPass(double fs, double lo, double hi);

// A trial's matrix from `cache` when there is one (crossValidate's folds), else computed. The key
// names what it depends on besides the trial.
MatrixXd cached(const std::shared_ptr<TrialCache>& cache, const EpochSet& e, std::size_t trial, const std::string& key,
                const std::function<MatrixXd()>& compute);
std::string bandKey(const char* what, std::pair<double, double> band, Phase phase);

// The Riemannian pipelines (riemann_pipelines.cpp); `cache` as in PipelineOptions.
std::unique_ptr<PairPipeline> makeRiemannPipeline(Phase phase, std::shared_ptr<TrialCache> cache);  // log-Euclidean reference + shrinkage LDA
// ts-lr, ts-en, acm (order, lag 0: chosen by nested CV)
std::unique_ptr<PairPipeline> makeTangentSpacePipeline(Phase phase, std::shared_ptr<TrialCache> cache, bool elastic_net,
                                                       bool augmented = false, int order = 0, int lag = 0);
std::unique_ptr<PairPipeline> makeMdmPipeline(Phase phase, std::shared_ptr<TrialCache> cache);

}  // namespace sabci::decode::parts
