// header_examples CLOUD CALIB
//
// The \code examples of the installed headers, each copied as written into a function of one
// cloud and run.  The test snippets_match_examples checks that every \code block under include/
// is text of this file (or of another example), so a header's example cannot stop compiling
// unnoticed.
#include <pcl_vote3deep/detection/vote3deep_detector.h>
#include <pcl_vote3deep/engine/bundled_model_directory.h>
#include <pcl_vote3deep/engine/model_file.h>
#include <pcl_vote3deep/features/voxel_feature_estimation.h>
#include <pcl_vote3deep/io/point_cloud_io.h>
#include <pcl_vote3deep/kitti/camera_frustum_filter.h>
#include <pcl_vote3deep/kitti/kitti_results.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using Cloud = pcl::PointCloud<pcl::PointXYZI>;

// pcl_vote3deep/engine/bundled_model_directory.h
void bundledModelDirectoryExample() {
  const std::string dir = pcl_vote3deep::bundledModelDirectory();
  const pcl_vote3deep::Model car = pcl_vote3deep::loadModel(dir + "/car.v3dmodel");
  std::cout << "bundledModelDirectory: " << dir << ": " << car.metadata.class_name << "\n";
}

// pcl_vote3deep/detection/vote3deep_detector.h
void detectorExample(const Cloud::Ptr& cloud) {
  const std::string models = pcl_vote3deep::bundledModelDirectory();
  pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(pcl_vote3deep::loadModel(models + "/car.v3dmodel"));  // runs at its bins
  detector.setInputCloud(cloud);
  std::vector<pcl_vote3deep::Detection> detections;
  detector.detect(detections);
  std::cout << "Vote3DeepDetector: " << detections.size() << " detections at "
            << detector.orientationBins().count() << " orientations\n";
}

// pcl_vote3deep/kitti/camera_frustum_filter.h
void cameraFrustumFilterExample(const Cloud::Ptr& cloud, const std::string& calib_file) {
  const pcl_vote3deep::KittiCalibration calib = pcl_vote3deep::KittiCalibration::load(calib_file);
  pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(
      pcl_vote3deep::loadModel(pcl_vote3deep::bundledModelDirectory() + "/car.v3dmodel"));
  pcl_vote3deep::CameraFrustumFilter<pcl::PointXYZI> view;
  view.setCalibration(calib);
  view.setInputCloud(cloud);
  auto in_view = std::make_shared<pcl::Indices>();
  view.filter(*in_view);
  detector.setInputCloud(cloud);
  detector.setIndices(in_view);
  std::vector<pcl_vote3deep::Detection> detections;
  detector.detect(detections);
  const std::vector<pcl_vote3deep::KittiObject> lines =
      pcl_vote3deep::toKittiResults(detections, calib);  // boxes outside the image dropped
  std::cout << "CameraFrustumFilter: " << in_view->size() << " of " << cloud->size()
            << " points in view, " << lines.size() << " of " << detections.size()
            << " detections in the image\n";
}

// pcl_vote3deep/features/voxel_feature_estimation.h
void voxelFeatureEstimationExample(const Cloud::Ptr& cloud) {
  pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(cloud);
  vfe.setCellSize(0.2f);
  vfe.setYaw(M_PI / 4);  // one of the detector's orientations
  pcl_vote3deep::SparseFeatureGrid grid;
  vfe.computeFeatureGrid(grid);  // grid.features(): N x 6
  pcl::PointCloud<pcl::PointXYZI> centroids;
  vfe.filter(centroids);  // drop-in for pcl::VoxelGrid
  std::cout << "VoxelFeatureEstimation: " << grid.size() << " cells, " << centroids.size()
            << " centroids\n";
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: header_examples CLOUD CALIB\n";
    return 2;
  }
  try {
    Cloud::Ptr cloud(new Cloud);
    pcl_vote3deep::loadPointCloud(argv[1], *cloud);
    bundledModelDirectoryExample();
    detectorExample(cloud);
    cameraFrustumFilterExample(cloud, argv[2]);
    voxelFeatureEstimationExample(cloud);
  } catch (const std::exception& e) {
    std::cerr << "header_examples: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
