// Vote3DeepNodelet: DetectorNode as a nodelet (vote3deep_ros/Vote3DeepNodelet), so it runs in a
// nodelet manager (e.g. beside pcl_ros's nodelets or a driver's) and takes clouds published in
// the same manager as shared pointers, without serialising or copying them.
#include <nodelet/nodelet.h>

#include <exception>
#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "vote3deep_ros/detector_node.h"

namespace vote3deep_ros {

class Vote3DeepNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<DetectorNode>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("vote3deep: error: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<DetectorNode> node_;
};

}  // namespace vote3deep_ros

PLUGINLIB_EXPORT_CLASS(vote3deep_ros::Vote3DeepNodelet, nodelet::Nodelet)
