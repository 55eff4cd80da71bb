// Binary PCD output for any PCL point type, with every write checked (the file is complete or an
// IoError is thrown).  Reading goes through loadPointCloud (point_cloud_io.h).
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>

#include <string>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// Writes the cloud as a binary PCD (fields packed, padding dropped; an empty cloud gives a
/// header-only ascii PCD that PCL's reader accepts).  Throws IoError if writing fails.
void savePcdBinary(const std::string& path, const pcl::PCLPointCloud2& cloud);

template <typename PointT>
void savePcdBinary(const std::string& path, const pcl::PointCloud<PointT>& cloud) {
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  savePcdBinary(path, blob);
}

}  // namespace pcl_vote3deep
