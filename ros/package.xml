<?xml version="1.0"?>
<package format="2">
  <name>vote3deep_ros</name>
  <version>0.1.0</version>
  <description>ROS 1 node and nodelet of pcl_vote3deep: PointCloud2 in, 3D detections
    (vote3deep_ros/DetectionArray) and RViz markers out.</description>
  <maintainer email="pcl_vote3deep@localhost">pcl_vote3deep</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
