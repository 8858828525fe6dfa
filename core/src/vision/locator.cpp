#include "sabci/vision/locator.hpp"

#include "sabci/vision/scene_renderer.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <optional>
#include <numbers>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace sabci::vision {
namespace {

Eigen::Matrix3d toEigen(const cv::Mat& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m.at<double>(r, c);
  return e;
}
cv::Mat toCv(const Eigen::Matrix3d& e) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = e(r, c);
  return m;
}
Eigen::Vector2d apply(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return q.head<2>() / q.z();
}

struct Blob {
  std::vector<cv::Point> contour;
  double area;
  Eigen::Vector2d centroid;
};

std::vector<Blob> blobs(const cv::Mat& mask, double min_area) {
  // every outer boundary, also of islands inside another blob's hole: a marker on the table
  // inside a floor of the marker's colour is its own blob (RETR_EXTERNAL would drop it)
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<Blob> out;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;  // a hole's boundary
    auto& c = contours[i];
    const cv::Moments m = cv::moments(c);  // of the filled contour: holes (a disk on a target) do not bias it
    if (m.m00 < min_area) continue;
    out.push_back({c, m.m00, {m.m10 / m.m00, m.m01 / m.m00}});
  }
  std::sort(out.begin(), out.end(), [](const Blob& a, const Blob& b) { return a.area > b.area; });
  return out;
}

// Area and centroid of a polygon (shoelace).
std::pair<double, Eigen::Vector2d> polygonMoments(const std::vector<Eigen::Vector2d>& p) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& w = p[(i + 1) % p.size()];
    const double cross = u.x() * w.y() - w.x() * u.y();
    a += cross;
    cx += (u.x() + w.x()) * cross;
    cy += (u.y() + w.y()) * cross;
  }
  a *= 0.5;
  if (std::abs(a) < 1e-12) return {0.0, p.empty() ? Eigen::Vector2d::Zero() : p[0]};
  return {std::abs(a), Eigen::Vector2d(cx / (6 * a), cy / (6 * a))};
}

