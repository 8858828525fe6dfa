// Labels in the drawn views (issue 29, item 7): with the disk and both targets crowded at the
// table's edge, every label of the camera image, the top view and the robot's views lies inside its
// picture and clear of the others; the participant's panes print no coordinates unless asked.
#include <gtest/gtest.h>

#include <QImage>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/rig/rig.hpp"
#include "sabci/ui/camera_view.hpp"
#include "sabci/ui/robot_view.hpp"
#include "sabci/vision/locator.hpp"
#include "sabci/vision/rig_vision.hpp"
#include "sabci/vision/scene_renderer.hpp"

using namespace sabci;
using namespace sabci::ui;

namespace {

QImage toQImage(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<qsizetype>(rgb.step), QImage::Format_RGB888).copy();
}

// The simulated camera's view of a table with the disk and both targets crowded in its right edge.
CameraSnapshot crowdedScene() {
  const rig::Rig rig = rig::loadRig(paths::defaultRig());
  vision::TableItems items;
  items.disk = {378, 210};
  items.red = {345, 185};
  items.green = {352, 250};
  auto cam = vision::CameraModel::preset("paper");
  EXPECT_TRUE(cam);
  const cv::Mat frame = vision::renderScene(*cam, items);
  const vision::Locator locator(vision::settingsFromRig(rig));
  CameraSnapshot s;
  s.located = locator.locate(frame, true);
  EXPECT_TRUE(s.located.ok) << s.located.error;
  s.raw = toQImage(frame);
  s.top = toQImage(s.located.top_view);
  return s;
}

void expectApartAndInside(const std::vector<QRectF>& labels, const std::vector<QString>& texts, const QRectF& inside,
                          const std::string& where) {
  ASSERT_EQ(labels.size(), texts.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_TRUE(inside.adjusted(-0.5, -0.5, 0.5, 0.5).contains(labels[i]))
        << where << ": '" << texts[i].toStdString() << "' leaves its picture";
    for (std::size_t j = i + 1; j < labels.size(); ++j)
      EXPECT_FALSE(labels[i].intersects(labels[j]))
          << where << ": '" << texts[i].toStdString() << "' over '" << texts[j].toStdString() << "'";
  }
}

bool anyCoordinates(const std::vector<QString>& texts) {
  for (const auto& t : texts)
    if (t.contains('[') || t.contains(" mm") || (t.toInt() != 0 && t.size() <= 4)) return true;
  return false;
}

}  // namespace

TEST(Labels, CrowdedItemsKeepTheirLabelsApartAndInsideEachPicture) {
  const CameraSnapshot s = crowdedScene();
  ASSERT_TRUE(s.located.disk.found && s.located.red.found && s.located.green.found);
  for (const auto kind : {CameraImage::Kind::kRaw, CameraImage::Kind::kTop}) {
    CameraImage image(kind);
    image.resize(kind == CameraImage::Kind::kRaw ? 420 : 300, 300);
    image.setSnapshot(s);
    (void)image.grab();  // paints
    const std::string where = kind == CameraImage::Kind::kRaw ? "camera image" : "top view";
    ASSERT_GE(image.labelTexts().size(), 3u) << where;
    expectApartAndInside(image.labelRects(), image.labelTexts(), image.imageRect(), where);
    if (kind == CameraImage::Kind::kTop) EXPECT_TRUE(anyCoordinates(image.labelTexts()));  // the experimenter's
    image.setCoordinates(false);  // the participant's
    (void)image.grab();
    EXPECT_FALSE(anyCoordinates(image.labelTexts())) << where;
    expectApartAndInside(image.labelRects(), image.labelTexts(), image.imageRect(), where + ", participant");
  }
  // the robot's top and side views, at a laptop's size: the items' names inside each view's box
  const rig::Rig rig = rig::loadRig(paths::defaultRig());
  ArmDrawing arm;
  arm.resize(330, 220);
  arm.setAxisPanel(false);
  arm.setModel(std::make_shared<const kinematics::ArmModel>(kinematics::ArmModel::fromUrdfFile(rig.urdf)));
  std::vector<std::pair<QString, Eigen::Vector2d>> items;
  for (const auto& [name, d] : {std::pair{"disk", &s.located.disk}, std::pair{"red", &s.located.red},
                                std::pair{"green", &s.located.green}})
    items.push_back({name, d->robot_mm});
  arm.setItems(items);
  (void)arm.grab();
  ASSERT_EQ(arm.viewBoxes().size(), 2u);
  ASSERT_EQ(arm.labelTexts().size(), 8u);  // 3 names and the effector's position, in each view
  for (int k = 0; k < 2; ++k) {
    const std::vector<QRectF> rects(arm.labelRects().begin() + 4 * k, arm.labelRects().begin() + 4 * k + 4);
    const std::vector<QString> texts(arm.labelTexts().begin() + 4 * k, arm.labelTexts().begin() + 4 * k + 4);
    expectApartAndInside(rects, texts, arm.viewBoxes()[static_cast<std::size_t>(k)], k == 0 ? "top view" : "side view");
  }
  arm.setCoordinates(false);
  (void)arm.grab();
  EXPECT_EQ(arm.labelTexts().size(), 6u);
  EXPECT_FALSE(anyCoordinates(arm.labelTexts()));
}
