// pcl_pipeline CLOUD MODEL_DIR OUT_DIR
//
// An ordinary PCL pipeline with Vote3Deep in it:
//   load (.bin/.pcd/.ply) -> pcl::PassThrough (drop points far above the sensor)
//   -> pcl::CropBox (keep a 70 m x 80 m area ahead) -> Vote3DeepDetector (all models in MODEL_DIR)
//   -> for each detection, pcl::ExtractIndices cuts its points into OUT_DIR/object_<i>_<class>.pcd
#include <pcl/filters/crop_box.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/io/pcd_io.h>
#include <pcl_vote3deep/detection/vote3deep_detector.h>
#include <pcl_vote3deep/engine/model_file.h>
#include <pcl_vote3deep/io/point_cloud_io.h>

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: pcl_pipeline CLOUD MODEL_DIR OUT_DIR\n";
    return 2;
  }
  try {
    using Cloud = pcl::PointCloud<pcl::PointXYZI>;
    Cloud::Ptr raw(new Cloud), passed(new Cloud), cropped(new Cloud);
    pcl_vote3deep::loadPointCloud(argv[1], *raw);

    pcl::PassThrough<pcl::PointXYZI> pass;  // nothing of interest 3 m above the sensor
    pass.setInputCloud(raw);
    pass.setFilterFieldName("z");
    pass.setFilterLimits(-3.0f, 3.0f);
    pass.filter(*passed);

    pcl::CropBox<pcl::PointXYZI> crop;  // ahead of the car
    crop.setInputCloud(passed);
    crop.setMin(Eigen::Vector4f(0.0f, -40.0f, -3.0f, 1.0f));
    crop.setMax(Eigen::Vector4f(70.0f, 40.0f, 3.0f, 1.0f));
    crop.filter(*cropped);

    pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
    for (const auto& e : std::filesystem::directory_iterator(argv[2]))
      if (e.path().extension() == ".v3dmodel")
        detector.addModel(pcl_vote3deep::loadModel(e.path().string()));
    // Each model brings its refinement after NMS (not in the paper; addModel applies it): the
    // bundled car's boxes fitted to their points, pedestrians and cyclists put on the ground and
    // onto their points across the line of sight, as vote3deep_detect does.
    detector.setInputCloud(cropped);
    std::vector<pcl_vote3deep::Detection> detections;
    detector.detect(detections);

    std::filesystem::create_directories(argv[3]);
    pcl::ExtractIndices<pcl::PointXYZI> extract;
    extract.setInputCloud(cropped);
    std::size_t i = 0;
    for (const auto& d : detections) {
      pcl::PointIndices::Ptr idx(new pcl::PointIndices);
      idx->indices = pcl_vote3deep::pointsInDetection<pcl::PointXYZI>(cropped, d);
      Cloud object;
      extract.setIndices(idx);
      extract.filter(object);
      const Eigen::Vector3f c = d.box.center();
      std::cout << d.class_name << " score " << d.score << " at (" << c.x() << ", " << c.y() << ", "
                << c.z() << "): " << object.size() << " points\n";
      if (!object.empty()) {
        const std::string path =
            std::string(argv[3]) + "/object_" + std::to_string(i) + "_" + d.class_name + ".pcd";
        pcl::io::savePCDFileBinary(path, object);
      }
      ++i;
    }
    std::cout << raw->size() << " points -> " << cropped->size() << " after PassThrough + CropBox, "
              << detections.size() << " detections in " << detector.getLastTiming().total_ms
              << " ms\n";
  } catch (const std::exception& e) {
    std::cerr << "pcl_pipeline: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
