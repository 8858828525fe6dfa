#pragma once
// Session-to-session transfer by Riemannian re-centering (Zanini, Congedo, Jutten, Said and
// Berthoumieu 2018, "Transfer learning: a Riemannian geometry framework with applications to
// brain-computer interfaces", IEEE TBME 65:1107-1116): each session's signal is spatially whitened
// by its own reference, x' = M^-½ x, so that its covariances C' = M^-½ C M^-½ (eq. 11 there) are
// centred at the identity whatever cap placement, gains and background the day had. A classifier
// trained on re-centred sessions then meets a new session re-centred the same way.
//
// The reference M of a session is the Riemannian mean of what the session records that does not
// say which class is imagined (docs/decoding.md, "Fewer training runs"):
//  - the inter-stimulus rest before every cue (`rest_s`, default 1.5 s ending at the cue: the
//    participant is between stimuli; the last `rest_windows` of them), band-passed (`band_hz`,
//    8-30 Hz, where the pipelines read; zero phase over that window alone) and
//  - the decided trials' windows in a class-balanced buffer: the trials of a cued run once decided,
//    the same number of each class (the most recent m of each, m the fewest any class has, at most
//    `per_class`), so an unbalanced stretch of cues does not pull the reference towards one class
//    (pyRiemann issue 490: re-centering on a class-imbalanced buffer lowers accuracy). Uncued trials
//    and trials the artefact gate rejected never enter it.
// Online (OnlineDecoder) the reference of trial i is what the run's stream held at its cue: its
// lead-in (kLeadIn_s), rest windows up to i's, decided trials before i; each run starts anew (a run is a few minutes, and
// its first cue has its 1.5 s of rest before it). Offline, recentreCausally() computes exactly the
// same over a session's trials in order, run by run; a training session is re-centred as a whole
// (recentreSession: its rest windows and its balanced trials, all of them). From the first trial
// of a new session the model decides; the reference sharpens as the run goes on.
//
// What transfers: the covariance pipelines (csp, fbcsp, riemann, ts-lr, ts-en, acm, mdm) read
// spatial covariances, which the whitening re-centres (for fbcsp and acm approximately: the
// reference is of 8-30 Hz and of the unaugmented signal). `paper` does not: its features are the
// band powers of named electrodes after a Laplacian, which a whitening mixes into other
// channels; a paper model refuses --transfer (sabci-cli train) and is retrained each session, as
// the paper does.
#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <nlohmann/json.hpp>
#include <vector>

namespace sabci::decode {

struct EpochSet;
struct ArtefactGate;

// The rest a run's reference starts from, besides the rest before its first cue: up to 10 s of
// the stream before the first epoch (a run's lead-in before its first stimulus; 17 s in sabci's
// protocols), cut into rest_s windows. Without it a run's first trial would be whitened by one
// 1.5 s window, too noisy a covariance for 19 or more channels (the gate's potato rejected the
// first two trials of nearly every run of the transfer study).
inline constexpr double kLeadIn_s = 10.0;

struct Recentring {
  bool on = false;
  double lo_hz = 8, hi_hz = 30;
  double rest_s = 1.5;
  int rest_windows = 20, per_class = 10;
};

// The reference being estimated in a session (online and offline alike).
class SessionReference {
 public:
  explicit SessionReference(const Recentring& r) : r_(r) {}
  void addRest(const Eigen::MatrixXd& cov);
  void addTrial(const Eigen::MatrixXd& cov, int cls);  // a decided cued trial of class index cls
  // The lead-in (channels x samples before a run's first epoch) as rest windows of rest_s, the
  // latest ending at its end, oldest first.
  void addLeadIn(const Eigen::MatrixXd& lead, double fs);
  // The Riemannian mean of the rest windows and the balanced trials: the first to convergence, then
  // each update at most two fixed-point steps from the last mean (one or two matrices changed:
  // the mean moves little), and its M^-½ kept for whitener(). The same steps offline and online.
  void update();
  // M^-½ of the last update() (the identity before any, or with nothing to average).
  Eigen::MatrixXd whitener(Eigen::Index channels) const;
  std::size_t restWindows() const { return rest_.size(); }
  std::size_t balancedTrials() const;  // how many trials the mean reads now

