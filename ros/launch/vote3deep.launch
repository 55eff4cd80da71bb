<!-- The Vote3Deep detector on a PointCloud2 topic: as a node (default), or as the
     vote3deep_ros/Vote3DeepNodelet in a nodelet manager (nodelet_manager:=NAME; with
     start_manager:=true the manager is started here too).  Parameters: docs/ros.md.

       roslaunch vote3deep_ros vote3deep.launch points:=/velodyne_points intensity_scale:=255
       roslaunch vote3deep_ros vote3deep.launch nodelet_manager:=lidar_manager
-->
<launch>
  <arg name="points" default="points" doc="input sensor_msgs/PointCloud2 topic"/>
  <arg name="models" default="" doc="folder of *.v3dmodel files (empty: the bundled models)"/>
  <arg name="classes" default="" doc="comma-separated classes (empty: every model)"/>
  <arg name="score_threshold" default="" doc="one threshold for every class (empty: the models')"/>
  <arg name="threads" default="0" doc="detector threads (0: all cores)"/>
  <arg name="crop_box" default="" doc="[xmin, ymin, zmin, xmax, ymax, zmax] (empty: the default)"/>
  <arg name="intensity_field" default="" doc="intensity field (empty: intensity, reflectance, ...)"/>
  <arg name="intensity_scale" default="auto" doc="the clouds' full intensity scale: auto (the library's rule: the field type, else the largest value), or 1, 100, 255, 65535"/>
  <arg name="target_frame" default="" doc="publish the boxes in this frame (tf2); empty: the input's"/>
  <arg name="nodelet_manager" default="" doc="empty: a node; else the manager to load into"/>
  <arg name="start_manager" default="false" doc="start nodelet_manager here"/>
  <arg name="output" default="screen"/>

  <arg name="as_node" value="$(eval nodelet_manager == '')"/>
  <arg name="type" value="$(eval 'vote3deep_ros_node' if as_node else 'nodelet')"/>
  <arg name="pkg" value="$(eval 'vote3deep_ros' if as_node else 'nodelet')"/>
  <arg name="args" value="$(eval '' if as_node else 'load vote3deep_ros/Vote3DeepNodelet ' + nodelet_manager)"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg nodelet_manager)"
        args="manager" output="$(arg output)"/>
  <node pkg="$(arg pkg)" type="$(arg type)" name="vote3deep" args="$(arg args)"
        output="$(arg output)">
    <remap from="points" to="$(arg points)"/>
    <param if="$(eval models != '')" name="models" value="$(arg models)"/>
    <param if="$(eval classes != '')" name="classes" value="$(arg classes)"/>
    <param if="$(eval score_threshold != '')" name="score_threshold" value="$(arg score_threshold)"/>
    <param name="threads" value="$(arg threads)"/>
    <rosparam if="$(eval crop_box != '')" param="crop_box" subst_value="true">$(arg crop_box)</rosparam>
    <param if="$(eval intensity_field != '')" name="intensity_field" value="$(arg intensity_field)"/>
    <param name="intensity_scale" value="$(arg intensity_scale)"/>
    <param if="$(eval target_frame != '')" name="target_frame" value="$(arg target_frame)"/>
  </node>
</launch>
