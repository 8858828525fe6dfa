#pragma once
// Training (paper section 3.3, Table III): load recorded training runs, see the r² maps of the
// three condition pairs (channels x 1-70 Hz, BCI2000's offline analysis), click cells to choose
// features (each a 4 Hz band around the cell) or auto-select the top ones, train the paper's
// pairwise classifiers (or another pipeline, or the best of all) with cross-validation (accuracy,
// confusion matrix and the paper's per-run training accuracy shown), save the model for the
// sessions, or load one to inspect it. All computing is core's: training is the same job as
// `sabci-cli train` (study::Training), the console's current job while it runs (its Stop aborts).
#include <QWidget>
#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "sabci/decode/classifier.hpp"
#include "sabci/decode/r2_map.hpp"
#include "sabci/study/job.hpp"
#include "sabci/study/training.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace sabci::ui {

class R2Heatmap : public QWidget {
  Q_OBJECT
 public:
  explicit R2Heatmap(QWidget* parent = nullptr);
  void setMap(const decode::R2Map& m, const QString& title);
  void setFeatures(const std::vector<decode::Feature>& f) {
    features_ = f;
    update();
  }
  const std::vector<decode::Feature>& features() const { return features_; }
  // Toggles the feature centred on (channel, frequency index), as a click does.
  void toggle(std::size_t channel, std::size_t freq_index);
  QRect cellRect(std::size_t channel, std::size_t freq_index) const;
  const decode::R2Map& map() const { return map_; }

 signals:
  void featuresChanged();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;

 private:
  QRectF plot() const;
  decode::R2Map map_;
  QString title_;
  std::vector<decode::Feature> features_;
};

class TrainingView : public QWidget {
  Q_OBJECT
 public:
  explicit TrainingView(QWidget* parent = nullptr);
  ~TrainingView() override;
  void setInputs(const QStringList& inputs);
  QStringList inputs() const;
  void load();  // in the background; loaded() when done
  void autoSelect();
  void train();  // in the background; trained() when done (false: failed or stopped)
  void setJobSlot(std::shared_ptr<study::JobSlot> jobs) { jobs_ = std::move(jobs); }
  // The candidates Train fits for the choice (pipeline()), as study::trainingCandidates gives them.
  std::vector<study::TrainingCandidate> candidates() const;
  // The provenance of the model trained (what `sabci-cli train` writes).
  nlohmann::json provenance() const;
  // What Train fits: "paper" (the clicked features, or the top 4 of each fold), "paper-table3"
  // (the paper's Table III procedure), any other pipeline, or "best" (every pipeline; the one with
  // the best CV accuracy is kept, as the paper kept the best classifier of the last session).
  void setPipeline(const QString& choice);
  QString pipeline() const;
  QString trainedPipeline() const { return trained_pipeline_; }
  // The artefact gate (decode/artefact_gate.hpp; on by default, as sabci-cli train): EEG channels
  // only, the EOG regression, the potato's rejected trials left out. Changing it reloads.
  void setArtefactGate(bool on);
  bool artefactGate() const;
  // Session-to-session transfer (off by default, as sabci-cli train): each input is a session,
  // re-centred by its own reference; the model re-centres each new session's stream.
  void setTransfer(bool on);
  bool transfer() const;
  bool saveModel(const QString& file);
  bool loadModel(const QString& file);
  R2Heatmap* heatmap(int pair) const { return maps_[static_cast<std::size_t>(pair)]; }
  std::optional<decode::CvResult> cv() const { return cv_; }
  const std::optional<nlohmann::json>& model() const { return model_; }
  QString status() const;
  QString shownStatus() const;  // the status line as the experimenter reads it (a refusal's reason too)
  QString confusionCell(int row, int col) const;

 signals:
  void loaded(bool ok);
  void trained(bool ok);
  void modelSaved(const QString& file);  // to use it in the next runs

 private:
  void showMaps();
  void showCv();
  static QString runsText(const std::vector<decode::RunAccuracy>& runs);
  void setBusy(bool b, const QString& what);
  QLineEdit* inputs_;
  QPushButton *load_, *auto_, *train_, *save_, *open_;
  QComboBox* pipeline_;
  QCheckBox* gate_;
  // transfer (decode/recentre.hpp; sabci-cli train --transfer): each input a session, re-centred
  QCheckBox* transfer_;
  QString gate_html_;  // what the gate did in the last training
  QString trained_pipeline_, candidates_html_, runs_html_;
  QProgressBar* progress_;
  QLabel *status_, *cv_label_;
  QTableWidget* confusion_;
  std::array<R2Heatmap*, 3> maps_{};
  std::shared_ptr<decode::LoadedEpochs> epochs_;
  std::vector<std::pair<int, int>> pairs_;  // class indices of the three maps
  std::optional<decode::CvResult> cv_;
  std::optional<nlohmann::json> model_;
  std::vector<std::string> classes_;
  std::thread worker_;
  std::atomic<bool> busy_{false};
  std::shared_ptr<study::JobSlot> jobs_ = std::make_shared<study::JobSlot>();
  std::shared_ptr<study::Training> job_;  // while training
};

}  // namespace sabci::ui