// Four sub-pixel corners of a quadrilateral blob: lines fitted to each side's contour points.
std::optional<std::array<Eigen::Vector2d, 4>> quadCorners(const std::vector<cv::Point>& contour) {
  std::vector<cv::Point> approx;
  cv::approxPolyDP(contour, approx, 0.06 * cv::arcLength(contour, true), true);
  if (approx.size() != 4 || !cv::isContourConvex(approx)) return std::nullopt;
  // Assign contour points to the side they are nearest to (ignoring points near the corners).
  std::array<std::vector<cv::Point2f>, 4> side;
  for (const cv::Point& p : contour) {
    double best = 1e18;
    int bi = -1;
    for (int s = 0; s < 4; ++s) {
      const Eigen::Vector2d a(approx[s].x, approx[s].y), b(approx[(s + 1) % 4].x, approx[(s + 1) % 4].y);
      const Eigen::Vector2d ab = b - a, ap = Eigen::Vector2d(p.x, p.y) - a;
      const double f = ap.dot(ab) / ab.squaredNorm();
      if (f < 0.15 || f > 0.85) continue;
      const double d = std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / ab.norm();
      if (d < best) best = d, bi = s;
    }
    if (bi >= 0 && best < 3.0) side[bi].emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  std::array<Eigen::Vector3d, 4> lines;  // homogeneous lines
  for (int s = 0; s < 4; ++s) {
    if (side[s].size() < 2) return std::nullopt;
    cv::Vec4f l;
    cv::fitLine(side[s], l, cv::DIST_HUBER, 0, 0.01, 0.01);
    const Eigen::Vector3d p0(l[2], l[3], 1), p1(l[2] + l[0], l[3] + l[1], 1);
    lines[s] = p0.cross(p1);
  }
  std::array<Eigen::Vector2d, 4> corners;
  for (int s = 0; s < 4; ++s) {  // corner s: between side s-1 and side s
    const Eigen::Vector3d c = lines[(s + 3) % 4].cross(lines[s]);
    if (std::abs(c.z()) < 1e-12) return std::nullopt;
    // contour pixels are pixel centres of the mask: the edge lies half a pixel further out on
    // average, which the symmetric fit of all four markers cancels.
    corners[s] = c.head<2>() / c.z();
  }
  return corners;
}


// Markers told apart by their hues relative to each other (issue 19): among the square blobs of
// saturated colour, sets of four whose hues, shifted by one common offset (a colour cast moves
// every hue alike, up to ±15 OpenCV units), each lie within 12 units of a marker's canonical hue
// (cyan 98, orange 15, magenta 162, yellow 26), in the markers' order around the table; of these
// the one spanning the largest quadrilateral (the markers are the table's corners; the disk and
// targets lie inside), unless another set spans nearly as much (ambiguous). Used when the fixed
// thresholds find at most four marker squares but not one of each colour.
struct HueQuad {
  Blob blob;
  std::array<Eigen::Vector2d, 4> corners;
  double hue;  // circular mean, OpenCV units
};
double hueDiff(double a, double b) {  // circular, in (-90, 90]
  double d = std::fmod(a - b + 270.0, 180.0) - 90.0;
  return d;
}
std::optional<std::array<HueQuad, 4>> markersByRelativeHue(const cv::Mat& bgr, double min_area) {
  cv::Mat hsv, mask;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(0, 90, 60), cv::Scalar(180, 255, 255), mask);
  std::vector<HueQuad> cand;
  for (const Blob& b : blobs(mask, min_area)) {
    const auto q = quadCorners(b.contour);
    if (!q) continue;
    cv::Mat one = cv::Mat::zeros(mask.size(), CV_8U);
    cv::drawContours(one, std::vector<std::vector<cv::Point>>{b.contour}, 0, cv::Scalar(255), cv::FILLED);
    one &= mask;
    double cs = 0, sn = 0;
    for (int y = 0; y < one.rows; ++y)
      for (int x = 0; x < one.cols; ++x)
        if (one.at<std::uint8_t>(y, x)) {
          const double a = hsv.at<cv::Vec3b>(y, x)[0] * std::numbers::pi / 90.0;
          cs += std::cos(a);
          sn += std::sin(a);
        }
    double h = std::atan2(sn, cs) * 90.0 / std::numbers::pi;
    if (h < 0) h += 180.0;
    cand.push_back({b, *q, h});
    if (cand.size() >= 10) break;  // the largest ten
  }
  if (cand.size() < 4) return std::nullopt;
  const double canon[4] = {98, 15, 162, 26};  // kMarkers order: cyan, orange, magenta, yellow
  // table corners of kMarkers in order: cyan (15, 15), orange (385, 15), magenta (15, 385), yellow (385, 385);
  // around the square: cyan -> orange -> yellow -> magenta
  auto turning = [](const std::array<Eigen::Vector2d, 4>& p) {  // signed area of cyan, orange, yellow, magenta
    const Eigen::Vector2d q[4] = {p[0], p[1], p[3], p[2]};
    double a = 0;
    for (int i = 0; i < 4; ++i) a += q[i].x() * q[(i + 1) % 4].y() - q[(i + 1) % 4].x() * q[i].y();
    return a;
  };
  std::array<Eigen::Vector2d, 4> table;
  for (int k = 0; k < 4; ++k) table[static_cast<std::size_t>(k)] = markerCentre(kMarkers[static_cast<std::size_t>(k)]);
  const double table_sense = turning(table);
  double best = 0, second = 0;  // the largest span of a fitting set, and of a set with another blob in it
  std::array<int, 4> pick{};
  const int n = static_cast<int>(cand.size());
  std::array<int, 4> idx{};
  for (idx[0] = 0; idx[0] < n; ++idx[0])
    for (idx[1] = 0; idx[1] < n; ++idx[1])
      for (idx[2] = 0; idx[2] < n; ++idx[2])
        for (idx[3] = 0; idx[3] < n; ++idx[3]) {
          if (idx[0] == idx[1] || idx[0] == idx[2] || idx[0] == idx[3] || idx[1] == idx[2] || idx[1] == idx[3] ||
              idx[2] == idx[3])
            continue;
          double off = 0;
          for (int k = 0; k < 4; ++k) off += hueDiff(cand[static_cast<std::size_t>(idx[k])].hue, canon[k]) / 4;
          if (std::abs(off) > 15) continue;
          bool hues = true;
          for (int k = 0; k < 4; ++k) hues = hues && std::abs(hueDiff(cand[static_cast<std::size_t>(idx[k])].hue - off, canon[k])) <= 12;
          if (!hues) continue;
          // similar sizes (one square each), the table's order around the square (image y runs down: the
          // opposite sense), and of the sets that fit, the outermost: the markers are the table's corners
          std::array<Eigen::Vector2d, 4> c;
          double amin = 1e18, amax = 0;
          for (int k = 0; k < 4; ++k) {
            const auto& b = cand[static_cast<std::size_t>(idx[k])].blob;
            c[static_cast<std::size_t>(k)] = b.centroid;
            amin = std::min(amin, b.area);
            amax = std::max(amax, b.area);
          }
          if (amax > 6 * amin) continue;
          const double area = turning(c);
          if (area * table_sense > 0) continue;
          const double score = std::abs(area);
          bool same_blobs = true;
          for (int k = 0; k < 4; ++k) same_blobs = same_blobs && std::find(pick.begin(), pick.end(), idx[k]) != pick.end();
          if (score > best) {
            if (!same_blobs) second = best;
            best = score;
            pick = idx;
          } else if (!same_blobs) {
            second = std::max(second, score);
          }
        }
  if (best <= 0) return std::nullopt;
  if (second >= 0.9 * best) return std::nullopt;  // another set of squares spans about as much: ambiguous
  std::array<HueQuad, 4> out;
  for (int k = 0; k < 4; ++k) out[static_cast<std::size_t>(k)] = cand[static_cast<std::size_t>(pick[static_cast<std::size_t>(k)])];
  return out;
}
// The paper's markers lie on the white table, inside the delimited square: a marker candidate
// is kept only if much (40 %) of the ring around it is table. Table pixels: bright (above 55 %
// of the picture's 90th-percentile brightness) and either nearly neutral or of the table's
// chromaticity (within 0.06 of the mean normalised r, g, b of the brightest pixels), so a colour
// cast the white balance could not remove (the white clipped) still leaves the table the table.
// A fragment of a wooden floor, a shadow or a blob cut by the image's edge is not surrounded by
// it. The table's colour is read once a frame from a sparse grid; the test runs on the rings only.
struct TableColour {
  double v_min = 0;
  std::array<double, 3> chroma{1.0 / 3, 1.0 / 3, 1.0 / 3};
  bool isTable(const cv::Vec3b& p) const {
    const double v = std::max({p[0], p[1], p[2]});
    if (v < v_min || v <= 0) return false;
    const double lo = std::min({p[0], p[1], p[2]});
    if ((v - lo) / v < 0.28) return true;  // nearly neutral: HSV saturation below 70 of 255
    const double sum = double(p[0]) + p[1] + p[2];
    double d2 = 0;
    for (int c = 0; c < 3; ++c) d2 += (p[c] / sum - chroma[static_cast<std::size_t>(c)]) * (p[c] / sum - chroma[static_cast<std::size_t>(c)]);
    return d2 < 0.06 * 0.06;
  }
};

