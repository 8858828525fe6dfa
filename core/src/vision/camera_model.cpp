#include "sabci/vision/camera_model.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

#include <cmath>
#include <numbers>

#include "sabci/common/load_error.hpp"

namespace sabci::vision {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& w) const {
  const Eigen::Vector3d c = R * w + t;
  if (c.z() <= 1e-9) return std::nullopt;
  const double x = c.x() / c.z(), y = c.y() / c.z();
  const auto& in = intrinsics;
  const double r2 = x * x + y * y;
  const double radial = 1 + in.k1 * r2 + in.k2 * r2 * r2 + in.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * in.p1 * x * y + in.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + in.p1 * (r2 + 2 * y * y) + 2 * in.p2 * x * y;
  return Eigen::Vector2d(in.fx * xd + in.cx, in.fy * yd + in.cy);
}

Eigen::Vector2d CameraModel::undistortNormalised(const Eigen::Vector2d& px) const {
  const auto& in = intrinsics;
  const double xd = (px.x() - in.cx) / in.fx, yd = (px.y() - in.cy) / in.fy;
  double x = xd, y = yd;
  for (int i = 0; i < 8; ++i) {  // fixed-point inversion, as cv::undistortPoints
    const double r2 = x * x + y * y;
    const double radial = 1 + in.k1 * r2 + in.k2 * r2 * r2 + in.k3 * r2 * r2 * r2;
    const double dx = 2 * in.p1 * x * y + in.p2 * (r2 + 2 * x * x);
    const double dy = in.p1 * (r2 + 2 * y * y) + 2 * in.p2 * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {x, y};
}

Eigen::Vector3d CameraModel::rayDirection(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d n = undistortNormalised(px);
  return (R.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
}

CameraModel CameraModel::lookAt(const Intrinsics& in, const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
                                const Eigen::Vector3d& up_hint, double roll_deg) {
  // Camera axes: z forward (to the target), x right, y down in the image.
  const Eigen::Vector3d z = (target - centre).normalized();
  Eigen::Vector3d x = z.cross(up_hint);
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitX());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rows;
  rows.row(0) = x.transpose();
  rows.row(1) = y.transpose();
  rows.row(2) = z.transpose();
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  CameraModel m;
  m.intrinsics = in;
  m.R = roll * rows;
  m.t = -m.R * centre;
  return m;
}

CameraModel CameraModel::orbit(const Intrinsics& in, double tilt, double azimuth, double distance, double roll) {
  const Eigen::Vector3d target(200, 200, 0);
  // azimuth 0: the camera on the far side (v < 200 - ...), looking towards the robot (+v)
  const Eigen::Vector3d dir(std::sin(tilt * kDeg) * std::sin(azimuth * kDeg), -std::sin(tilt * kDeg) * std::cos(azimuth * kDeg),
                            std::cos(tilt * kDeg));
  const Eigen::Vector3d centre = target + distance * dir;
  // image up: away from the robot (towards -v) when looking straight down
  const Eigen::Vector3d up_hint = tilt < 1e-6 ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0, -1);
  return lookAt(in, centre, target, up_hint, roll);
}

std::optional<CameraModel> CameraModel::preset(const std::string& name) {
  const Intrinsics in;
  if (name == "overhead") return orbit(in, 0, 0, 720);
  if (name == "paper") return orbit(in, 30, 0, 760);
  if (name == "tilt45") return orbit(in, 45, 20, 820);
  if (name == "side") return orbit(in, 40, 90, 800);
  return std::nullopt;
}

Intrinsics loadCalibration(const std::filesystem::path& file) {
  cv::FileStorage fs;
  try {
    if (!fs.open(file.string(), cv::FileStorage::READ)) throw LoadError(file.string(), 0, "", "cannot open the calibration file");
  } catch (const cv::Exception& e) {
    throw LoadError(file.string(), 0, "", std::string("not an OpenCV calibration file: ") + e.what());
  }
  cv::Mat k, d;
  fs["camera_matrix"] >> k;
  fs["distortion_coefficients"] >> d;
  if (k.rows != 3 || k.cols != 3) throw LoadError(file.string(), 0, "camera_matrix", "expected a 3x3 matrix");
  Intrinsics in;
  k.convertTo(k, CV_64F);
  in.fx = k.at<double>(0, 0);
  in.fy = k.at<double>(1, 1);
  in.cx = k.at<double>(0, 2);
  in.cy = k.at<double>(1, 2);
  in.k1 = in.k2 = in.p1 = in.p2 = in.k3 = 0;
  if (!d.empty()) {
    d.convertTo(d, CV_64F);
    const double* v = d.ptr<double>();
    const int n = static_cast<int>(d.total());
    if (n > 0) in.k1 = v[0];
    if (n > 1) in.k2 = v[1];
    if (n > 2) in.p1 = v[2];
    if (n > 3) in.p2 = v[3];
    if (n > 4) in.k3 = v[4];
  }
  if (!fs["image_width"].empty()) in.width = static_cast<int>(fs["image_width"]);
  if (!fs["image_height"].empty()) in.height = static_cast<int>(fs["image_height"]);
  if (!(in.fx > 0 && in.fy > 0)) throw LoadError(file.string(), 0, "camera_matrix", "focal lengths must be positive");
  return in;
}

}  // namespace sabci::vision
