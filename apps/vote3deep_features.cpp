// vote3deep_features: turns a point cloud (.bin / .pcd / .ply) into the Vote3Deep feature grid
// and writes it as a binary PCD of pcl_vote3deep::VoxelFeature points (one per occupied cell).
//
//   vote3deep_features INPUT OUTPUT.pcd [--cell 0.2] [--crop xmin ymin zmin xmax ymax zmax]
//                      [--yaw RAD] [--centroids]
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

const char* kUsage =
    "Usage: vote3deep_features INPUT OUTPUT.pcd [options]\n"
    "Computes the Vote3Deep cell features (occupancy, mean and variance of reflectance, linear/\n"
    "planar/scatter shape factors) of INPUT (.bin KITTI velodyne, .pcd or .ply) and writes one\n"
    "pcl_vote3deep::VoxelFeature point per occupied cell to OUTPUT.pcd (binary).\n";

int run(int argc, char** argv) {
  float cell = 0.2f;
  float yaw = 0.0f;
  std::vector<float> crop;
  std::string input, output;
  po::options_description opts("Options");
  opts.add_options()("help", "show this help")(
      "cell", po::value<float>(&cell)->default_value(0.2f, "0.2"), "cell size in metres")(
      "crop", po::value<std::vector<float>>(&crop)->multitoken(),
      "crop box in the sensor frame: xmin ymin zmin xmax ymax zmax (applied before --yaw)")(
      "yaw", po::value<float>(&yaw)->default_value(0.0f, "0"),
      "rotate the cloud by R_z(yaw) (radians, counter-clockwise seen from above) before "
      "discretisation")("centroids",
                        "place each cell's point at the centroid of its points instead of the "
                        "cell centre");
  po::options_description hidden;
  hidden.add_options()("input", po::value<std::string>(&input))("output",
                                                                po::value<std::string>(&output));
  po::options_description all;
  all.add(opts).add(hidden);
  po::positional_options_description pos;
  pos.add("input", 1).add("output", 1);
  pcl_vote3deep::app::setUsage(std::string(kUsage) + "\n" + [&] {
    std::ostringstream o;
    o << opts;
    return o.str();
  }());
  po::variables_map vm;
  // No short options, so negative numbers (--crop -40 -40 -3 40 40 1, --yaw -0.5) parse as values.
  const int style = po::command_line_style::unix_style ^ po::command_line_style::allow_short;
  po::store(po::command_line_parser(argc, argv).options(all).positional(pos).style(style).run(),
            vm);
  if (vm.count("help")) {
    std::cout << kUsage << opts;
    return 0;
  }
  po::notify(vm);
  using pcl_vote3deep::app::UsageError;
  if (input.empty() || output.empty()) throw UsageError("INPUT and OUTPUT.pcd are required");
  if (std::filesystem::path(output).extension() != ".pcd")
    throw UsageError("OUTPUT must end in .pcd, got '" + output + "'");
  if (!crop.empty() && crop.size() != 6)
    throw UsageError("--crop takes 6 numbers (xmin ymin zmin xmax ymax zmax), got " +
                     std::to_string(crop.size()));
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
    vfe.setCropBox(Eigen::Vector3f(crop[0], crop[1], crop[2]),
                   Eigen::Vector3f(crop[3], crop[4], crop[5]));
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