// From every 4th pixel of every 4th row: the table is most of the picture.
TableColour tableColour(const cv::Mat& bgr) {
  std::array<std::size_t, 256> hist{};
  std::size_t total = 0;
  for (int y = 0; y < bgr.rows; y += 4) {
    const auto* p = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; x += 4, ++total) ++hist[std::max({p[x][0], p[x][1], p[x][2]})];
  }
  std::size_t below = 0;
  int bright = 255;  // the 90th percentile of the brightness: the table's white
  for (int k = 0; k < 256; ++k)
    if ((below += hist[static_cast<std::size_t>(k)]) >= 0.9 * static_cast<double>(total)) {
      bright = k;
      break;
    }
  TableColour t;
  t.v_min = 0.55 * bright;
  std::array<double, 3> chroma{0, 0, 0};
  double n = 0;
  for (int y = 0; y < bgr.rows; y += 4) {
    const auto* p = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; x += 4) {
      if (std::max({p[x][0], p[x][1], p[x][2]}) < bright) continue;
      const double sum = double(p[x][0]) + p[x][1] + p[x][2] + 1e-9;
      for (int c = 0; c < 3; ++c) chroma[static_cast<std::size_t>(c)] += p[x][c] / sum;
      ++n;
    }
  }
  if (n > 0)
    for (int c = 0; c < 3; ++c) t.chroma[static_cast<std::size_t>(c)] = chroma[static_cast<std::size_t>(c)] / n;
  return t;
}

bool surroundedByTable(const std::vector<cv::Point>& contour, const cv::Mat& bgr, const TableColour& table) {
  const cv::Rect box = cv::boundingRect(contour);
  const int pad = std::max(3, std::max(box.width, box.height) / 4);
  const cv::Rect roi = (box + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.x > box.x - pad || roi.y > box.y - pad || roi.br().x < box.br().x + pad || roi.br().y < box.br().y + pad)
    return false;  // at the image's edge: cut off, or not on the table
  cv::Mat blob = cv::Mat::zeros(roi.size(), CV_8U);
  cv::drawContours(blob, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(),
                   INT_MAX, -roi.tl());
  cv::Mat grown;
  cv::dilate(blob, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * pad + 1, 2 * pad + 1)));
  int ring = 0, on_table = 0;
  for (int y = 0; y < roi.height; ++y) {
    const auto* g = grown.ptr<std::uint8_t>(y);
    const auto* b = blob.ptr<std::uint8_t>(y);
    const auto* p = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
    for (int x = 0; x < roi.width; ++x)
      if (g[x] && !b[x]) {
        ++ring;
        on_table += table.isTable(p[x]);
      }
  }
  return ring > 0 && on_table >= 0.4 * ring;
}

constexpr double kMaxMarkerResidualPx = 6.0;

struct LabelledQuad {
  Colour label;
  Blob blob;
  std::array<Eigen::Vector2d, 4> corners;
  std::vector<Colour> also;  // labels of squares found on top of this one (a marker half orange, half yellow)
  bool is(Colour c) const { return label == c || std::find(also.begin(), also.end(), c) != also.end(); }
};

