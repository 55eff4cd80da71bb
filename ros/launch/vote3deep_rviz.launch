<!-- The detector and RViz showing its input cloud and its boxes (rviz/vote3deep.rviz: the cloud
     in grey from above, boxes and scores in their class colours).  The arguments of
     vote3deep.launch pass through; start_detector:=false starts RViz alone.  docs/ros.md.

       roslaunch vote3deep_ros vote3deep_rviz.launch points:=/velodyne_points intensity_scale:=255
-->
<launch>
  <arg name="points" default="points"/>
  <arg name="models" default=""/>
  <arg name="classes" default=""/>
  <arg name="threads" default="0"/>
  <arg name="intensity_scale" default="auto"/>
  <arg name="fixed_frame" default="velodyne" doc="the clouds' frame_id (RViz's fixed frame)"/>
  <arg name="start_detector" default="true"/>

  <include if="$(arg start_detector)" file="$(find vote3deep_ros)/launch/vote3deep.launch">
    <arg name="points" value="$(arg points)"/>
    <arg name="models" value="$(arg models)"/>
    <arg name="classes" value="$(arg classes)"/>
    <arg name="threads" value="$(arg threads)"/>
    <arg name="intensity_scale" value="$(arg intensity_scale)"/>
  </include>
  <node pkg="rviz" type="rviz" name="rviz" output="screen"
        args="-d $(find vote3deep_ros)/rviz/vote3deep.rviz -f $(arg fixed_frame)">
    <remap from="points" to="$(arg points)"/>
  </node>
</launch>
