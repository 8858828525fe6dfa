#pragma once
// The camera port: OpenCvCamera (a V4L2 device, a video file, an image, or a folder of images)
// and SimulatedCamera (the table scene rendered from the simulated world), chosen in the rig.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/vision/scene_renderer.hpp"

namespace cv {
class VideoCapture;
}

namespace sabci::vision {

struct Frame {
  cv::Mat bgr;
  std::int64_t index = 0;
  double time_s = 0;  // when it was grabbed, on the caller's clock if given
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual Result<Frame> grab() = 0;
  virtual std::string describe() const = 0;
  virtual double fps() const = 0;
};

class OpenCvCamera final : public Camera {
 public:
  // "0" or "/dev/video0" (V4L2), a video file, an image file, or a folder of images.
  static Result<std::unique_ptr<OpenCvCamera>> open(const std::string& spec, int width = 640, int height = 480,
                                                    double fps = 30.0);
  ~OpenCvCamera() override;
  Result<Frame> grab() override;
  std::string describe() const override { return spec_; }
  double fps() const override { return fps_; }

 private:
  OpenCvCamera() = default;
  std::string spec_;
  double fps_ = 30;
  std::unique_ptr<cv::VideoCapture> capture_;
  std::vector<std::filesystem::path> images_;  // image or folder mode, cycled
  std::int64_t index_ = 0;
};

// The simulated camera: renders what the simulated world says is on the table.
class SimulatedCamera final : public Camera {
 public:
  SimulatedCamera(CameraModel model, std::function<TableItems()> world, Photometry photometry = {});
  Result<Frame> grab() override;
  std::string describe() const override { return "simulated camera"; }
  double fps() const override { return 30.0; }
  const CameraModel& model() const { return model_; }
  // The room's light as a fraction of the rig's (rehearsing a lamp that goes out: 0.05 hides the
  // markers). Thread-safe: takes effect at the next frame.
  void setRoomLight(double fraction) { room_light_.store(fraction); }

 private:
  std::atomic<double> room_light_{1.0};
  CameraModel model_;
  std::function<TableItems()> world_;
  Photometry photometry_;
  std::vector<Eigen::Vector3d> rays_;  // of every subpixel, computed at the first frame
  std::int64_t index_ = 0;
};

}  // namespace sabci::vision