// Whether four centroids, given in kMarkers order (cyan, orange, magenta, yellow), go round the
// square as the table's markers do: cyan, orange, yellow, magenta make a convex quadrilateral.
// (Either way round: which way depends on the side the table frame is seen from, which the
// paper does not fix; two colours swapped make a bow tie.)
bool inTableOrder(const std::array<Eigen::Vector2d, 4>& by_marker) {
  constexpr std::array<std::size_t, 4> around{0, 1, 3, 2};
  auto turn = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const Eigen::Vector2d u = b - a, v = c - b;
    return u.x() * v.y() - u.y() * v.x();
  };
  int positive = 0, negative = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const double t = turn(by_marker[around[k]], by_marker[around[(k + 1) % 4]], by_marker[around[(k + 2) % 4]]);
    positive += t > 0;
    negative += t < 0;
  }
  return positive == 4 || negative == 4;
}

// Squares of two colours on the same spot are one square (its colour between two thresholds).
std::vector<LabelledQuad> mergeOverlapping(std::vector<LabelledQuad> q) {
  std::sort(q.begin(), q.end(), [](const LabelledQuad& a, const LabelledQuad& b) { return a.blob.area > b.blob.area; });
  std::vector<LabelledQuad> out;
  for (auto& sq : q) {
    bool merged = false;
    for (auto& o : out)
      if ((o.blob.centroid - sq.blob.centroid).norm() < 0.6 * std::sqrt(o.blob.area)) {
        o.also.push_back(sq.label);
        merged = true;
        break;
      }
    if (!merged) out.push_back(std::move(sq));
  }
  return out;
}


// The table homography from four markers: a first one from the centroids orders each marker's
// corners (in place); the final one uses all 16 corners (least squares), so its residual (RMS,
// px) says how well the markers agree. nullopt when they define none.
struct MarkerFit {
  Eigen::Matrix3d H;
  double residual_px = 0;
};
std::optional<MarkerFit> fitMarkers(std::map<Colour, MarkerDetection>& markers) {
  std::vector<cv::Point2f> img_c, tab_c;
  for (Colour m : kMarkers) {
    img_c.emplace_back(static_cast<float>(markers[m].centroid_px.x()), static_cast<float>(markers[m].centroid_px.y()));
    tab_c.emplace_back(static_cast<float>(markerCentre(m).x()), static_cast<float>(markerCentre(m).y()));
  }
  const Eigen::Matrix3d H0 = toEigen(cv::getPerspectiveTransform(img_c, tab_c));
  std::vector<cv::Point2d> img_pts, tab_pts;
  for (Colour m : kMarkers) {
    auto& d = markers[m];
    const auto expected = markerCorners(m);
    std::array<Eigen::Vector2d, 4> ordered;
    for (int k = 0; k < 4; ++k) {
      int best = 0;
      for (int j = 1; j < 4; ++j)
        if ((apply(H0, d.corners_px[j]) - expected[k]).norm() < (apply(H0, d.corners_px[best]) - expected[k]).norm())
          best = j;
      ordered[k] = d.corners_px[best];
      img_pts.emplace_back(ordered[k].x(), ordered[k].y());
      tab_pts.emplace_back(expected[k].x(), expected[k].y());
    }
    d.corners_px = ordered;
  }
  const cv::Mat Hcv = cv::findHomography(img_pts, tab_pts, 0);
  if (Hcv.empty()) return std::nullopt;
  MarkerFit f;
  f.H = toEigen(Hcv);
  const Eigen::Matrix3d Hinv = f.H.inverse();
  double sq = 0;
  for (std::size_t i = 0; i < img_pts.size(); ++i)
    sq += (apply(Hinv, {tab_pts[i].x, tab_pts[i].y}) - Eigen::Vector2d(img_pts[i].x, img_pts[i].y)).squaredNorm();
  f.residual_px = std::sqrt(sq / static_cast<double>(img_pts.size()));
  return f;
}

