<!-- The OctoMap baseline's mapper (octomap_mapper) on a depth camera's topics, named `mapper` as
     the polyhedral mapper is, with the same services (~plan_path, ~measure, ~save_map) and
     scan_stats: what kinect.launch starts with mapper:=octomap. -->
<launch>
  <arg name="depth_image" default="/camera/depth/image" doc="depth image (32FC1 m or 16UC1 mm)"/>
  <arg name="camera_info" default="/camera/depth/camera_info"/>
  <arg name="world_frame" default="world"/>
  <arg name="resolution" default="0.05" doc="metres, edge of the finest voxels"/>
  <arg name="extra_params" default="" doc="a parameter file loaded over config/mapper.yaml"/>

  <node pkg="polyhedral_exploration" type="octomap_mapper" name="mapper" output="screen">
    <remap from="depth" to="$(arg depth_image)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <rosparam command="load" file="$(find polyhedral_exploration)/config/mapper.yaml"/>
    <rosparam if="$(eval extra_params != '')" command="load" file="$(arg extra_params)"/>
    <rosparam command="load" file="$(find polyhedral_exploration)/config/octomap_mapper.yaml"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
  </node>
</launch>
