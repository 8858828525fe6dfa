#include "sabci/vision/camera.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace sabci::vision {
namespace fs = std::filesystem;

namespace {
bool isImage(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff";
}
}  // namespace

OpenCvCamera::~OpenCvCamera() = default;

Result<std::unique_ptr<OpenCvCamera>> OpenCvCamera::open(const std::string& spec, int width, int height, double fps) {
  std::unique_ptr<OpenCvCamera> c(new OpenCvCamera());
  c->spec_ = spec;
  c->fps_ = fps;
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    for (const auto& e : fs::directory_iterator(spec))
      if (isImage(e.path())) c->images_.push_back(e.path());
    std::sort(c->images_.begin(), c->images_.end());
    if (c->images_.empty()) return makeError(ErrorCode::kNotFound, spec + ": no images in the folder");
    return c;
  }
  if (fs::is_regular_file(spec, ec) && isImage(spec)) {
    c->images_.push_back(spec);
    return c;
  }
  c->capture_ = std::make_unique<cv::VideoCapture>();
  const bool is_index =
      !spec.empty() && std::all_of(spec.begin(), spec.end(), [](unsigned char ch) { return std::isdigit(ch); });
  const bool ok = is_index ? c->capture_->open(std::stoi(spec), cv::CAP_V4L2)
                           : c->capture_->open(spec, spec.rfind("/dev/", 0) == 0 ? cv::CAP_V4L2 : cv::CAP_ANY);
  if (!ok) return makeError(ErrorCode::kIo, "cannot open camera or video '" + spec + "'");
  if (is_index || spec.rfind("/dev/", 0) == 0) {
    c->capture_->set(cv::CAP_PROP_FRAME_WIDTH, width);
    c->capture_->set(cv::CAP_PROP_FRAME_HEIGHT, height);
    c->capture_->set(cv::CAP_PROP_FPS, fps);
  } else if (const double f = c->capture_->get(cv::CAP_PROP_FPS); f > 0) {
    c->fps_ = f;
  }
  return c;
}

Result<Frame> OpenCvCamera::grab() {
  Frame f;
  f.index = index_++;
  if (!images_.empty()) {
    const auto& p = images_[static_cast<std::size_t>(f.index) % images_.size()];
    f.bgr = cv::imread(p.string(), cv::IMREAD_COLOR);
    if (f.bgr.empty()) return makeError(ErrorCode::kBadInput, p.string() + ": not a readable image");
    return f;
  }
  if (!capture_->read(f.bgr) || f.bgr.empty())
    return makeError(ErrorCode::kIo, spec_ + ": no frame (end of video or camera gone)");
  return f;
}

SimulatedCamera::SimulatedCamera(CameraModel model, std::function<TableItems()> world, Photometry photometry)
    : model_(std::move(model)), world_(std::move(world)), photometry_(photometry) {}

Result<Frame> SimulatedCamera::grab() {
  Frame f;
  f.index = index_++;
  Photometry ph = photometry_;
  ph.seed = photometry_.seed + static_cast<std::uint64_t>(f.index);  // fresh sensor noise every frame
  ph.light_gain *= room_light_.load();
  if (rays_.empty()) rays_ = sceneRays(model_, ph.supersample);
  f.bgr = renderScene(model_, world_(), ph, rays_);
  return f;
}

}  // namespace sabci::vision
