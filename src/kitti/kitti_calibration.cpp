#include "pcl_vote3deep/kitti/kitti_calibration.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "pcl_vote3deep/io/file_io.h"

namespace pcl_vote3deep {

namespace {

struct Entry {
  std::vector<double> values;
  int line = 0;
};

std::map<std::string, Entry> readEntries(const std::string& path) {
  // A calib file is ~1 KB: refuse anything big before reading it.
  constexpr std::uint64_t kMaxCalibBytes = 1 << 20;
  std::map<std::string, Entry> entries;
  for (const TextLine& l : readTextLines(path, kMaxCalibBytes, "calib file")) {
    const std::string& text = l.text;
    const int line = l.number;
    const auto colon = text.find(':');
    if (colon == std::string::npos) throw IoError(path, "line has no 'KEY:' prefix", line);
    std::string key = text.substr(0, colon);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    Entry e;
    e.line = line;
    std::istringstream in(text.substr(colon + 1));
    for (std::string tok; in >> tok;) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw IoError(path, key + ": '" + tok + "' is not a finite number", line);
      e.values.push_back(v);
    }
    entries[key] = e;
  }
  return entries;
}

const Entry* findKey(const std::map<std::string, Entry>& entries,
                     std::initializer_list<const char*> names) {
  for (const char* n : names) {
    auto it = entries.find(n);
    if (it != entries.end()) return &it->second;
  }
  return nullptr;
}

template <int R, int C>
Eigen::Matrix<double, R, C> toMatrix(const Entry& e, const std::string& key,
                                     const std::string& path) {
  if (e.values.size() != static_cast<std::size_t>(R * C))
    throw IoError(path,
                  key + " has " + std::to_string(e.values.size()) + " numbers, expected " +
                      std::to_string(R * C),
                  e.line);
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) m(r, c) = e.values[static_cast<std::size_t>(r * C + c)];
  return m;
}

void writeRow(std::ostream& out, const std::string& key, const double* data, int rows, int cols) {
  out << key << ':';
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out << ' ' << data[r * cols + c];
  out << '\n';
}

}  // namespace

KittiCalibration::KittiCalibration() {
  for (auto& p : P) p = Matrix34::Identity();
  R0_rect.setIdentity();
  Tr_velo_to_cam = Matrix34::Identity();
  Tr_imu_to_velo = Matrix34::Identity();
}

KittiCalibration KittiCalibration::load(const std::string& path) {
  const auto entries = readEntries(path);
  KittiCalibration calib;
  for (int i = 0; i < 4; ++i) {
    const std::string key = "P" + std::to_string(i);
    const Entry* e = findKey(entries, {key.c_str()});
    if (!e) throw IoError(path, "missing key " + key);
    calib.P[i] = toMatrix<3, 4>(*e, key, path);
  }
  const Entry* r0 = findKey(entries, {"R0_rect", "R_rect"});
  if (!r0) throw IoError(path, "missing key R0_rect");
  calib.R0_rect = toMatrix<3, 3>(*r0, "R0_rect", path);
  const Entry* tv = findKey(entries, {"Tr_velo_to_cam", "Tr_velo_cam"});
  if (!tv) throw IoError(path, "missing key Tr_velo_to_cam");
  calib.Tr_velo_to_cam = toMatrix<3, 4>(*tv, "Tr_velo_to_cam", path);
  if (const Entry* ti = findKey(entries, {"Tr_imu_to_velo", "Tr_imu_velo"}))
    calib.Tr_imu_to_velo = toMatrix<3, 4>(*ti, "Tr_imu_to_velo", path);
  if (std::abs(calib.R0_rect.determinant()) < 1e-6)
    throw IoError(path, "R0_rect is singular", r0->line);
  if (std::abs(calib.Tr_velo_to_cam.leftCols<3>().determinant()) < 1e-6)
    throw IoError(path, "Tr_velo_to_cam rotation is singular", tv->line);
  return calib;
}

KittiCalibration KittiCalibration::axisSwap() {
  KittiCalibration c;
  c.Tr_velo_to_cam.setZero();
  c.Tr_velo_to_cam(0, 1) = -1;
  c.Tr_velo_to_cam(1, 2) = -1;
  c.Tr_velo_to_cam(2, 0) = 1;
  c.R0_rect.setIdentity();
  return c;
}

void KittiCalibration::save(const std::string& path) const {
  std::ostringstream out;
  out << std::scientific << std::setprecision(12);
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> m = P[i];
    writeRow(out, "P" + std::to_string(i), m.data(), 3, 4);
  }
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = R0_rect;
  writeRow(out, "R0_rect", r.data(), 3, 3);
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> tv = Tr_velo_to_cam;
  writeRow(out, "Tr_velo_to_cam", tv.data(), 3, 4);
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> ti = Tr_imu_to_velo;
  writeRow(out, "Tr_imu_to_velo", ti.data(), 3, 4);
  writeWholeFile(path, out.str());  // checked after close
}

