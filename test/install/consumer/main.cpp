// Reads a KITTI frame and its labels through the installed library and prints a summary.
#include <pcl_vote3deep/engine/sparse_feature_grid.h>
#include <pcl_vote3deep/kitti/frame_source.h>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer KITTI_DIR\n";
    return 2;
  }
  try {
    pcl_vote3deep::FrameSource source(argv[1]);
    pcl::PointCloud<pcl::PointXYZI> cloud;
    const auto stats = source.loadCloud(source.ids().front(), cloud);
    pcl_vote3deep::SparseFeatureGrid grid(6, 0.2f);
    for (const auto& p : cloud) {
      const pcl_vote3deep::CellCoord c{static_cast<int>(std::floor(p.x / 0.2f)),
                                       static_cast<int>(std::floor(p.y / 0.2f)),
                                       static_cast<int>(std::floor(p.z / 0.2f))};
      if (!grid.contains(c)) grid.row(grid.addCell(c))[0] = 1.0f;
    }
    std::cout << "frames " << source.ids().size() << " points " << stats.points_read << " cells "
              << grid.size() << "\n";
    return grid.size() > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
