// usable_points_warning.h: the one warning for a cloud that leaves the detector (almost)
// nothing to work on -- millimetres instead of metres, another mount height, points far away --
// given by vote3deep_detect and the ROS node alike.  Header-only, for the apps and the node.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace pcl_vote3deep {
namespace app {

/// The warning's text when none or under a tenth of the `read` points remain for the detector
/// (`remain`: finite and inside the crop volume, and the camera's view with `camera_view`),
/// else nothing: "N points read, D dropped (not finite), O outside the crop volume, R remain".
inline std::optional<std::string> usablePointsWarning(std::size_t read, std::size_t dropped,
                                                      std::size_t outside, std::size_t remain,
                                                      bool camera_view) {
  if (!(remain == 0 || 10 * remain < read)) return std::nullopt;
  return std::to_string(read) + " points read, " + std::to_string(dropped) +
         " dropped (not finite), " + std::to_string(outside) + " outside the crop volume" +
         (camera_view ? " or the camera's view" : "") + ", " + std::to_string(remain) + " remain";
}

}  // namespace app
}  // namespace pcl_vote3deep