Eigen::Vector3d KittiCalibration::velodyneToRect(const Eigen::Vector3d& p) const {
  return R0_rect * (Tr_velo_to_cam.leftCols<3>() * p + Tr_velo_to_cam.col(3));
}

Eigen::Vector3d KittiCalibration::rectToVelodyne(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d cam = R0_rect.inverse() * p;
  return Tr_velo_to_cam.leftCols<3>().inverse() * (cam - Tr_velo_to_cam.col(3));
}

Eigen::Vector2d KittiCalibration::projectRectToImage(const Eigen::Vector3d& p,
                                                     double* depth) const {
  const Eigen::Vector3d q = P[2] * p.homogeneous();
  if (depth) *depth = q.z();
  return Eigen::Vector2d(q.x() / q.z(), q.y() / q.z());
}

Eigen::Matrix<double, 3, 8> KittiCalibration::boxCornersRect(const KittiObject& o) {
  const double l = o.length, w = o.width, h = o.height;
  // Object frame: x along the heading, z to the left (camera y is down, so up is -y).
  const double xs[8] = {l / 2, -l / 2, -l / 2, l / 2, l / 2, -l / 2, -l / 2, l / 2};
  const double zs[8] = {w / 2, w / 2, -w / 2, -w / 2, w / 2, w / 2, -w / 2, -w / 2};
  const double ys[8] = {0, 0, 0, 0, -h, -h, -h, -h};
  const double c = std::cos(o.rotation_y), s = std::sin(o.rotation_y);
  Eigen::Matrix<double, 3, 8> corners;
  for (int i = 0; i < 8; ++i) {
    // Rotation about the camera y axis by rotation_y.
    corners(0, i) = c * xs[i] + s * zs[i] + o.location.x();
    corners(1, i) = ys[i] + o.location.y();
    corners(2, i) = -s * xs[i] + c * zs[i] + o.location.z();
  }
  return corners;
}

Eigen::Matrix<double, 3, 8> KittiCalibration::boxCornersVelodyne(const KittiObject& o) const {
  const Eigen::Matrix<double, 3, 8> rect = boxCornersRect(o);
  Eigen::Matrix<double, 3, 8> velo;
  for (int i = 0; i < 8; ++i) velo.col(i) = rectToVelodyne(rect.col(i));
  return velo;
}

std::optional<Eigen::Vector4d> KittiCalibration::projectBoxToImageUnclipped(
    const KittiObject& o) const {
  // The bounding rectangle of the projection of the box's 12 edges after clipping them at the
  // near plane z = kNearPlane: corners in front project as they are, and every edge crossing the
  // plane contributes its crossing point.  A box entirely behind the plane has no image box.
  constexpr double kNearPlane = 0.1;  // m, KITTI's devkit's limit
  static const int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                    {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  const Eigen::Matrix<double, 3, 8> corners = boxCornersRect(o);
  Eigen::Vector4d box(std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                      std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest());
  bool any = false;
  auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = projectRectToImage(p);
    if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) return;
    box[0] = std::min(box[0], uv.x());
    box[1] = std::min(box[1], uv.y());
    box[2] = std::max(box[2], uv.x());
    box[3] = std::max(box[3], uv.y());
    any = true;
  };
  for (int i = 0; i < 8; ++i)
    if (corners(2, i) >= kNearPlane) add(corners.col(i));
  for (const auto& e : kEdges) {
    const Eigen::Vector3d a = corners.col(e[0]), b = corners.col(e[1]);
    if ((a.z() < kNearPlane) != (b.z() < kNearPlane)) {
      const double t = (kNearPlane - a.z()) / (b.z() - a.z());
      add(a + t * (b - a));
    }
  }
  if (!any) return std::nullopt;
  return box;
}

std::optional<Eigen::Vector4d> KittiCalibration::projectBoxToImage(const KittiObject& o,
                                                                   int image_width,
                                                                   int image_height) const {
  auto box = projectBoxToImageUnclipped(o);
  if (!box) return std::nullopt;
  Eigen::Vector4d b = *box;
  b[0] = std::max(b[0], 0.0);
  b[1] = std::max(b[1], 0.0);
  b[2] = std::min(b[2], static_cast<double>(image_width - 1));
  b[3] = std::min(b[3], static_cast<double>(image_height - 1));
  if (b[0] >= b[2] || b[1] >= b[3]) return std::nullopt;
  return b;
}

}  // namespace pcl_vote3deep
