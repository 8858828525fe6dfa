#pragma once
// The paper's table (section 2.3): a 400 x 400 mm square with four 30 x 30 mm colour markers
// at its corners, a blue disk (radius 13 mm, 6 mm high) and red and green target stickers
// (radius 42 mm). Table frame: u, v in mm, origin at the cyan marker's outer corner, z up.
// Robot frame (CLI.md): x = u - 200, y = 400 - v (the robot's base is at the middle of the
// v = 400 edge).
#include <Eigen/Core>
#include <array>
#include <string>

namespace sabci::vision {

enum class Colour { kCyan, kOrange, kMagenta, kYellow, kBlue, kRed, kGreen };
constexpr std::array<Colour, 4> kMarkers{Colour::kCyan, Colour::kOrange, Colour::kMagenta, Colour::kYellow};
const char* colourName(Colour c);
// Canonical print colours (sRGB, issue 5): cyan 0,174,239; orange 255,127,0; magenta 236,0,140;
// yellow 255,221,0; disk blue 0,70,200; red 220,30,40; green 0,160,70.
std::array<int, 3> canonicalRgb(Colour c);

constexpr double kSquareMm = 400.0;
constexpr double kMarkerMm = 30.0;
constexpr double kDiskRadiusMm = 13.0;
constexpr double kDiskHeightMm = 6.0;
constexpr double kTargetRadiusMm = 42.0;

// Centroid of a marker in the table frame: cyan [15,15], orange [385,15], magenta [15,385], yellow [385,385].
Eigen::Vector2d markerCentre(Colour marker);
// Its corners, in the order (-,-), (+,-), (+,+), (-,+) of (u, v) around the centre.
std::array<Eigen::Vector2d, 4> markerCorners(Colour marker);

inline Eigen::Vector2d tableToRobot(const Eigen::Vector2d& uv) { return {uv.x() - 200.0, 400.0 - uv.y()}; }
inline Eigen::Vector2d robotToTable(const Eigen::Vector2d& xy) { return {xy.x() + 200.0, 400.0 - xy.y()}; }

// Where the items are (table frame, mm): what the simulated world knows and the camera sees.
struct TableItems {
  Eigen::Vector2d disk{200, 200};
  Eigen::Vector2d red{100, 120};
  Eigen::Vector2d green{300, 120};
  bool disk_present = true, red_present = true, green_present = true;
};

}  // namespace sabci::vision
