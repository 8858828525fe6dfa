#include "sabci/vision/table_scene.hpp"

namespace sabci::vision {

const char* colourName(Colour c) {
  switch (c) {
    case Colour::kCyan: return "cyan";
    case Colour::kOrange: return "orange";
    case Colour::kMagenta: return "magenta";
    case Colour::kYellow: return "yellow";
    case Colour::kBlue: return "disk";
    case Colour::kRed: return "red";
    case Colour::kGreen: return "green";
  }
  return "?";
}

std::array<int, 3> canonicalRgb(Colour c) {
  switch (c) {
    case Colour::kCyan: return {0, 174, 239};
    case Colour::kOrange: return {255, 127, 0};
    case Colour::kMagenta: return {236, 0, 140};
    case Colour::kYellow: return {255, 221, 0};
    case Colour::kBlue: return {0, 70, 200};
    case Colour::kRed: return {220, 30, 40};
    case Colour::kGreen: return {0, 160, 70};
  }
  return {0, 0, 0};
}

Eigen::Vector2d markerCentre(Colour m) {
  const double lo = kMarkerMm / 2, hi = kSquareMm - kMarkerMm / 2;
  switch (m) {
    case Colour::kCyan: return {lo, lo};
    case Colour::kOrange: return {hi, lo};
    case Colour::kMagenta: return {lo, hi};
    case Colour::kYellow: return {hi, hi};
    default: return {NAN, NAN};
  }
}

std::array<Eigen::Vector2d, 4> markerCorners(Colour m) {
  const Eigen::Vector2d c = markerCentre(m);
  const double h = kMarkerMm / 2;
  return {Eigen::Vector2d(c.x() - h, c.y() - h), Eigen::Vector2d(c.x() + h, c.y() - h),
          Eigen::Vector2d(c.x() + h, c.y() + h), Eigen::Vector2d(c.x() - h, c.y() + h)};
}

}  // namespace sabci::vision
