// addPointField: appends one field description to a test PointCloud2.
#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>

#include <cstdint>
#include <string>

namespace vote3deep_ros_test {

inline void addPointField(sensor_msgs::PointCloud2& msg, const std::string& name,
                          std::uint32_t offset, std::uint8_t datatype) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  msg.fields.push_back(f);
}

}  // namespace vote3deep_ros_test