 private:
  std::vector<Eigen::MatrixXd> members() const;
  std::size_t perClass() const;  // trials taken of each class: the fewest any has, 0 below two classes
  Recentring r_;
  std::deque<Eigen::MatrixXd> rest_;
  std::vector<std::deque<Eigen::MatrixXd>> trials_;  // per class, oldest first
  Eigen::MatrixXd mean_, whiten_;                      // of the last update()
};

// The covariances a reference reads from trial t of e (its own channels, samples as they are):
// the rest before the cue, and the window.
Eigen::MatrixXd restCovariance(const Recentring& r, const EpochSet& e, std::size_t t);
Eigen::MatrixXd windowCovariance(const Recentring& r, const EpochSet& e, std::size_t t);
// The rest before the cue from a trial's samples (channels x samples; the cue at column `cue`).
Eigen::MatrixXd restCovariance(const Recentring& r, const Eigen::MatrixXd& x, std::size_t cue, double fs);

// A training session re-centred as a whole: one reference from all its rest windows and its
// class-balanced trials, each of its trials whitened by it; `trials`: the session's trials among
// e's (empty: all of e). e.recentre = r.
void recentreSession(EpochSet& e, const Recentring& r, const std::vector<std::size_t>& trials = {});
// A new session re-centred trial by trial in order, as the online decoder does: trial t by the
// reference of the rest windows up to t and the cued trials before t (cued[t]; empty: all cued)
// the gate did not reject (`gate`'s potato, judged on the re-centred epoch; none: no gate).
void recentreCausally(EpochSet& e, const Recentring& r, const std::vector<bool>& cued = {},
                      const ArtefactGate* gate = nullptr);

// Riemannian Procrustes analysis (Rodrigues, Jutten and Congedo 2019, "Riemannian Procrustes
// analysis: transfer learning for brain-computer interfaces", IEEE TBME 66:2390-2401), offline with
// labels, after both sides are re-centred (their step 1, here recentreSession/recentreCausally):
//  - stretch (their step 2): the target's dispersion about the identity, d = mean ||log C_i||_F²
//    (= δ_R(C_i, I)², their eq. 8), matched to the source's by C -> C^p, p = sqrt(d_src / d_tgt)
//    (||log C^p||² = p² ||log C||²). sabci's pipelines read samples, so each target trial's samples
//    are transformed by its own C_t^((p-1)/2): their sample covariance in the reference band and
//    window is then C_t^p (trial-wise, as the paper's stretch is; OAS's shrinkage, estimated again
//    on the new samples, makes that approximate);
//  - rotate (step 3): the orthogonal U that brings the target's class means onto the source's,
//    min_U Σ_c ||A_c - U B_c Uᵀ||_F² (sabci: the Frobenius distance where Rodrigues minimise the
//    Riemannian one; near the identity, where re-centred means lie, the two agree to second
//    order), by gradient descent on O(n) with Cayley steps from U = I; samples x' = U x.
Eigen::MatrixXd procrustesRotation(const std::vector<Eigen::MatrixXd>& source_means,
                                   const std::vector<Eigen::MatrixXd>& target_means, int iterations = 200);
struct ProcrustesFit {
  double stretch = 1.0;      // p
  Eigen::MatrixXd rotation;  // U
  int classes = 0;           // class means the rotation matched (a class absent on either side is skipped)
};
// Fits p and U on `source` (all its trials) and the target's labelled trials `calibration`, and
// applies both to every trial of `target` (calibration and the rest). No calibration trial: nothing
// changes (p = 1, U = I).
ProcrustesFit procrustesAlign(const EpochSet& source, EpochSet& target, const std::vector<std::size_t>& calibration,
                              const Recentring& r);

// The model file's "transfer": {"recentre": true, "band_hz", "rest_s", "rest_windows",
// "per_class"}, or {"recentre": false}.
nlohmann::json recentringJson(const Recentring& r);

}  // namespace sabci::decode