// The markers by their place in the known layout (issue 19), when the colours alone do not
// tell them (under a strong cast with the table's white clipped orange and yellow both look
// yellow; the disk may pass for cyan): of the squares seen (4 to 12, each with the colours the
// thresholds gave it), the four taken for cyan (15, 15), orange (385, 15), yellow (385, 385) and
// magenta (15, 385) that go round the square in the table's order (inTableOrder), keep at least
// three of the colours seen and fit one homography (residual at most kMaxMarkerResidualPx); the
// most colours kept, then the smallest residual. A mirrored assignment keeps at most two.
std::optional<std::pair<std::map<Colour, MarkerDetection>, MarkerFit>> placeByLayout(
    const std::vector<LabelledQuad>& q, const std::vector<MarkerDetection>& d) {
  const std::size_t n = q.size();
  if (n < 4 || n > 12 || d.size() != n) return std::nullopt;
  std::optional<std::pair<std::map<Colour, MarkerDetection>, MarkerFit>> best;
  int best_agree = 0;
  std::array<std::size_t, 4> pick{};
  for (pick[0] = 0; pick[0] < n; ++pick[0])
    for (pick[1] = 0; pick[1] < n; ++pick[1])
      for (pick[2] = 0; pick[2] < n; ++pick[2])
        for (pick[3] = 0; pick[3] < n; ++pick[3]) {
          if (pick[0] == pick[1] || pick[0] == pick[2] || pick[0] == pick[3] || pick[1] == pick[2] ||
              pick[1] == pick[3] || pick[2] == pick[3])
            continue;
          int agree = 0;
          for (std::size_t k = 0; k < 4; ++k) agree += q[pick[k]].is(kMarkers[k]);
          if (agree < 3 || agree < best_agree) continue;
          std::array<Eigen::Vector2d, 4> c;
          for (std::size_t k = 0; k < 4; ++k) c[k] = d[pick[k]].centroid_px;
          if (!inTableOrder(c)) continue;
          std::map<Colour, MarkerDetection> m;
          for (std::size_t k = 0; k < 4; ++k) m[kMarkers[k]] = d[pick[k]];
          const auto fit = fitMarkers(m);
          if (!fit || fit->residual_px > kMaxMarkerResidualPx) continue;
          if (best && agree == best_agree && fit->residual_px >= best->second.residual_px) continue;
          best_agree = agree;
          best = std::make_pair(std::move(m), *fit);
        }
  return best;
}

}  // namespace

CameraPose poseFromHomography(const Eigen::Matrix3d& H, const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d M = K.inverse() * H;
  double lambda = 2.0 / (M.col(0).norm() + M.col(1).norm());
  if ((lambda * M.col(2)).z() < 0) lambda = -lambda;  // the table is in front of the camera
  Eigen::Matrix3d R;
  R.col(0) = lambda * M.col(0);
  R.col(1) = lambda * M.col(1);
  R.col(2) = R.col(0).cross(R.col(1));
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  CameraPose pose;
  pose.R = svd.matrixU() * svd.matrixV().transpose();
  pose.t = lambda * M.col(2);
  return pose;
}

Locator::Locator(VisionSettings s) : settings_(std::move(s)) {
  if (settings_.calibration) {
    intrinsics_ = *settings_.calibration;
    dist_ = (cv::Mat_<double>(1, 5) << intrinsics_.k1, intrinsics_.k2, intrinsics_.p1, intrinsics_.p2, intrinsics_.k3);
  } else {
    intrinsics_ = Intrinsics{};  // 560 px focal length at 640 x 480: about 60° across
    intrinsics_.k1 = intrinsics_.k2 = 0;
  }
  K_ = toCv(intrinsics_.K());
  // Colour classes for every 6-bit BGR cube, through the HSV thresholds.
  lut_.assign(1u << 18, 0);
  cv::Mat cube(1, 1 << 18, CV_8UC3), hsv;
  for (int i = 0; i < (1 << 18); ++i)
    cube.at<cv::Vec3b>(0, i) = cv::Vec3b(static_cast<uchar>(((i >> 12) & 63) << 2 | 2),
                                         static_cast<uchar>(((i >> 6) & 63) << 2 | 2), static_cast<uchar>((i & 63) << 2 | 2));
  cv::cvtColor(cube, hsv, cv::COLOR_BGR2HSV);
  for (int i = 0; i < (1 << 18); ++i)
    for (const auto& [colour, range] : settings_.thresholds.ranges)
      if (range.contains(hsv.at<cv::Vec3b>(0, i))) lut_[i] = static_cast<std::uint8_t>(static_cast<int>(colour) + 1);
}

