<!-- The mapping pipeline: the mapper nodelet in a nodelet manager of its own, fed by a depth
     camera's depth images (16UC1 mm or 32FC1 m) and camera info; with input:=points, by an
     organized cloud instead (depth_image_proc/point_cloud_xyz's, a stereo camera's). Included by
     tum_bag.launch and kinect.launch. -->
<launch>
  <arg name="input" default="depth" doc="depth: depth images on depth_image; points: clouds on points"/>
  <arg name="depth_image" default="/camera/depth/image" doc="depth image (32FC1 m or 16UC1 mm)"/>
  <arg name="camera_info" default="/camera/depth/camera_info"/>
  <arg name="points" default="/camera/depth/points" doc="organized cloud (input:=points)"/>
  <arg name="planner" default="true" doc="plan to the nearest frontier after every frame"/>
  <arg name="world_frame" default="world"/>
  <arg name="manager" default="pe_manager"/>
  <arg name="load_map" default="" doc="a saved map to start from"/>
  <arg name="extra_params" default="" doc="a parameter file loaded over config/mapper.yaml"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <node pkg="nodelet" type="nodelet" name="mapper" output="screen"
        args="load polyhedral_exploration/mapper $(arg manager)">
    <remap from="depth" to="$(arg depth_image)"/>
    <remap from="points" to="$(arg points)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <rosparam command="load" file="$(find polyhedral_exploration)/config/mapper.yaml"/>
    <param name="input" value="$(arg input)"/>
    <param name="use_tetra_planner" value="$(arg planner)"/>
    <rosparam if="$(eval extra_params != '')" command="load" file="$(arg extra_params)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="load_map" value="$(arg load_map)"/>
  </node>
</launch>
