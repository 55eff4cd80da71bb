// vote3deep_features: turns a point cloud (.bin / .pcd / .ply) into the Vote3Deep feature grid
// and writes it as a binary PCD of pcl_vote3deep::VoxelFeature points (one per occupied cell).
//
//   vote3deep_features INPUT -o OUTPUT.pcd [--cell 0.2] [--crop=XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX]
//                      [--yaw RAD] [--centroids]
//
// The old spellings (OUTPUT.pcd as a second argument, --crop with six separate numbers) still
// work for one release, with a deprecation warning (docs/apps.md).
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/features/point_types.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/pcd_file.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace po = boost::program_options;

namespace {

int run(int argc, char** argv) {
  float cell = pcl_vote3deep::kDefaultCellSize;
  float yaw = 0.0f;
  std::string crop_text, output;
  std::vector<std::string> inputs;
  po::options_description opts(
      "vote3deep_features: the Vote3Deep cell features (occupancy, mean and variance of "
      "reflectance,\nlinear/planar/scatter shape factors) of INPUT (.bin KITTI velodyne, .pcd or "
      ".ply), one\npcl_vote3deep::VoxelFeature point per occupied cell in OUTPUT.pcd (binary)\n"
      "usage: vote3deep_features INPUT -o OUTPUT.pcd [options]\noptions");
  opts.add_options()("help,h", "this help")("output,o", po::value(&output),
                                            "feature cloud to write (.pcd)")(
      "cell", po::value<float>(&cell)->default_value(pcl_vote3deep::kDefaultCellSize, "0.2"),
      "cell size in metres")(
      "crop", po::value(&crop_text),
      "crop volume in the sensor frame in metres, --crop=XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX "
      "(applied before --yaw; default: none)")(
      "yaw", po::value<float>(&yaw)->default_value(0.0f, "0"),
      "rotate the cloud by R_z(yaw) (radians, counter-clockwise seen from above) before "
      "discretisation")("centroids",
                        "place each cell's point at the centroid of its points instead of the "
                        "cell centre")("input", po::value(&inputs), "the point cloud (positional)");
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!pcl_vote3deep::app::parseCommandLine(argc, argv, opts, pos, vm)) return 0;
  using pcl_vote3deep::app::UsageError;
  if (inputs.empty()) throw UsageError("no INPUT given");
  if (inputs.size() == 2 && output.empty()) {  // the old form: INPUT OUTPUT.pcd
    pcl_vote3deep::app::warnDeprecated("OUTPUT.pcd as a second argument", "-o/--output OUTPUT.pcd");
    output = inputs[1];
    inputs.pop_back();
  }
  if (inputs.size() != 1) throw UsageError("one INPUT cloud, got " + std::to_string(inputs.size()));
  const std::string input = inputs.front();
  if (output.empty()) throw UsageError("-o/--output OUTPUT.pcd is required");
  if (std::filesystem::path(output).extension() != ".pcd")
    throw UsageError("OUTPUT must end in .pcd, got '" + output + "'");
  std::vector<double> crop;
  if (!crop_text.empty()) crop = pcl_vote3deep::app::parseCrop("--crop", crop_text);
  if (!(cell > 0.0f) || !std::isfinite(cell))
    throw UsageError("--cell must be a positive finite size in metres");
  if (!std::isfinite(yaw)) throw UsageError("--yaw must be finite");

  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  const pcl_vote3deep::CloudLoadStats load = pcl_vote3deep::loadPointCloud(input, *cloud);
  const pcl_vote3deep::app::InputScope scope(input);

  pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(cell);
  vfe.setYaw(yaw);
  if (!crop.empty())
    vfe.setCropBox(Eigen::Vector3d(crop[0], crop[1], crop[2]).cast<float>(),
                   Eigen::Vector3d(crop[3], crop[4], crop[5]).cast<float>());
  vfe.setInputCloud(cloud);
  pcl::PointCloud<pcl_vote3deep::VoxelFeature> features;
  const auto t0 = std::chrono::steady_clock::now();
  vfe.computeFeatureCloud(features, vm.count("centroids")
                                        ? pcl_vote3deep::VoxelFeatureLocation::Centroid
                                        : pcl_vote3deep::VoxelFeatureLocation::CellCenter);
  const auto t1 = std::chrono::steady_clock::now();
  const pcl_vote3deep::VoxelFeatureStats& st = vfe.getLastStats();

  pcl_vote3deep::savePcdBinary(output, features);  // complete, or IoError naming it

  std::printf("input:            %s\n", input.c_str());
  std::printf("points read:      %zu\n", load.points_read);
  std::printf("points dropped:   %zu (non-finite)\n",
              load.points_dropped - load.intensity_out_of_range);
  if (load.intensity_out_of_range > 0)
    std::printf("points dropped:   %zu (|intensity| > %g)\n", load.intensity_out_of_range,
                static_cast<double>(pcl_vote3deep::kMaxAbsIntensity));
  if (load.has_intensity)
    std::printf("intensity:        field '%s', range [%g, %g]\n", load.intensity_field.c_str(),
                static_cast<double>(load.intensity_min), static_cast<double>(load.intensity_max));
  else
    std::printf("intensity:        none in the file (read as 0)\n");
  if (!crop.empty()) std::printf("points cropped:   %zu\n", st.cropped_points);
  if (st.out_of_range_points > 0)
    std::printf("points dropped:   %zu (beyond the cell coordinate range)\n",
                st.out_of_range_points);
  std::printf("cell size:        %g m, yaw %g rad\n", static_cast<double>(cell),
              static_cast<double>(yaw));
  std::printf("occupied cells:   %zu\n", features.size());
  std::printf("time:             %.3f ms (feature computation, one cold run)\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  std::printf("output:           %s\n", output.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pcl_vote3deep::app::runApp("vote3deep_features", argc, argv, run);
}
