// 3D boxes in the camera image (see camera_view.h).
#include "pcl_vote3deep/render/camera_view.h"

namespace pcl_vote3deep {

void drawBoxOnCameraImage(RgbImage& image, const KittiObject& object, const KittiCalibration& calib,
                          Rgb colour, int thickness) {
  constexpr double kNearPlane = 0.1;
  const Eigen::Matrix<double, 3, 8> c = KittiCalibration::boxCornersRect(object);
  // Box edges, then the front face's diagonals (corners 0, 3, 4, 7 are the front ones).
  static const int kEdges[14][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7},
                                    {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}, {0, 7}, {3, 4}};
  for (const auto& e : kEdges) {
    Eigen::Vector3d a = c.col(e[0]), b = c.col(e[1]);
    if (a.z() < kNearPlane && b.z() < kNearPlane) continue;
    if (a.z() < kNearPlane) a += (kNearPlane - a.z()) / (b.z() - a.z()) * (b - a);
    if (b.z() < kNearPlane) b += (kNearPlane - b.z()) / (a.z() - b.z()) * (a - b);
    const Eigen::Vector2d pa = calib.projectRectToImage(a), pb = calib.projectRectToImage(b);
    image.drawLine(pa.x(), pa.y(), pb.x(), pb.y(), colour, thickness);
  }
}

}  // namespace pcl_vote3deep
