// detect_library CLOUD
//
// The README's library snippet as a program: the bundled car, pedestrian and cyclist models,
// found by the library (bundledModelDirectory()), run on one cloud (.bin/.pcd/.ply) with the
// models' own settings, as vote3deep_detect does; prints one line per detection.  The test
// snippets_match_examples checks that the README's snippet is this program's text; deb_package
// and install_tree_examples build and run it against installed trees.
#include <pcl_vote3deep/detection/intensity_scale.h>
#include <pcl_vote3deep/detection/vote3deep_detector.h>
#include <pcl_vote3deep/engine/bundled_model_directory.h>
#include <pcl_vote3deep/engine/model_file.h>
#include <pcl_vote3deep/io/point_cloud_io.h>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: detect_library CLOUD\n";
    return 2;
  }
  try {
    // A .pcd, .ply or KITTI .bin file: x, y, z and intensity, in the sensor frame.
    pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
    pcl_vote3deep::loadPointCloud(argv[1], *cloud);

    const std::string models = pcl_vote3deep::bundledModelDirectory();
    pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
    for (const char* name : {"car", "pedestrian", "cyclist"})
      detector.addModel(pcl_vote3deep::loadModel(models + "/" + name + ".v3dmodel"));
    // Intensities on KITTI's 0-1, 0-255 or 0-65535: recognised per cloud (or set 255, ...).
    detector.setIntensityScale(pcl_vote3deep::kAutoIntensityScale);
    detector.setInputCloud(cloud);                     // setIndices() is honoured
    std::vector<pcl_vote3deep::Detection> detections;  // class, score, sensor-frame box
    detector.detect(detections);

    std::cout << "models " << models << "\n";
    for (const pcl_vote3deep::Detection& d : detections) {
      const Eigen::Vector3f c = d.box.center();  // sensor frame, m
      std::cout << d.class_name << " " << d.score << " at " << c.x() << " " << c.y() << " " << c.z()
                << " yaw " << d.box.yaw << "\n";
    }
    std::cout << detections.size() << " detections\n";
    return 0;
  } catch (const std::exception& e) {  // a bad file, a cloud off every intensity scale, ...
    std::cerr << "detect_library: error: " << e.what() << "\n";
    return 1;
  }
}
