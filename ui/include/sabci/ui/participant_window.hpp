#pragma once
// The participant's window: its own top-level window, full screen on the screen the rig names
// when that screen exists, else a window beside the experimenter's. It turns the session's
// events into what the participant sees and hears (paper sections 3.1-3.5): black baseline,
// green cross, the beep (Qt Multimedia, resources/sounds/beep.wav), red arrows, black rest,
// "Imagine". Beside the stimulus, the panes the protocol's `participant_view` lists, as the
// paper's participants saw them: process control (Figure 10) the current axis and the robot
// moving (the live camera when the rig's camera sees the arm, else the arm drawn from the URDF
// at the angles read back); goal selection (Figure 11) the transformed camera image with the
// disk and the targets. The stimulus keeps the left half. Each cue's onset is stamped
// when its frame has been flushed to the window (after the paint and the backing store's
// flush), and reported; a frame later than one refresh period after the software onset counts
// its missed refreshes as dropped frames.
#include <QHash>
#include <QImage>
#include <QWidget>
#include <functional>
#include <vector>

#include <optional>

#include "sabci/protocol/protocol.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/protocol/session_ports.hpp"
#include "sabci/ui/stimulus_view.hpp"

class QSoundEffect;

namespace sabci::ui {

class ArmDrawing;
class CameraImage;
struct CameraSnapshot;

// The participant's axis pane (Figure 10's second window): the axis the effector moves along,
// large, white on black.
class AxisView : public QWidget {
  Q_OBJECT
 public:
  explicit AxisView(QWidget* parent = nullptr);
  void setAxis(const QString& axis);
  QString axis() const { return axis_; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QString axis_;
};

class ParticipantWindow : public QWidget {
  Q_OBJECT
 public:
  explicit ParticipantWindow(QWidget* parent = nullptr);
  StimulusView* stimulus() const { return view_; }
  // The panes beside the stimulus (protocol `participant_view`); `robot_from_camera`: the
  // robot pane shows the live camera image instead of the drawn arm.
  void setPanes(const std::vector<protocol::ParticipantPane>& panes, bool robot_from_camera);
  // Positions in mm on the robot and camera panes (protocol `participant_coordinates`; off by default).
  void setCoordinates(bool on);
  const std::vector<protocol::ParticipantPane>& panes() const { return panes_; }
  bool robotFromCamera() const { return robot_from_camera_; }
  AxisView* axisView() const { return axis_; }
  ArmDrawing* arm() const { return arm_; }            // the robot pane, drawn
  CameraImage* robotCamera() const { return robot_camera_; }  // the robot pane, live
  CameraImage* warped() const { return warped_; }     // the camera pane: the transformed image
  void showSnapshot(const CameraSnapshot& s);
  // What the participant sees, `width` pixels wide (the experimenter's thumbnail).
  QImage thumbnail(int width) const;
  // Full screen on screen `index` if there is more than one screen, else a normal window.
  void showOnScreen(int index);

  // A session event (cue changes, beeps); `rate`: session seconds per wall second (0: simulated
  // time, when nothing is timed or stamped).
  void present(const protocol::SessionEvent& e, double rate);
  // The current axis: in the axis pane when the protocol lists one, else small on the stimulus.
  void setAxis(const QString& axis);
  void reset();  // idle: black, no axis
  // The rig's photodiode patch (none: not drawn): a square in a corner of the window, black, white
  // from the frame of each stimulus onset for `frames` frames (docs/timing.md).
  void setPhotodiodePatch(const std::optional<rig::PhotodiodePatch>& patch);
  QWidget* photodiodePatch() const { return patch_; }
  bool patchLit() const { return patch_lit_; }
  // When each stamped frame was shown: `now_session_s()` gives the session clock.
  void setSessionClock(std::function<double()> now_session_s) { now_ = std::move(now_session_s); }

  int droppedFrames() const { return dropped_; }
  int framesStamped() const { return stamped_; }
  double lastLatencyMs() const { return last_latency_ms_; }
  int beeps() const { return beeps_; }
  double refreshHz() const;

 signals:
  // The frame showing event `id` is on the screen (stamp with the session clock now).
  void displayed(std::int64_t event_id, double latency_ms);
  void statsChanged();

 protected:
  bool event(QEvent* e) override;

 private:
  void showCue(StimulusView::Cue cue, std::int64_t stamp_id, double onset_s, double duration_s, double rate);
  StimulusView* view_;
  QWidget* patch_ = nullptr;
  std::optional<rig::PhotodiodePatch> patch_spec_;
  bool patch_lit_ = false;
  std::uint64_t patch_generation_ = 0;
  void placePatch();
  void lightPatch(bool on);
  void resizeEvent(QResizeEvent* e) override;
  AxisView* axis_;
  ArmDrawing* arm_;
  CameraImage *robot_camera_, *warped_;
  QWidget* side_;  // the column beside the stimulus
  std::vector<protocol::ParticipantPane> panes_{protocol::ParticipantPane::kStimulus};
  bool robot_from_camera_ = false;
  QSoundEffect* beep_;
  std::function<double()> now_;
  std::int64_t pending_id_ = 0;
  double pending_onset_s_ = 0, pending_rate_ = 1;
  std::uint64_t generation_ = 0;  // the cue shown; a timer returns to black only if still shown
  int dropped_ = 0, stamped_ = 0, beeps_ = 0;
  double last_latency_ms_ = 0;
};

}  // namespace sabci::ui
