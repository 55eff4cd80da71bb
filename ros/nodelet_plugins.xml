<library path="libvote3deep_ros_nodelet">
  <class name="vote3deep_ros/Vote3DeepNodelet" type="vote3deep_ros::Vote3DeepNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Vote3Deep 3D object detector: PointCloud2 in, detections and markers out.</description>
  </class>
</library>
