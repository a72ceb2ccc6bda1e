<!-- The mapping pipeline on a Kinect's topics and frames (/camera/depth/image_raw, 16UC1
     millimetres, in camera_depth_optical_frame): a live Kinect / Xtion with driver:=openni2 or
     driver:=freenect (neither is packaged in Debian; install it from source first), or the
     simulated one with driver:=sim scene:=FILE (a robot with a Kinect in a scene mesh, on
     simulated time). The TF from world_frame to the camera must come from a localization (or a
     static transform for a fixed camera); the simulator publishes its robot's. -->
<launch>
  <arg name="driver" default="none" doc="none, openni2, freenect or sim"/>
  <arg name="rviz" default="false"/>
  <arg name="planner" default="true"/>
  <arg name="mapper" default="polyhedral" doc="polyhedral, or octomap (the voxel baseline)"/>
  <arg name="resolution" default="0.05" doc="mapper:=octomap: metres, edge of the voxels"/>
  <arg name="world_frame" default="world"/>
  <arg name="depth_image" default="/camera/depth/image_raw"/>
  <arg name="camera_info" default="/camera/depth/camera_info"/>
  <arg name="extra_params" default="" doc="a parameter file loaded over config/mapper.yaml"/>
  <!-- driver:=sim -->
  <arg name="scene" default="" doc="the simulator's scene mesh (PLY, OBJ or STL; metres, z up)"/>
  <arg name="start" default="0 0 1 0" doc="the robot's start: x y z (m) yaw (deg)"/>
  <arg name="ground_plane" default="true" doc="a floor at z = 0 (the building meshes have none)"/>
  <arg name="seed" default="1" doc="of the simulated Kinect's noise"/>
  <arg name="lockstep_ready" default="[]" doc="LoopReady topics the simulator also waits for, e.g. [/explore/ready]"/>

  <param if="$(eval driver == 'sim')" name="/use_sim_time" value="true"/>
  <include if="$(eval driver == 'openni2')" file="$(find openni2_launch)/launch/openni2.launch"/>
  <include if="$(eval driver == 'freenect')" file="$(find freenect_launch)/launch/freenect.launch"/>
  <node if="$(eval driver == 'sim')" pkg="polyhedral_exploration" type="simulator"
        name="simulator" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="start" value="$(arg start)"/>
    <param name="ground_plane" value="$(arg ground_plane)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <rosparam param="lockstep_ready" subst_value="true">$(arg lockstep_ready)</rosparam>
  </node>

  <include if="$(eval mapper == 'polyhedral')" file="$(find polyhedral_exploration)/launch/mapper.launch">
    <arg name="depth_image" value="$(arg depth_image)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="extra_params" value="$(arg extra_params)"/>
  </include>
  <include if="$(eval mapper == 'octomap')" file="$(find polyhedral_exploration)/launch/octomap_mapper.launch">
    <arg name="depth_image" value="$(arg depth_image)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="resolution" value="$(arg resolution)"/>
    <arg name="extra_params" value="$(arg extra_params)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find polyhedral_exploration)/config/polyhedral_exploration.rviz"/>
</launch>