std::array<double, 3> tableWhiteBalance(const cv::Mat& bgr) {
  std::array<double, 3> gains{1.0, 1.0, 1.0};
  if (bgr.empty() || bgr.type() != CV_8UC3) return gains;
  // bright (top 40 % of the brightest channel) and nearly neutral ((max - min) / max <= 0.36: a
  // white table under casts of ±20 % in two channels is at 0.33)
  std::vector<int> peak;
  peak.reserve(static_cast<std::size_t>(bgr.total() / 16 + 1));
  for (int y = 0; y < bgr.rows; y += 4)
    for (int x = 0; x < bgr.cols; x += 4) {
      const auto p = bgr.at<cv::Vec3b>(y, x);
      peak.push_back(std::max({p[0], p[1], p[2]}));
    }
  if (peak.empty()) return gains;
  std::vector<int> sorted = peak;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() * 6 / 10), sorted.end());
  const int bright = std::max(40, sorted[sorted.size() * 6 / 10]);
  // unclipped pixels first (a clipped channel understates the cast); clipped ones when there is nothing else
  std::array<std::vector<int>, 3> channel;
  for (const int clip : {250, 256}) {
    for (auto& v : channel) v.clear();
    for (int y = 0; y < bgr.rows; y += 4)
      for (int x = 0; x < bgr.cols; x += 4) {
        const auto p = bgr.at<cv::Vec3b>(y, x);
        const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
        if (hi < bright || hi >= clip || (hi - lo) > 0.36 * hi) continue;
        for (int c = 0; c < 3; ++c) channel[static_cast<std::size_t>(c)].push_back(p[c]);
      }
    if (channel[0].size() >= peak.size() / 20) break;
  }
  if (channel[0].size() < peak.size() / 100 + 10) return gains;
  double median[3], mean = 0;
  for (std::size_t c = 0; c < 3; ++c) {
    auto& v = channel[c];
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    median[c] = std::max(1, v[v.size() / 2]);
    mean += median[c] / 3;
  }
  // the balance only: the table's level stays (exposure is the thresholds' V floors' business)
  for (std::size_t c = 0; c < 3; ++c) gains[c] = std::clamp(mean / median[c], 0.4, 3.0);
  return gains;
}

cv::Mat applyGains(const cv::Mat& bgr, const std::array<double, 3>& g) {
  cv::Mat out;
  bgr.convertTo(out, CV_32FC3);
  out = out.mul(cv::Scalar(g[0], g[1], g[2]));
  out.convertTo(out, CV_8UC3);  // saturating
  return out;
}

cv::Mat Locator::balanced(const cv::Mat& bgr) const {
  return settings_.white_balance ? applyGains(bgr, tableWhiteBalance(bgr)) : bgr;
}

cv::Mat Locator::labelImage(const cv::Mat& bgr) const { return labels(balanced(bgr)); }

cv::Mat Locator::labels(const cv::Mat& bgr) const {
  cv::Mat out(bgr.size(), CV_8U);
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* in = bgr.ptr<cv::Vec3b>(y);
    auto* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) o[x] = lut_[(in[x][0] >> 2) << 12 | (in[x][1] >> 2) << 6 | (in[x][2] >> 2)];
  }
  return out;
}

std::vector<cv::Point2d> Locator::undistortPoints(const std::vector<cv::Point2d>& px) const {
  if (dist_.empty() || px.empty()) return px;
  std::vector<cv::Point2d> out;
  cv::undistortPoints(px, out, K_, dist_, cv::noArray(), K_);
  return out;
}

