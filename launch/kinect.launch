<!-- The mapping pipeline on a live Kinect / Xtion (openni2_launch or freenect_launch topics and
     frames: /camera/depth/image_raw, 16UC1 millimetres, in camera_depth_optical_frame). The driver is
     started only with driver:=openni2 or driver:=freenect (neither is packaged in Debian; install
     it from source first). The TF from world_frame to the camera must come from a localization
     (or a static transform for a fixed camera). -->
<launch>
  <arg name="driver" default="none" doc="none, openni2 or freenect"/>
  <arg name="rviz" default="false"/>
  <arg name="planner" default="true"/>
  <arg name="world_frame" default="world"/>
  <arg name="depth_image" default="/camera/depth/image_raw"/>
  <arg name="camera_info" default="/camera/depth/camera_info"/>

  <include if="$(eval driver == 'openni2')" file="$(find openni2_launch)/launch/openni2.launch"/>
  <include if="$(eval driver == 'freenect')" file="$(find freenect_launch)/launch/freenect.launch"/>

  <include file="$(find polyhedral_exploration)/launch/mapper.launch">
    <arg name="depth_image" value="$(arg depth_image)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="world_frame" value="$(arg world_frame)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find polyhedral_exploration)/config/polyhedral_exploration.rviz"/>
</launch>
