// A number as messages and option help write it: printf's "%g" (at most six significant digits,
// no trailing zeros; "0.1", "255", "1e+06").  One spelling for every module's messages (model
// bounds, intensity ranges, range bins) and the ROS node's; common is its home because it is
// the module below all the others (every module depends on it).  Not installed: no public
// header needs it.
#pragma once

#include <cstdio>
#include <string>

namespace pcl_vote3deep {

inline std::string numberText(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

}  // namespace pcl_vote3deep