LocateResult Locator::locate(const cv::Mat& raw, bool want_top_view) const {
  LocateResult r;
  if (raw.empty() || raw.type() != CV_8UC3) {
    r.error = "not a colour image";
    return r;
  }
  if (settings_.white_balance) r.white_balance = tableWhiteBalance(raw);
  const cv::Mat bgr = settings_.white_balance ? applyGains(raw, r.white_balance) : raw;
  const cv::Mat lab = labels(bgr);
  const TableColour table = tableColour(bgr);
  // Markers (found in the camera image, their corners then undistorted).
  auto detection = [this](const Blob& blob, const std::array<Eigen::Vector2d, 4>& corners) {
    MarkerDetection d;
    std::vector<cv::Point2d> pts{{blob.centroid.x(), blob.centroid.y()}};
    for (const auto& c : corners) pts.emplace_back(c.x(), c.y());
    pts = undistortPoints(pts);
    d.centroid_px = {pts[0].x, pts[0].y};
    for (std::size_t j = 0; j < 4; ++j) d.corners_px[j] = {pts[j + 1].x, pts[j + 1].y};
    d.area_px = blob.area;
    return d;
  };
  std::vector<std::string> missing;
  std::vector<LabelledQuad> squares;  // squares of marker colours the thresholds see (of similar size per colour)
  for (Colour m : kMarkers) {
    const auto found = blobs(lab == static_cast<int>(m) + 1, settings_.min_marker_area_px);
    std::vector<std::pair<Blob, std::array<Eigen::Vector2d, 4>>> quads;
    for (const auto& b : found)
      if (auto q = quadCorners(b.contour); q && surroundedByTable(b.contour, bgr, table)) quads.emplace_back(b, *q);
    for (std::size_t k = 0; k < quads.size(); ++k)
      if (k == 0 || quads[k].first.area > 0.5 * quads[0].first.area) squares.push_back({m, quads[k].first, quads[k].second, {}});
    if (quads.empty()) {
      missing.push_back(std::string("marker ") + colourName(m) + " not found");
      continue;
    }
    if (quads.size() > 1 && quads[1].first.area > 0.5 * quads[0].first.area) {
      missing.push_back(std::string("marker ") + colourName(m) + " ambiguous (" + std::to_string(quads.size()) +
                        " candidates)");
      continue;
    }
    r.markers[m] = detection(quads[0].first, quads[0].second);
  }
  if (missing.empty()) {
    // four markers, one of each colour: they must go round the square in the table's order (two
    // adjacent colours swapped under a cast do not)
    std::array<Eigen::Vector2d, 4> c;
    for (std::size_t k = 0; k < 4; ++k) c[k] = r.markers[kMarkers[k]].centroid_px;
    if (!inTableOrder(c)) {
      r.markers.clear();
      missing.push_back("markers not in the table's order (colours swapped?)");
    }
  }
  squares = mergeOverlapping(std::move(squares));
  if (!missing.empty() && squares.size() <= 4) {
    // the fixed thresholds failed: the markers by their hues relative to each other
    if (const auto rel = markersByRelativeHue(bgr, settings_.min_marker_area_px)) {
      for (std::size_t k = 0; k < 4; ++k) r.markers[kMarkers[k]] = detection((*rel)[k].blob, (*rel)[k].corners);
      r.markers_by_relative_hue = true;
      missing.clear();
    }
  }
  // for the layout: also the marker-sized squares the thresholds gave an item's colour (an orange
  // marker taken for red under a warm cast); the targets and the disk are round, and fit no
  // homography with three markers
  if (!missing.empty() || !squares.empty()) {
    double marker_area = 0;
    for (const auto& sq : squares) marker_area = std::max(marker_area, sq.blob.area);
    for (Colour c : {Colour::kRed, Colour::kBlue, Colour::kGreen})
      for (const auto& b : blobs(lab == static_cast<int>(c) + 1, settings_.min_marker_area_px))
        if (b.area < 2.0 * marker_area && b.area > 0.3 * marker_area)
          if (auto q = quadCorners(b.contour); q && surroundedByTable(b.contour, bgr, table)) squares.push_back({c, b, *q, {}});
    squares = mergeOverlapping(std::move(squares));
  }
  std::vector<MarkerDetection> square_detections;
  for (const auto& sq : squares) square_detections.push_back(detection(sq.blob, sq.corners));
  if (!missing.empty()) {
    // still not: the squares by their places in the known layout
    if (auto placed = placeByLayout(squares, square_detections)) {
      r.markers = std::move(placed->first);
      r.markers_by_layout = true;
      missing.clear();
    }
  }
  if (!missing.empty()) {
    for (const auto& s : missing) r.error += (r.error.empty() ? "" : "; ") + s;
    return r;
  }
  std::optional<MarkerFit> fit = fitMarkers(r.markers);
  if (!fit || fit->residual_px > kMaxMarkerResidualPx) {
    // sixteen corners of four squares fit one homography to a pixel or two; far more means one
    // "marker" is something else (the disk taken for cyan under a cast): the squares placed by
    // the known layout instead, or refused, never used
    auto placed = r.markers_by_layout ? std::nullopt : placeByLayout(squares, square_detections);
    if (!placed) {
      r.error = fit ? "the markers do not fit one homography (residual " +
                          std::to_string(fit->residual_px).substr(0, 5) + " px): a marker mistaken for another object?"
                    : "the markers do not define a homography";
      return r;
    }
    r.markers = std::move(placed->first);
    fit = placed->second;
    r.markers_by_layout = true;
  }
  r.homography = fit->H;
  r.reprojection_error_px = fit->residual_px;
  r.ok = true;
  locateItems(bgr, lab, r, want_top_view);
  return r;
}

