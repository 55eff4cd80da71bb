// The calibration of KITTI object training frame 000000 (data/kitti_sample/calib/000000.txt),
// copied verbatim.  Source: the KITTI Vision Benchmark Suite (CC BY-NC-SA 3.0).
#include "pcl_vote3deep/simulation/default_calibration.h"

namespace pcl_vote3deep {

namespace {
void fill34(KittiCalibration::Matrix34& m, const double (&v)[12]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
}
}  // namespace

KittiCalibration defaultKittiCalibration() {
  KittiCalibration k;
  const double p0[12] = {
      7.070493e+02, 0, 6.040814e+02, 0, 0, 7.070493e+02, 1.805066e+02, 0, 0, 0, 1, 0};
  const double p1[12] = {
      7.070493e+02, 0, 6.040814e+02, -3.797842e+02, 0, 7.070493e+02, 1.805066e+02, 0, 0, 0, 1, 0};
  const double p2[12] = {7.070493e+02,
                         0,
                         6.040814e+02,
                         4.575831e+01,
                         0,
                         7.070493e+02,
                         1.805066e+02,
                         -3.454157e-01,
                         0,
                         0,
                         1,
                         4.981016e-03};
  const double p3[12] = {7.070493e+02,
                         0,
                         6.040814e+02,
                         -3.341081e+02,
                         0,
                         7.070493e+02,
                         1.805066e+02,
                         2.330660e+00,
                         0,
                         0,
                         1,
                         3.201153e-03};
  const double tr[12] = {6.927964e-03,  -9.999722e-01, -2.757829e-03, -2.457729e-02,
                         -1.162982e-03, 2.749836e-03,  -9.999955e-01, -6.127237e-02,
                         9.999753e-01,  6.931141e-03,  -1.143899e-03, -3.321029e-01};
  const double imu[12] = {9.999976e-01,  7.553071e-04, -2.035826e-03, -8.086759e-01,
                          -7.854027e-04, 9.998898e-01, -1.482298e-02, 3.195559e-01,
                          2.024406e-03,  1.482454e-02, 9.998881e-01,  -7.997231e-01};
  fill34(k.P[0], p0);
  fill34(k.P[1], p1);
  fill34(k.P[2], p2);
  fill34(k.P[3], p3);
  fill34(k.Tr_velo_to_cam, tr);
  fill34(k.Tr_imu_to_velo, imu);
  k.R0_rect << 9.999128e-01, 1.009263e-02, -8.511932e-03, -1.012729e-02, 9.999406e-01,
      -4.037671e-03, 8.470675e-03, 4.123522e-03, 9.999556e-01;
  return k;
}

}  // namespace pcl_vote3deep