void Locator::locateItems(const cv::Mat& bgr, const cv::Mat& lab, LocateResult& r, bool want_top_view) const {
  // Items: blobs in the camera image whose outlines, undistorted and mapped through the
  // homography, are polygons in the table frame: their area-weighted centroids are those of the
  // top view (1 px = 1 mm) without warping a single pixel.
  auto find = [&](Colour c, double expected_area_mm2, ItemDetection& out) {
    double best_area = 0;
    for (const Blob& b : blobs(lab == static_cast<int>(c) + 1, 4.0)) {
      std::vector<cv::Point2d> pts;
      pts.reserve(b.contour.size());
      for (const auto& p : b.contour) pts.emplace_back(p.x, p.y);
      pts = undistortPoints(pts);
      std::vector<Eigen::Vector2d> poly;
      poly.reserve(pts.size());
      for (const auto& p : pts) poly.push_back(apply(r.homography, {p.x, p.y}));
      const auto [area, centroid] = polygonMoments(poly);
      if (area < 0.25 * expected_area_mm2 || area > 3.0 * expected_area_mm2 || area <= best_area) continue;
      // the items lie inside the delimited square (the paper, section 2.3): a blob of the colour
      // outside it is something else (a reddish floor under a warm cast)
      if (!(centroid.x() >= 0 && centroid.x() <= kSquareMm && centroid.y() >= 0 && centroid.y() <= kSquareMm)) continue;
      best_area = area;
      out.found = true;
      out.area_mm2 = area;
      out.table_mm = centroid;
    }
    if (!out.found) out.problem = std::string(colourName(c)) + " not found";
  };
  find(Colour::kRed, M_PI * kTargetRadiusMm * kTargetRadiusMm, r.red);
  find(Colour::kGreen, M_PI * kTargetRadiusMm * kTargetRadiusMm, r.green);
  find(Colour::kBlue, M_PI * kDiskRadiusMm * kDiskRadiusMm, r.disk);
  if (r.disk.found && settings_.correct_disk_height) {
    // The disk's blob is its top (6 mm up) and the side wall facing the camera, seen through the
    // z = 0 homography: on the table it is the convex hull of the disk's base and of its top
    // projected from the camera centre. Move the estimate until that hull's centroid is the
    // observed one.
    const CameraPose pose = poseFromHomography(r.homography.inverse(), intrinsics_.K());
    const Eigen::Vector3d cam = pose.centre();
    const Eigen::Vector2d observed = r.disk.table_mm;
    auto modelCentroid = [&](const Eigen::Vector2d& c) {
      const double k = cam.z() / (cam.z() - kDiskHeightMm);
      const Eigen::Vector2d top = cam.head<2>() + (c - cam.head<2>()) * k;
      std::vector<cv::Point2f> pts, hull;
      for (int i = 0; i < 72; ++i) {
        const double a = 2 * M_PI * i / 72;
        const Eigen::Vector2d d(std::cos(a), std::sin(a));
        const Eigen::Vector2d p0 = c + kDiskRadiusMm * d, p1 = top + kDiskRadiusMm * k * d;
        pts.emplace_back(static_cast<float>(p0.x()), static_cast<float>(p0.y()));
        pts.emplace_back(static_cast<float>(p1.x()), static_cast<float>(p1.y()));
      }
      cv::convexHull(pts, hull);
      std::vector<Eigen::Vector2d> poly;
      for (const auto& p : hull) poly.emplace_back(p.x, p.y);
      return polygonMoments(poly).second;
    };
    if (cam.z() > kDiskHeightMm) {
      Eigen::Vector2d est = observed;
      for (int it = 0; it < 5; ++it) est += observed - modelCentroid(est);
      r.disk.table_mm = est;
    }
  }
  for (ItemDetection* d : {&r.disk, &r.red, &r.green})
    if (d->found) d->robot_mm = tableToRobot(d->table_mm);
  if (r.red.found && r.green.found) {
    const bool red_left = r.red.robot_mm.x() < r.green.robot_mm.x();
    r.left_target = red_left ? "red" : "green";
    r.right_target = red_left ? "green" : "red";
  }
  if (want_top_view) {
    // The 400 x 400 top view: each pixel (u, v) mm mapped to the camera image (homography, then
    // the lens distortion).
    const Eigen::Matrix3d Hinv = r.homography.inverse();
    cv::Mat mapx(400, 400, CV_32F), mapy(400, 400, CV_32F);
    const Intrinsics& in = intrinsics_;
    for (int v = 0; v < 400; ++v)
      for (int u = 0; u < 400; ++u) {
        const Eigen::Vector2d p = apply(Hinv, {u + 0.5, v + 0.5});
        double x = (p.x() - in.cx) / in.fx, y = (p.y() - in.cy) / in.fy;
        const double r2 = x * x + y * y, radial = 1 + in.k1 * r2 + in.k2 * r2 * r2 + in.k3 * r2 * r2 * r2;
        const double xd = x * radial + 2 * in.p1 * x * y + in.p2 * (r2 + 2 * x * x);
        const double yd = y * radial + in.p1 * (r2 + 2 * y * y) + 2 * in.p2 * x * y;
        mapx.at<float>(v, u) = static_cast<float>(in.fx * xd + in.cx);
        mapy.at<float>(v, u) = static_cast<float>(in.fy * yd + in.cy);
      }
    cv::remap(bgr, r.top_view, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90, 90, 95));
  }
}

LocateResult TrackedLocator::update(const cv::Mat& bgr, bool want_top_view) {
  LocateResult r = locator_.locate(bgr, want_top_view);
  if (r.ok) {
    have_ = true;
    last_ = r;
    return r;
  }
  if (!have_) return r;
  // Markers covered (an arm over them, a hand): keep the last good homography, flagged stale.
  LocateResult s;
  s.ok = true;
  s.stale = true;
  s.error = r.error;
  s.markers = last_.markers;
  s.homography = last_.homography;
  s.reprojection_error_px = last_.reprojection_error_px;
  locator_.locateItems(bgr, locator_.labelImage(bgr), s, want_top_view);
  return s;
}

}  // namespace sabci::vision
